"""The plain host algorithms SSA, PSO and EO: phase formulas on hand-checkable inputs,
bounds, reproducibility, evaluation counts, progress at a small budget, configs."""

from __future__ import annotations

import numpy as np
import pytest

from rlns import catalogue
from rlns.algorithms import eo, pso, ssa
from rlns.errors import ConfigError
from rlns.objective import Objective
from rlns.optimize import minimize
from rlns.problems.base import Problem
from conftest import make_task

HOSTS = ["ssa", "pso", "eo"]


class Slope(Problem):
    """f = sum(x) on [-1, 2]^dim: every improvement pushes towards the lower corner."""

    def __init__(self, dim=3):
        self.name, self.dim = "slope", dim
        self.lower, self.upper = np.full(dim, -1.0), np.full(dim, 2.0)
        self.f_star, self.global_optima, self.niche_radius = -dim, np.full((1, dim), -1.0), 0.1
        self.instance = {"kind": "test"}

    def evaluate(self, X):
        return X.sum(axis=1)


class AlwaysInf(Slope):
    def evaluate(self, X):
        return np.full(len(X), np.inf)


class CallCounter(Objective):
    def __init__(self, problem):
        super().__init__(problem)
        self.calls = 0

    def __call__(self, X):
        self.calls += 1
        return super().__call__(X)


def run_steps(algorithm, task, steps):
    """init then ``steps`` steps, yielding every state (as rlns.optimize.minimize does)."""
    state = algorithm.init(task)
    yield state
    for w in range(steps):
        state = algorithm.step(task, state)
        state.iteration = w + 1
        yield state


# --------------------------------------------------------------------------- SSA phases


def test_ssa_group_sizes():
    assert ssa.group_sizes(1000, 0.2, 20) == (200, 20)
    assert ssa.group_sizes(2, 0.2, 20) == (1, 2)  # at least one producer, SD capped at n
    assert ssa.group_sizes(5, 0.99, 0) == (4, 0)  # at least one scrounger left


def test_ssa_producer_below_safety_threshold_shrinks_by_exp_of_rank():
    X = np.array([[1.0, -2.0, 4.0], [3.0, 3.0, -1.0]])
    ranks = np.array([1.0, 2.0])
    out = ssa.producer_update(X, ranks, alarm=0.1, safety_threshold=0.8, iterations=10, rng=np.random.default_rng(3))
    alpha = 1.0 - np.random.default_rng(3).random(2)  # the same draws, in the same order
    np.testing.assert_allclose(out, X * np.exp(-ranks / (alpha * 10))[:, None])
    factor = out / X  # one factor per row, in (0, 1)
    assert np.allclose(factor, factor[:, :1]) and np.all((factor > 0) & (factor < 1))


def test_ssa_producer_at_or_above_safety_threshold_adds_one_normal_to_every_coordinate():
    X = np.array([[1.0, -2.0, 4.0], [3.0, 3.0, -1.0]])
    out = ssa.producer_update(X, np.array([1.0, 2.0]), alarm=0.8, safety_threshold=0.8, iterations=10,
                              rng=np.random.default_rng(3))
    q = np.random.default_rng(3).standard_normal(2)
    np.testing.assert_allclose(out - X, np.repeat(q[:, None], 3, axis=1))


def test_ssa_scrounger_starving_and_following():
    x_worst = np.array([5.0, 5.0])
    x_producer = np.array([1.0, 1.0])
    # rank 4 of n = 6 is starving (> n/2) and sits on the worst: exp(0) = 1, so it lands on Q * (1, 1)
    # rank 3 = n/2 is not starving: it follows the producer from |x - x_P| = (1, 3), one shared
    # step, the mean of (+-1, +-3)
    X = np.array([[5.0, 5.0], [2.0, 4.0]])
    ranks = np.array([4.0, 3.0])
    out = ssa.scrounger_update(X, ranks, 6, x_producer, x_worst, np.random.default_rng(7))
    check = np.random.default_rng(7)
    q = check.standard_normal(2)
    signs = 2.0 * check.integers(0, 2, size=(2, 2)) - 1.0
    np.testing.assert_allclose(out[0], [q[0], q[0]])
    step = (signs[1] * [1.0, 3.0]).mean()
    np.testing.assert_allclose(out[1], x_producer + step)
    assert out[1, 0] == out[1, 1] and abs(step) in (1.0, 2.0)


def test_ssa_vigilante_edge_and_centre():
    x_best, x_worst = np.array([0.0, 0.0]), np.array([2.0, 4.0])
    X = np.array([[0.0, 0.0], [0.0, 0.0]])
    f = np.array([1.0, 0.0])  # row 0 at the edge (f > f_best) but on x_best; row 1 is the best
    out = ssa.vigilante_update(X, f, x_best, 0.0, x_worst, 2.0, np.random.default_rng(1))
    np.testing.assert_array_equal(out[0], x_best)  # x_best + beta * |x - x_best| = x_best
    k = np.random.default_rng(1)
    k.standard_normal((2, 2))
    k = k.uniform(-1.0, 1.0, 2)[1]
    np.testing.assert_allclose(out[1], k * np.array([2.0, 4.0]) / (0.0 - 2.0))  # K |x - x_w| / (f - f_w)


