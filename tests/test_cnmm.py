"""CNMM (reconstruction, docs/algorithms/cnmm.md): close neighbours (CN1), close leaders
(CN2), the branch split by e (CN3), the mobility move (CN4)-(CN5), the DE trial (CN6) and
the greedy personal-best update with n evaluations per generation (CN7)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from rlns.algorithms.cnmm import (
    CNMM,
    CNMMParams,
    close_leaders,
    close_neighbours,
    de_trials,
    mobility_velocity,
    pick_two,
)
from rlns.errors import ConfigError
from rlns.metrics import count_found
from rlns.optimize import minimize
from rlns.catalogue import get_problem
from conftest import make_task


def two_clusters_and_a_loner(rng):
    """Five points near (0, 0), five near (10, 10), one alone at (-10, 10)."""
    a = rng.normal(0.0, 0.05, (5, 2))
    b = 10.0 + rng.normal(0.0, 0.05, (5, 2))
    return np.vstack([a, b, [[-10.0, 10.0]]])


# --- parameters ----------------------------------------------------------------------


def test_defaults_are_rlns_table4():
    p = CNMM().params
    assert (p.crossover_rate, p.scale_factor, p.de_probability, p.neighbour_radius) == (0.9, 0.5, 0.5, 0.1)


@pytest.mark.parametrize("bad", [{"crossover_rate": 1.5}, {"neighbour_radius": 0.0}, {"max_neighbours": 1}, {"e": 0.5}])
def test_invalid_parameters_are_rejected(bad):
    with pytest.raises(ConfigError):
        CNMM(**bad)


# --- (CN1) close neighbours ----------------------------------------------------------


def test_close_neighbours_stay_within_the_radius_and_exclude_self():
    P = two_clusters_and_a_loner(np.random.default_rng(1))
    idx, valid = close_neighbours(P, radius=1.0, max_neighbours=10)
    for i in range(5):
        assert set(idx[i][valid[i]]) == set(range(5)) - {i}
    for i in range(5, 10):
        assert set(idx[i][valid[i]]) == set(range(5, 10)) - {i}
    assert not valid[10].any()  # the loner has no close neighbour


def test_close_neighbours_are_the_nearest_when_capped():
    P = np.random.default_rng(2).random((30, 3))
    idx, valid = close_neighbours(P, radius=10.0, max_neighbours=5)
    d = np.linalg.norm(P[:, None] - P[None], axis=2)  # brute force, 30 x 30, test only
    np.fill_diagonal(d, np.inf)
    expected = np.argsort(d, axis=1)[:, :5]
    assert valid.sum(axis=1).tolist() == [5] * 30
    for i in range(30):
        assert set(idx[i][valid[i]]) == set(expected[i])


# --- (CN2) close leaders ---------------------------------------------------------------


def test_leader_is_the_best_close_neighbour_never_a_distant_better_one():
    P = two_clusters_and_a_loner(np.random.default_rng(3))
    f = np.array([5.0, 3.0, 4.0, 6.0, 7.0, 0.5, 0.2, 0.9, 0.4, 0.3, 9.0])
    idx, valid = close_neighbours(P, radius=1.0, max_neighbours=10)
    leader = close_leaders(f, idx, valid)
    # cluster A follows its own best (index 1, f = 3) although cluster B is far better
    assert leader[:5].tolist() == [1] * 5
    assert leader[5:10].tolist() == [6] * 5
    assert leader[10] == 10  # a loner is its own leader (a seed)
    seeds = np.flatnonzero(leader == np.arange(len(f)))
    assert seeds.tolist() == [1, 6, 10]


def test_ties_keep_the_particle_as_its_own_leader():
    P = np.array([[0.0, 0.0], [0.1, 0.0]])
    idx, valid = close_neighbours(P, radius=1.0, max_neighbours=5)
    assert close_leaders(np.array([1.0, 1.0]), idx, valid).tolist() == [0, 1]


# --- (CN4)-(CN5) mobility ---------------------------------------------------------------


def test_mobility_pulls_each_coordinate_towards_the_close_leader():
    rng = np.random.default_rng(4)
    p = dataclasses.replace(CNMMParams(), inertia=0.0, cognitive=0.0, social=1.5)
    x, pbest, leader = rng.normal(size=(200, 3)), rng.normal(size=(200, 3)), rng.normal(size=(200, 3))
    v = mobility_velocity(x, rng.normal(size=x.shape), pbest, leader, p, np.full(3, np.inf), rng)
    ratio = v / (leader - x)
    assert ratio.min() >= 0.0 and ratio.max() <= 1.5
    assert ratio.std() > 0.1  # one uniform factor per coordinate, not a constant


def test_velocity_is_clamped_and_inertia_alone_keeps_direction():
    rng = np.random.default_rng(5)
    x = rng.normal(size=(50, 2))
    v0 = rng.normal(size=(50, 2))
    v = mobility_velocity(x, v0, x, x, CNMMParams(), np.full(2, np.inf), rng)
    np.testing.assert_allclose(v, CNMMParams().inertia * v0)
    v = mobility_velocity(x, 100 * v0, x, x, CNMMParams(), np.full(2, 0.3), rng)
    assert np.abs(v).max() <= 0.3


# --- (CN6) DE trial -------------------------------------------------------------------------


def test_de_trial_crossover():
    rng = np.random.default_rng(6)
    pbest, a, b = (rng.normal(size=(100, 5)) for _ in range(3))
    mutant = pbest + 0.5 * (a - b)
    none = de_trials(pbest, a, b, dataclasses.replace(CNMMParams(), crossover_rate=0.0), rng)
    assert ((none != pbest).sum(axis=1) == 1).all()  # only the forced coordinate
    every = de_trials(pbest, a, b, dataclasses.replace(CNMMParams(), crossover_rate=1.0), rng)
    np.testing.assert_allclose(every, mutant)
    some = de_trials(pbest, a, b, CNMMParams(), rng)
    assert np.all((some == pbest) | (some == mutant))
    # CR = 0.9 of 5 coordinates (+ the forced one): mean taken ~ 4.6; sd over 500
    # coordinates ~ 0.013 of the share, so 0.05 is a wide margin
    assert abs((some == mutant).mean() - (0.9 + 0.1 / 5)) < 0.05


def test_difference_partners_are_two_distinct_close_neighbours():
    valid = np.array([[True, True, False, True], [False, True, False, False], [False] * 4])
    cols, has_two = pick_two(np.repeat(valid, 50, axis=0), np.random.default_rng(7))
    assert has_two.reshape(3, 50).all(axis=1).tolist() == [True, False, False]
    first = cols[:50]
    assert (first[:, 0] != first[:, 1]).all()
    assert np.isin(first, [0, 1, 3]).all()


# --- one generation: (CN3) branch split and (CN7) update --------------------------------------


def branch_taken(params, population=2000, seed=8):
    """Which particles took the DE branch in one step (their swarm position did not move)."""
    task = make_task(get_problem("himmelblau"), population, seed=seed)
    alg = CNMM(**params)
    state = alg.init(task)
    before = state.position.copy()
    after = alg.step(task, state)
    return np.all(after.position == before, axis=1), task


def test_e_splits_the_swarm_between_mobility_and_de():
    assert not branch_taken({"de_probability": 0.0})[0].any()
    assert branch_taken({"de_probability": 1.0})[0].all()  # every particle has >= 2 close neighbours here
    share = branch_taken({})[0].mean()
    # Binomial(2000, 0.5): sd of the share 0.011; 0.05 is 4.5 sd
    assert abs(share - 0.5) < 0.05


def test_one_evaluation_per_particle_per_generation():
    result = minimize(CNMM(), get_problem("himmelblau"), population=50, iterations=3, seed=0)
    assert result.evaluations == 50 * 4


def test_personal_bests_never_worsen_and_everything_stays_in_the_box():
    problem = get_problem("himmelblau")
    task = make_task(problem, 100, seed=9)
    alg = CNMM()
    state = alg.init(task)
    for _ in range(30):
        new = alg.step(task, state)
        assert (new.f <= state.f).all()
        for X in (new.X, new.position):
            assert (X >= problem.lower).all() and (X <= problem.upper).all()
        state = new


def test_nonfinite_values_are_survived():
    result = minimize(CNMM(), get_problem("faulty_sphere", dim=5), population=60, iterations=40, seed=0)
    assert result.nonfinite > 0
    assert np.isfinite(result.f.min()) and result.f.min() < 1.0


def test_runs_on_an_inverse_kinematics_problem():
    # only lower/upper/dim/evaluate are used, so a robot problem runs like any other
    problem = get_problem("puma560_ik")
    result = minimize(CNMM(), problem, population=40, iterations=10, seed=0)
    assert result.evaluations == 40 * 11 and result.X.shape == (40, problem.dim)
    assert np.isfinite(result.f).all() and (np.diff(result.history["best"]) <= 0).all()
    assert (result.X >= problem.lower).all() and (result.X <= problem.upper).all()


# --- seeded runs that locate every optimum --------------------------------------------------------


@pytest.mark.parametrize("seed", range(5))
def test_locates_all_four_himmelblau_optima(seed):
    # measured: all 4 optima found with |f| < 1e-6 in each of seeds 0..19 at this budget
    result = minimize(CNMM(), get_problem("himmelblau"), population=200, iterations=100, seed=seed)
    assert count_found(result.X, result.f, get_problem("himmelblau")) == 4


@pytest.mark.parametrize("seed", range(3))
def test_locates_all_25_optima_of_cec2015_f7(seed, cec_data_dir):
    # F7 (2-D, 25 global optima) is CNMM's best function in the RLNS paper (Table 6).
    # measured: all 25 found in each of seeds 0..9 at this budget (n = 300, 150 iterations)
    problem = get_problem("cec2015_f7")
    result = minimize(CNMM(), problem, population=300, iterations=150, seed=seed)
    assert count_found(result.X, result.f, problem) == 25
