"""rlns.find_optima, issue 21 section 3 and the missing tests: scipy's habits, the
hill-valley absorption rule of the polishing, and bad input."""

from __future__ import annotations

import numpy as np
import pytest

from rlns import find_optima
from rlns.algorithms.cde import CDE
from rlns.errors import ConfigError
from rlns.find.polish import HV_TRIALS, in_basin_of
from rlns.objective import Objective
from rlns.problems.function import FunctionProblem


def himmelblau(x):
    return (x[0] ** 2 + x[1] - 11) ** 2 + (x[0] + x[1] ** 2 - 7) ** 2


BOX = [(-6, 6), (-6, 6)]
SMALL = {"max_evaluations": 3000, "algorithm": "cde"}


@pytest.mark.parametrize("make", [lambda: np.random.default_rng(7), lambda: np.random.RandomState(7), lambda: 7])
def test_seed_takes_an_int_a_generator_or_a_random_state_and_res_seed_replays_it(make):
    a = find_optima(himmelblau, BOX, seed=make(), **SMALL)
    b = find_optima(himmelblau, BOX, seed=a.seed, **SMALL)
    assert isinstance(a.seed, int) and not a.success  # cde with keep="global": success never claimed
    assert (a.nfev, a.replicates, a.message) == (b.nfev, b.replicates, b.message)
    np.testing.assert_array_equal(a.x, b.x)
    c = find_optima(himmelblau, BOX, rng=make(), **SMALL)  # scipy >= 1.15 spelling
    np.testing.assert_array_equal(a.x, c.x)


@pytest.mark.parametrize("kwargs, field", [({"seed": -1}, "seed"), ({"seed": 1.5}, "seed"), ({"seed": 1, "rng": 2}, "rng")])
def test_a_bad_seed_names_the_argument(kwargs, field):
    with pytest.raises(ConfigError) as err:
        find_optima(himmelblau, BOX, **kwargs)
    assert err.value.field == field


def test_a_callback_raising_stop_iteration_stops_like_returning_true():
    def callback(info):
        if info.nit == 3:
            raise StopIteration

    res = find_optima(himmelblau, BOX, callback=callback, seed=0, **SMALL)
    assert res.nit == 3 and "stopped by the callback after iteration 3" in res.message


def test_a_callback_raising_another_exception_propagates():
    def callback(info):
        raise KeyError("mine")

    with pytest.raises(KeyError, match="mine"):
        find_optima(himmelblau, BOX, callback=callback, seed=0, **SMALL)


def test_an_integral_float_budget_is_accepted_and_a_fractional_one_refused():
    res = find_optima(himmelblau, BOX, max_evaluations=3e3, seed=0, algorithm="cde")
    assert res.nfev <= 3000
    with pytest.raises(ConfigError, match="max_evaluations: must be a positive integer"):
        find_optima(himmelblau, BOX, max_evaluations=3000.5)


@pytest.mark.parametrize("name, rlns_name", [("maxiter", "max_evaluations"), ("popsize", "population"), ("tol", "atol")])
def test_scipy_names_are_refused_naming_the_rlns_argument(name, rlns_name):
    with pytest.raises(ConfigError) as err:
        find_optima(himmelblau, BOX, **{name: 100})
    assert err.value.field == name and rlns_name in str(err.value) and "unknown parameter" not in str(err.value)


def test_algorithm_as_a_class_or_an_instance_gives_the_named_run():
    by_name = find_optima(himmelblau, BOX, seed=3, max_evaluations=3000, algorithm="cde", scale_factor=0.6)
    by_class = find_optima(himmelblau, BOX, seed=3, max_evaluations=3000, algorithm=CDE, scale_factor=0.6)
    by_instance = find_optima(himmelblau, BOX, seed=3, max_evaluations=3000, algorithm=CDE(scale_factor=0.6))
    for other in (by_class, by_instance):
        np.testing.assert_array_equal(by_name.x, other.x)
        assert other.algorithm == "cde"
    with pytest.raises(ConfigError) as err:
        find_optima(himmelblau, BOX, algorithm=CDE(), scale_factor=0.6)
    assert err.value.field == "algorithm.scale_factor"
    with pytest.raises(ConfigError) as err:
        find_optima(himmelblau, BOX, algorithm=3)
    assert err.value.field == "algorithm" and "Algorithm subclass or instance" in str(err.value)


def test_bounds_as_a_numpy_d_by_2_array():
    a = find_optima(himmelblau, np.array(BOX, dtype=float), seed=0, **SMALL)
    b = find_optima(himmelblau, BOX, seed=0, **SMALL)
    np.testing.assert_array_equal(a.x, b.x)
    with pytest.raises(ConfigError) as err:
        find_optima(himmelblau, np.zeros((2, 3)))
    assert err.value.field == "bounds"


def test_a_budget_below_one_population_is_a_clear_error():
    with pytest.raises(ConfigError) as err:
        find_optima(himmelblau, BOX, max_evaluations=100, population=50, algorithm="cde")
    assert err.value.field == "max_evaluations"
    assert "below one population" in str(err.value) and "give at least" in str(err.value)


class _Bowl:
    """A bowl with its minimum at the origin, counting its calls."""

    calls = 0

    def __call__(self, X):
        self.calls += len(X)
        return np.sum(X**2, axis=1)


def test_a_start_on_the_slope_of_a_polished_bowl_is_absorbed_for_hv_trials_evaluations():
    bowl = _Bowl()
    objective = Objective(FunctionProblem(bowl, [(-5, 5), (-5, 5)], vectorized=True), 100)
    polished = np.zeros((1, 2))
    x = np.array([2.0, 1.0])  # on the slope: the segment to the minimum only descends
    assert in_basin_of(objective, x, float(np.sum(x**2)), polished, np.zeros(1))
    assert objective.evaluations == bowl.calls == HV_TRIALS


def test_a_start_across_a_ridge_is_not_absorbed():
    objective = Objective(FunctionProblem(lambda X: np.sum((X**2 - 1) ** 2, axis=1), [(-2, 2)], vectorized=True), 100)
    assert not in_basin_of(objective, np.array([1.0]), 0.0, np.array([[-1.0]]), np.zeros(1))  # the ridge at 0


def test_a_start_is_not_absorbed_through_the_minima_between_it_and_a_far_one():
    """-sin(5 pi x)^6 has minima at 0.1, 0.3, ..., 0.9: trials at 1/4, 1/2, 3/4 of the
    segment 0.1 -> 0.9 are the minima 0.3, 0.5, 0.7, and 0.1 was lost (4 of 5 found)."""
    wells = FunctionProblem(lambda X: -np.sin(5 * np.pi * X[:, 0]) ** 6, [(0, 1)], vectorized=True)
    objective = Objective(wells, 100)
    assert not in_basin_of(objective, np.array([0.1]), -1.0, np.array([[0.9]]), np.array([-1.0]))
