"""CLPSO (Liang et al. 2006): the behaviour that defines the method, labels (CL1)-(CL6) as in
rlns/algorithms/clpso.py and docs/algorithms/clpso.md."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rlns import catalogue
from rlns.catalogue import get_algorithm as get
from rlns.algorithms.clpso import CLPSO, choose_exemplars, learning_probabilities, update_stall
from rlns.errors import ConfigError
from rlns.metrics import count_found
from rlns.optimize import minimize
from rlns.problems.base import Problem
from conftest import make_task


class RecordingFlat(Problem):
    """Constant objective on [-1, 1]^dim that records every row it is asked to evaluate."""

    def __init__(self, dim: int):
        self.name, self.dim = "flat", dim
        self.lower, self.upper = np.full(dim, -1.0), np.full(dim, 1.0)
        self.global_optima = np.zeros((0, dim))
        self.instance = {}
        self.seen: list[np.ndarray] = []

    def evaluate(self, X):
        self.seen.append(X.copy())
        return np.zeros(len(X))


# (CL3) learning probability curve ------------------------------------------------------


def test_published_learning_probability_curve():
    pc = learning_probabilities(5, 0.05, 0.5, 10.0)
    expected = [0.05 + 0.45 * (math.exp(10 * (i - 1) / 4) - 1) / (math.exp(10) - 1) for i in range(1, 6)]
    np.testing.assert_allclose(pc, expected, rtol=1e-12)
    assert pc[0] == pytest.approx(0.05) and pc[-1] == pytest.approx(0.5)
    assert np.all(np.diff(learning_probabilities(1000, 0.05, 0.5, 10.0)) > 0)


def test_algorithm_uses_the_published_curve_by_default():
    algo = CLPSO()
    np.testing.assert_allclose(algo._pc(30), learning_probabilities(30, 0.05, 0.5, 10.0))


# (CL4) exemplar choice -----------------------------------------------------------------


def test_tournament_takes_the_better_of_two_other_particles():
    # with n = 3 the two distinct "others" of particle i are fixed: the winner is known
    pbest_f = np.array([3.0, 1.0, 2.0])
    E = choose_exemplars(pbest_f, np.arange(3), 50, np.ones(3), np.random.default_rng(1))
    np.testing.assert_array_equal(E, np.array([[1], [2], [1]]).repeat(50, axis=1))


def test_learning_dimensions_never_point_at_the_learner_itself():
    n = 40
    E = choose_exemplars(np.random.default_rng(2).random(n), np.arange(n), 30, np.ones(n), np.random.default_rng(3))
    assert not np.any(E == np.arange(n)[:, None])


def test_at_least_one_dimension_learns_from_another_particle():
    n, dim = 30, 8
    E = choose_exemplars(np.arange(n, dtype=float), np.arange(n), dim, np.zeros(n), np.random.default_rng(4))
    other = E != np.arange(n)[:, None]
    np.testing.assert_array_equal(other.sum(axis=1), np.ones(n, dtype=int))


def test_share_of_dimensions_learning_from_others_follows_pc():
    n, dim = 6, 20000
    pc = learning_probabilities(n, 0.05, 0.5, 10.0)
    E = choose_exemplars(np.zeros(n), np.arange(n), dim, pc, np.random.default_rng(5))
    share = (E != np.arange(n)[:, None]).mean(axis=1)
    # binomial standard error of a share over `dim` dimensions; 5 sigma: a false failure
    # is below 1e-6 per particle, a wrong Pc (e.g. 0.05 vs 0.0530 for i = 3) is far outside
    sigma = np.sqrt(pc * (1 - pc) / dim)
    assert np.all(np.abs(share - pc) <= 5 * sigma + 1.0 / dim)


def test_better_pbests_win_tournaments_more_often():
    n, dim = 20, 5000
    pbest_f = np.arange(n, dtype=float)  # particle 0 best
    E = choose_exemplars(pbest_f, np.arange(n), dim, np.ones(n), np.random.default_rng(6))
    wins = np.bincount(E.ravel(), minlength=n)
    assert wins[0] > wins[n // 2] > wins[n - 1]
    assert wins[n - 1] == 0  # the worst can never beat another particle


# (CL5) refreshing gap ------------------------------------------------------------------


def test_update_stall_counts_and_resets():
    stall = np.array([3, 3, 3])
    evaluated = np.array([True, True, False])
    improved = np.array([True, False, False])
    np.testing.assert_array_equal(update_stall(stall, evaluated, improved, consecutive=True), [0, 4, 3])
    np.testing.assert_array_equal(update_stall(stall, evaluated, improved, consecutive=False), [3, 4, 3])


@pytest.mark.parametrize("gap", [1, 7])
def test_exemplars_refreshed_exactly_after_gap_generations_without_improvement(gap):
    problem = RecordingFlat(30)  # flat: a pbest never improves (strict <)
    algo = CLPSO(refreshing_gap=gap, pc_min=1.0, pc_max=1.0, bounds="clip")
    task = make_task(problem, 20, iterations=100)
    state = algo.init(task)
    first = state.exemplar.copy()
    for k in range(1, gap + 1):
        state = algo.step(task, state)
        np.testing.assert_array_equal(state.exemplar, first)
        np.testing.assert_array_equal(state.stall, np.full(20, k))
    state = algo.step(task, state)
    assert np.all(np.any(state.exemplar != first, axis=1))  # every particle got new exemplars
    np.testing.assert_array_equal(state.stall, np.ones(20, dtype=int))


# (CL6) bounds ----------------------------------------------------------------------------


def test_out_of_range_particle_is_not_evaluated_and_keeps_its_pbest():
    problem = RecordingFlat(3)
    algo = CLPSO()
    task = make_task(problem, 10, iterations=100)
    state = algo.init(task)
    state.pos[0] = 50.0  # 49 beyond the box; one step moves at most vmax = 0.4 per coordinate
    pbest0, f0, stall0 = state.X[0].copy(), state.f[0], state.stall[0]
    problem.seen.clear()
    before = task.evaluate.evaluations
    new = algo.step(task, state)
    inside = np.all((new.pos >= -1) & (new.pos <= 1), axis=1)
    assert not inside[0]
    seen = np.vstack(problem.seen)
    assert np.all(np.abs(seen) <= 1.0)  # nothing outside the box reached the objective
    assert task.evaluate.evaluations - before == inside.sum() == len(seen)
    np.testing.assert_array_equal(new.X[0], pbest0)
    assert new.f[0] == f0 and new.stall[0] == stall0


def test_clip_mode_evaluates_every_particle_inside_the_box():
    problem = catalogue.get_problem("himmelblau")
    algo = CLPSO(bounds="clip")
    task = make_task(problem, 50, iterations=100)
    state = algo.init(task)
    for _ in range(20):
        state = algo.step(task, state)
        assert np.all((state.pos >= problem.lower) & (state.pos <= problem.upper))
    assert task.evaluate.evaluations == 50 * 21


# (CL1)-(CL2) and the swarm memory -------------------------------------------------------------


def test_velocity_clamped_pbest_in_box_never_worse_and_consistent():
    problem = catalogue.get_problem("himmelblau")
    algo = CLPSO()
    task = make_task(problem, 60, iterations=100)
    state = algo.init(task)
    vmax = 0.2 * (problem.upper - problem.lower)
    for _ in range(30):
        new = algo.step(task, state)
        assert np.all(np.abs(new.V) <= vmax)
        assert np.all(new.f <= state.f)
        state = new
    assert np.all((state.X >= problem.lower) & (state.X <= problem.upper))
    np.testing.assert_allclose(state.f, problem.evaluate(state.X))


def test_inertia_weight_runs_from_w_start_to_w_end():
    # with c = tiny, V_new ~= w V_old: recover w at the first and last generation
    problem = RecordingFlat(2)
    algo = CLPSO(c=1e-12, bounds="clip")
    task = make_task(problem, 10, iterations=4)
    state = algo.init(task)
    ws = []
    for k in range(4):
        new = algo.step(task, state)
        ws.append(np.median(new.V / state.V))
        new.iteration = k + 1
        state = new
    np.testing.assert_allclose(ws, [0.9 - 0.5 * g / 4 for g in range(1, 5)], rtol=1e-6)


def test_nonfinite_values_count_as_worst_and_never_leak_into_pbest_values():
    r = minimize(CLPSO(), catalogue.get_problem("faulty_sphere"), population=40, iterations=40, seed=0)
    assert r.nonfinite > 0 and not np.isnan(r.f).any()
    finite = np.isfinite(r.f)
    assert finite.any() and np.all(r.X[finite, 0] <= 2.0) and np.all(r.X[finite, 0] >= -4.0)


def test_population_below_three_rejected():
    with pytest.raises(ConfigError, match="at least 3"):
        minimize(CLPSO(), catalogue.get_problem("himmelblau"), population=2, iterations=1, seed=0)


@pytest.mark.parametrize(
    "bad",
    [{"pc_min": 0.6}, {"bounds": "reflect"}, {"refreshing_gap": 0}, {"c": -1.0}, {"stall_counter": "x"}, {"m": 7}],
)
def test_bad_parameters_rejected(bad):
    with pytest.raises(ConfigError):
        get("clpso", **bad)


# seeded runs on 2-D problems --------------------------------------------------------------


def test_finds_the_four_himmelblau_minima():
    # measured: population 500, 100 iterations found all four in 100 of 100 seeds (0-99)
    problem = catalogue.get_problem("himmelblau")
    for seed in range(5):
        r = minimize(CLPSO(), problem, population=500, iterations=100, seed=seed)
        assert count_found(r.X, r.f, problem) == 4


def test_finds_the_25_optima_of_cec2015_f4(cec_data_dir):
    # measured: population 500, 200 iterations found all 25 in 30 of 30 seeds (0-29);
    # the paper reports CLPSO success rate 1.0 on F4 at 1000 x 500
    problem = catalogue.get_problem("cec2015_f4", data_dir=str(cec_data_dir))
    for seed in range(3):
        r = minimize(CLPSO(), problem, population=500, iterations=200, seed=seed)
        assert count_found(r.X, r.f, problem) == 25
