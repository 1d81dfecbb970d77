"""rlns.find_optima: the targets of issue 14 and every bad input named."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.optimize

from rlns import OptimaResult, find_optima
from rlns.errors import ConfigError
from rlns.problems.toy import _HIMMELBLAU_OPTIMA


def himmelblau(x):
    return (x[0] ** 2 + x[1] - 11) ** 2 + (x[0] + x[1] ** 2 - 7) ** 2


def camel(x):
    a, b = x
    return (4 - 2.1 * a**2 + a**4 / 3) * a**2 + a * b + (-4 + 4 * b**2) * b**2


def camel_vectorised(X):
    a, b = X[:, 0], X[:, 1]
    return (4 - 2.1 * a**2 + a**4 / 3) * a**2 + a * b + (-4 + 4 * b**2) * b**2


def shubert(x):
    """CEC 2013 F6 written as a user would: Shubert 2-D, minimised (18 global minima)."""
    j = np.arange(1, 6)
    return np.prod([np.sum(j * np.cos((j + 1) * xi + j)) for xi in x])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_himmelblau_all_four_minima_to_1e8_with_the_default_budget(seed):
    res = find_optima(himmelblau, [(-6, 6), (-6, 6)], seed=seed)
    assert isinstance(res, OptimaResult) and res.success and res.confirmed
    assert res.x.shape == (4, 2) and res.nfev <= 40_000 and res.reached.tolist() == [res.replicates] * 4
    error = np.linalg.norm(res.x[:, None, :] - _HIMMELBLAU_OPTIMA[None], axis=2).min(axis=0)
    assert error.max() <= 1e-8  # measured: <= 3.4e-9 over seeds 0-4
    assert np.all(np.diff(res.fun) >= 0)  # best first


@pytest.mark.parametrize("seed", range(5))
def test_six_hump_camel_back_two_global_and_four_local_when_asked(seed):
    bounds = [(-3, 3), (-2, 2)]
    every = find_optima(camel, bounds, keep="all", max_evaluations=20_000, seed=seed)
    assert every.is_global.sum() == 2 and len(every.x) == 6  # measured: 30 of 30 seeds
    levels = np.sort(np.round(every.fun, 4))
    np.testing.assert_allclose(levels, [-1.0316, -1.0316, -0.2155, -0.2155, 2.1043, 2.1043], atol=1e-4)
    best = find_optima(camel, bounds, max_evaluations=20_000, seed=seed)
    assert len(best.x) == 2 and best.is_global.all()


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_shubert_all_18_global_optima_at_1e4_with_a_scalar_function(seed, cec2013_data_dir):
    from rlns.metrics import cec2013_count
    from rlns.problems.cec2013 import make

    f6 = make(6, data_dir=cec2013_data_dir)
    res = find_optima(shubert, [(-10, 10), (-10, 10)], max_evaluations=f6.max_evaluations, seed=seed, radius=f6.niche_radius)
    assert cec2013_count(res.x, res.fun, f6, accuracy=1e-4) == 18  # measured: 10 of 10 seeds
    assert res.nfev <= f6.max_evaluations


def test_vectorised_and_scalar_give_the_same_answer_and_bounds_objects_work():
    a = find_optima(camel, [(-3, 3), (-2, 2)], max_evaluations=5000, seed=3)
    b = find_optima(camel_vectorised, scipy.optimize.Bounds([-3, -2], [3, 2]), vectorized=True, max_evaluations=5000, seed=3)
    np.testing.assert_array_equal(a.x, b.x)
    assert a.nfev == b.nfev and a.nit == b.nit


def test_nan_values_count_as_inf_and_are_reported():
    def holey(x):
        return np.nan if x[0] > 4 else himmelblau(x)

    res = find_optima(holey, [(-6, 6), (-6, 6)], max_evaluations=8000, seed=0)
    assert res.nonfinite > 0 and np.all(np.isfinite(res.fun)) and np.all(res.x[:, 0] <= 4)


def test_polish_false_spends_the_whole_budget_on_the_algorithm_and_repr_is_readable():
    res = find_optima(himmelblau, [(-6, 6), (-6, 6)], polish=False, max_evaluations=4000, seed=0, accuracy=1e-2, algorithm="cde")
    assert res.nfev == 4000 and len(res.x) >= 1  # CDE spends every evaluation (HillVallEA may end earlier)
    text = repr(res)
    assert text.lstrip().startswith("message:") and "population: <array" in text and "population_fun" not in text.replace("(values: population_fun)", "") and "\n" in text


def test_callback_sees_each_iteration_and_can_stop():
    seen = []

    def callback(info):
        seen.append((info.nit, info.fun))
        return info.nit == 5

    res = find_optima(himmelblau, [(-6, 6), (-6, 6)], callback=callback, max_evaluations=20_000, seed=0, polish=False)
    assert [n for n, _ in seen] == [1, 2, 3, 4, 5] and res.nit == 5
    assert "stopped by the callback after iteration 5" in res.message


@pytest.mark.parametrize(
    "kwargs, field, words",
    [
        ({"bounds": [(1, 1), (0, 2)]}, "bounds[0]", "low must be below high"),
        ({"bounds": [(0, np.inf), (0, 2)]}, "bounds[0]", "finite"),
        ({"bounds": [1, 2, 3]}, "bounds", "(low, high) pairs"),
        ({"max_evaluations": 30, "population": 50}, "max_evaluations", "below one population"),
        ({"max_evaluations": 0}, "max_evaluations", "positive integer"),
        ({"algorithm": "nope"}, "algorithm", "choices: cde, clpso"),
        ({"keep": "local"}, "keep", "global, all"),
        ({"radius": -1.0}, "radius", "positive"),
    ],
)
def test_bad_arguments_name_the_argument(kwargs, field, words):
    args = {"bounds": [(-6, 6), (-6, 6)], **kwargs}
    with pytest.raises(ConfigError) as err:
        find_optima(himmelblau, args.pop("bounds"), **args)
    assert err.value.field == field and words in str(err.value)


@pytest.mark.parametrize(
    "fun, vectorized, words",
    [
        (lambda x: "high", False, "must return one number per point, got 'high' at x = ["),
        (lambda x: None, False, "must return one number per point, got None"),
        (lambda x: [1.0, 2.0], False, "one number per point"),
        (lambda X: np.zeros(3), True, "must return shape (64,)"),  # the first call: the spread sample
        (lambda X: np.array(["a"] * len(X)), True, "must return numbers"),
    ],
)
def test_a_bad_function_is_named_with_the_point(fun, vectorized, words):
    with pytest.raises(ConfigError) as err:
        find_optima(fun, [(-6, 6), (-6, 6)], vectorized=vectorized, max_evaluations=1000, population=50, seed=0, algorithm="cde")
    assert err.value.field == "fun" and words in str(err.value)


def test_an_exception_of_fun_reaches_the_caller_as_itself_with_the_point_as_a_note():
    with pytest.raises(ZeroDivisionError) as err:
        find_optima(lambda x: 1.0 / 0.0 if x[0] > 0 else 0.0, [(-6, 6), (-6, 6)], max_evaluations=1000, seed=0)
    (note,) = err.value.__notes__
    assert note.startswith("rlns.find_optima: fun: raised ZeroDivisionError: float division by zero at x = [")
    assert eval(note.rpartition("at x = ")[2])[0] > 0


def test_a_vectorised_function_that_raises_names_the_row():
    def fails_right(X):
        if np.any(X[:, 0] > 5):
            raise ValueError("too far right")
        return X[:, 0] ** 2

    with pytest.raises(ValueError, match="too far right") as err:
        find_optima(fails_right, [(-6, 6), (-6, 6)], vectorized=True, max_evaluations=1000, seed=0)
    assert not isinstance(err.value, ConfigError)
    x = eval(err.value.__notes__[-1].rpartition("at x = ")[2])
    assert x[0] > 5  # the one row that fails, not the batch
    assert any(frame.name == "fails_right" for frame in err.traceback)  # the user's own traceback is kept