def test_ssa_vigilante_step_is_zero_when_every_value_is_inf():
    X = np.array([[0.5, 1.0]])
    out = ssa.vigilante_update(X, np.array([np.inf]), X[0], np.inf, X[0] + 1, np.inf, np.random.default_rng(0))
    np.testing.assert_array_equal(out, X)


# --------------------------------------------------------------------------- PSO phases


def test_pso_velocity_is_clamped_per_coordinate():
    vmax = np.array([1.0, 10.0])
    V = np.array([[50.0, -50.0], [0.5, 5.0]])
    X = np.zeros((2, 2))
    out = pso.velocity_update(V, X, X, X, 1.0, 1.49445, 1.49445, vmax, np.random.default_rng(0))
    np.testing.assert_array_equal(out, [[1.0, -10.0], [0.5, 5.0]])  # attraction terms are 0 here


def test_pso_velocity_formula():
    V, X = np.array([[0.1, -0.2]]), np.array([[1.0, 1.0]])
    pbest, guide = np.array([[2.0, 0.0]]), np.array([0.0, 3.0])
    out = pso.velocity_update(V, X, pbest, guide, 0.5, 1.5, 2.0, np.full(2, 100.0), np.random.default_rng(4))
    check = np.random.default_rng(4)
    r1, r2 = check.random((1, 2)), check.random((1, 2))
    np.testing.assert_allclose(out, 0.5 * V + 1.5 * r1 * (pbest - X) + 2.0 * r2 * (guide - X))


@pytest.mark.parametrize("policy, expected_v", [("zero", [[0.0, 0.5]]), ("keep", [[3.0, 0.5]])])
def test_pso_clipped_coordinate_velocity(policy, expected_v):
    problem = Slope(dim=2)  # box [-1, 2]^2
    X, V = np.array([[1.5, 0.0]]), np.array([[3.0, 0.5]])
    X_new, V_new = pso.position_update(X, V, problem, policy)
    np.testing.assert_array_equal(X_new, [[2.0, 0.5]])
    np.testing.assert_array_equal(V_new, expected_v)


# --------------------------------------------------------------------------- EO phases


def test_eo_pool_is_four_best_and_their_mean():
    X = np.arange(12.0).reshape(6, 2)
    f = np.array([5.0, 0.0, 4.0, 1.0, 3.0, 2.0])  # best four: rows 1, 3, 5, 4
    pool = eo.equilibrium_pool(X, f)
    np.testing.assert_array_equal(pool[:4], X[[1, 3, 5, 4]])
    np.testing.assert_allclose(pool[4], X[[1, 3, 5, 4]].mean(axis=0))
    batched = eo.equilibrium_pool(np.stack([X, X[::-1]]), np.stack([f, f[::-1]]))
    np.testing.assert_array_equal(batched[0], pool)
    np.testing.assert_array_equal(batched[1], pool)


def test_eo_draw_candidates_from_shared_and_own_pools():
    pool = np.arange(10.0).reshape(5, 2)
    drawn = eo.draw_candidates(pool, 50, np.random.default_rng(0))
    assert drawn.shape == (50, 2) and all(any((row == p).all() for p in pool) for row in drawn)
    own = np.stack([pool + 100 * i for i in range(3)])  # particle i draws only from its pool
    drawn = eo.draw_candidates(own, 3, np.random.default_rng(0))
    assert all(any((drawn[i] == p).all() for p in own[i]) for i in range(3))


def test_eo_time_parameter_falls_from_one_to_zero():
    t = [eo.time_parameter(w, 10, 1.0) for w in range(11)]
    assert t[0] == 1.0 and t[-1] == 0.0 and all(a > b for a, b in zip(t, t[1:]))


def test_eo_update_without_generation_rate_contracts_to_candidate():
    C = np.array([[1.0, 2.0], [-3.0, 0.5]])
    C_eq = np.array([[0.0, 0.0], [1.0, 1.0]])
    # GP = 1 (r2 >= 1 never happens) switches G off: C_new = C_eq + (C - C_eq) F, |F| <= a1 (1 - e^-t)
    out = eo.equilibrium_update(C, C_eq, 0.5, 2.0, 1.0, np.random.default_rng(2))
    check = np.random.default_rng(2)
    lam, r = 1.0 - check.random(C.shape), check.random(C.shape)
    F = 2.0 * np.sign(r - 0.5) * (np.exp(-lam * 0.5) - 1.0)
    np.testing.assert_allclose(out, C_eq + (C - C_eq) * F)
    assert np.all(np.abs(F) <= 2.0 * (1.0 - np.exp(-0.5)))


