"""scipy's and MultiStart's habits in :func:`rlns.find_optima` (issue 38 section 2):
unknown keywords, ``args``, ``workers``, ``x0``, the callback's budget progress and the
progress bar. The function is a module-level one so that worker processes can pickle it."""

from __future__ import annotations

import concurrent.futures

import numpy as np
import pytest

from rlns import find_optima
from rlns.errors import ConfigError

BOX = [(-6, 6), (-6, 6)]


def himmelblau(x, a=11.0, b=7.0):
    return (x[0] ** 2 + x[1] - a) ** 2 + (x[0] + x[1] ** 2 - b) ** 2


@pytest.mark.parametrize("kwargs, closest", [
    ({"max_evaluation": 1000}, "max_evaluations"),  # one of find_optima's own
    ({"sead": 1}, "seed"),
    ({"algorithm": "cde", "scale_factr": 0.5}, "scale_factor"),  # one of the algorithm's parameters
])
def test_an_unknown_keyword_is_a_type_error_naming_the_closest_allowed_one(kwargs, closest):
    with pytest.raises(TypeError, match=f"unexpected keyword argument .*did you mean {closest}\\?"):
        find_optima(himmelblau, BOX, **kwargs)


def test_a_misspelt_algorithm_name_suggests_the_right_one():
    with pytest.raises(ConfigError, match="did you mean hillvallea"):
        find_optima(himmelblau, BOX, algorithm="hilvallea")


def test_args_are_passed_to_fun_as_in_scipy():
    shifted = find_optima(himmelblau, BOX, args=(12.0, 7.0), seed=0, max_evaluations=4000, polish=False)
    direct = find_optima(lambda x: himmelblau(x, 12.0, 7.0), BOX, seed=0, max_evaluations=4000, polish=False)
    np.testing.assert_array_equal(shifted.x, direct.x)
    np.testing.assert_array_equal(shifted.fun, direct.fun)
    with pytest.raises(ConfigError, match="args.*tuple"):
        find_optima(himmelblau, BOX, args=[12.0])


def test_workers_give_the_answer_of_one_process():
    alone = find_optima(himmelblau, BOX, seed=3, max_evaluations=6000)
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        mapped = find_optima(himmelblau, BOX, seed=3, max_evaluations=6000, workers=pool.map)
    pooled = find_optima(himmelblau, BOX, seed=3, max_evaluations=6000, workers=2)
    for other in (mapped, pooled):
        np.testing.assert_array_equal(other.x, alone.x)
        np.testing.assert_array_equal(other.fun, alone.fun)
        assert other.nfev == alone.nfev and other.message == alone.message


@pytest.mark.parametrize("workers, vectorized, words", [
    (0, False, "int >= 1, -1"), (-2, False, "int >= 1, -1"), ("4", False, "map-like callable"),
    (True, False, "int >= 1"), (2, True, "vectorized=True"),
])
def test_bad_workers_are_refused_before_any_evaluation(workers, vectorized, words):
    calls = []

    def fun(x):
        calls.append(x)
        return himmelblau(x.T) if vectorized else himmelblau(x)

    with pytest.raises(ConfigError, match=words) as err:
        find_optima(fun, BOX, workers=workers, vectorized=vectorized)
    assert err.value.field == "workers" and not calls


def test_workers_that_cannot_run_fun_are_an_error_not_a_silent_serial_run():
    with pytest.raises(ConfigError, match="the workers could not evaluate fun .*pickle") as err:
        find_optima(lambda x: himmelblau(x), BOX, seed=0, max_evaluations=4000, workers=2)  # a lambda does not pickle
    assert err.value.field == "workers"


def test_x0_is_evaluated_and_polished_with_the_answers():
    start = [3.1, 1.9]  # next to Himmelblau's (3, 2)
    res = find_optima(himmelblau, BOX, x0=start, seed=0, max_evaluations=4000)
    assert np.min(np.linalg.norm(res.x - [3.0, 2.0], axis=1)) < 1e-6


@pytest.mark.parametrize("x0, field, words", [
    ([1.0], "x0", "shape (2,) or (m, 2)"),
    ([[0.0, 0.0], [7.0, 0.0]], "x0[1]", "inside the bounds"),
    ([np.nan, 0.0], "x0[0]", "finite"),
    ("here", "x0", "expected"),
])
def test_bad_x0_names_the_point(x0, field, words):
    with pytest.raises(ConfigError) as err:
        find_optima(himmelblau, BOX, x0=x0)
    assert words in str(err.value)
    assert err.value.field == field


def test_x0_points_are_counted_in_nfev():
    calls = []

    def counted(x):
        calls.append(1)
        return himmelblau(x)

    res = find_optima(counted, BOX, x0=[[0.0, 0.0]] * 5, seed=0, max_evaluations=4000, polish=False)
    assert res.nfev == len(calls)


def test_the_callback_sees_budget_progress_and_the_best_points_so_far():
    seen = []

    def callback(info):
        seen.append((info.nfev, info.max_evaluations, info.nit, len(info.answer), len(info.answer_fun)))

    res = find_optima(himmelblau, BOX, seed=0, max_evaluations=6000, callback=callback)
    nfev = [s[0] for s in seen]
    assert nfev == sorted(nfev) and 0 < nfev[-1] <= res.nfev and {s[1] for s in seen} == {6000}
    assert [s[2] for s in seen] == list(range(1, len(seen) + 1))  # nit counts on across replicates
    assert all(a == b for *_, a, b in seen)


def test_progress_shows_a_bar_of_evaluations_and_the_answer_is_unchanged(capsys):
    plain = find_optima(himmelblau, BOX, seed=0, max_evaluations=4000)
    shown = find_optima(himmelblau, BOX, seed=0, max_evaluations=4000, progress=True)
    out = capsys.readouterr()
    assert "find_optima" in out.out + out.err and "4000" in out.out + out.err
    np.testing.assert_array_equal(shown.x, plain.x)