def test_eo_update_with_generation_rate():
    C, C_eq = np.array([[1.0, 2.0]]), np.array([[0.0, 1.0]])
    out = eo.equilibrium_update(C, C_eq, 0.7, 2.0, 0.0, np.random.default_rng(5))  # GP = 0: G always on
    check = np.random.default_rng(5)
    lam, r, r1 = 1.0 - check.random(C.shape), check.random(C.shape), check.random(1)
    F = 2.0 * np.sign(r - 0.5) * (np.exp(-lam * 0.7) - 1.0)
    G = 0.5 * r1[:, None] * (C_eq - lam * C) * F
    np.testing.assert_allclose(out, C_eq + (C - C_eq) * F + G / lam * (1.0 - F))


# --------------------------------------------------------------------------- whole algorithms


@pytest.mark.parametrize("name", HOSTS)
def test_bounds_respected_and_memory_never_worsens(name):
    problem = Slope()
    algorithm = catalogue.get_algorithm(name)
    previous = None
    for state in run_steps(algorithm, make_task(problem, 30, 25, objective=CallCounter), 25):
        arrays = [state.X] + ([state.position] if name == "pso" else [])
        for X in arrays:
            assert np.all(X >= problem.lower) and np.all(X <= problem.upper)
        if previous is not None:
            assert np.all(state.f <= previous)  # each slot keeps its best (greedy / memory saving)
        previous = state.f


@pytest.mark.parametrize("name, calls_per_iteration", [("ssa", 3), ("pso", 1), ("eo", 1)])
@pytest.mark.parametrize("population", [7, 30])
def test_evaluation_count_matches_claim(name, calls_per_iteration, population):
    algorithm = catalogue.get_algorithm(name)
    task = make_task(catalogue.get_problem("himmelblau"), population, 5, objective=CallCounter)
    list(run_steps(algorithm, task, 5))
    assert task.evaluate.evaluations == population + 5 * algorithm.evaluations_per_iteration(population)
    assert task.evaluate.calls == 1 + 5 * calls_per_iteration  # one call per phase (SSA: 3 phases)
    if name == "ssa":  # n + SD: SD = 20 of Table 4, capped at n
        assert algorithm.evaluations_per_iteration(population) == population + min(20, population)


def test_ssa_without_vigilantes_skips_that_phase():
    algorithm = catalogue.get_algorithm("ssa", vigilant_count=0)
    task = make_task(catalogue.get_problem("himmelblau"), 10, 4, objective=CallCounter)
    list(run_steps(algorithm, task, 4))
    assert algorithm.evaluations_per_iteration(10) == 10
    assert (task.evaluate.evaluations, task.evaluate.calls) == (10 + 4 * 10, 1 + 4 * 2)


# Measured over 200 seeds (population 40, 40 iterations, himmelblau): the final/initial best ratio
# was at most 3.6e-6 (SSA), 1.7e-6 (EO) and 0.41 (PSO with w = 1 of Table 4, which keeps its
# velocity); the bounds below leave a margin of 2+ orders of magnitude (SSA, EO) and ~2x (PSO).
IMPROVEMENT = {"ssa": 1e-3, "pso": 0.75, "eo": 1e-3}


@pytest.mark.parametrize("name", HOSTS)
@pytest.mark.parametrize("seed", range(3))
def test_improves_best_value_on_himmelblau(name, seed):
    problem = catalogue.get_problem("himmelblau")
    task = make_task(problem, 40, 40, seed, objective=CallCounter)
    states = list(run_steps(catalogue.get_algorithm(name), task, 40))
    assert states[-1].f.min() <= IMPROVEMENT[name] * states[0].f.min()


@pytest.mark.parametrize("name", HOSTS)
def test_improves_best_value_on_cec2015_f1(name, cec_data_dir):
    problem = catalogue.get_problem("cec2015_f1")
    task = make_task(problem, 50, 30, objective=CallCounter)
    states = list(run_steps(catalogue.get_algorithm(name), task, 30))
    gap = [s.f.min() - problem.f_star for s in (states[0], states[-1])]
    assert 0 <= gap[1] < gap[0]


@pytest.mark.parametrize("name", HOSTS)
def test_nonfinite_values_never_poison_positions(name):
    for problem in (catalogue.get_problem("faulty_sphere"), AlwaysInf()):
        for state in run_steps(catalogue.get_algorithm(name), make_task(problem, 20, 10, objective=CallCounter), 10):
            assert np.all(np.isfinite(state.X)) and not np.any(np.isnan(state.f))


def test_eo_needs_four_individuals():
    with pytest.raises(ConfigError, match="at least 4"):
        minimize(catalogue.get_algorithm("eo"), catalogue.get_problem("himmelblau"), population=3, iterations=1, seed=0)


@pytest.mark.parametrize(
    "name, bad",
    [("ssa", {"producer_fraction": 1.0}), ("ssa", {"vigilant_count": -1}), ("pso", {"velocity_at_bound": "reflect"}),
     ("pso", {"max_velocity": 0.0}), ("eo", {"gp": 1.5}), ("eo", {"a1": 0.0})],
)
def test_bad_parameters_name_the_field(name, bad):
    (field,) = bad
    with pytest.raises(ConfigError, match=f"algorithm.{field}"):
        catalogue.get_algorithm(name, **bad)
