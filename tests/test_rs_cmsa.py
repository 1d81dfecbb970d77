"""RS-CMSA-ES and RS-CMSA-ESII (issue 23): the CMSA-ES core, the repelling rule, the
taboo-distance adaptation against hand computations, seeded CEC 2013 F6 runs, determinism
and bad parameters (docs/algorithms/rs_cmsa.md)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from rlns.algorithms import taboo
from rlns.algorithms.base import Task
from rlns.algorithms.cmsa import Subpopulation
from rlns.algorithms.rs_cmsa import RSCMSA
from rlns.algorithms.rs_cmsa_esii import ESIIState, RSCMSAESII
from rlns.catalogue import get_algorithm, get_problem
from rlns.errors import ConfigError
from rlns.objective import Objective
from rlns.optimize import minimize
from rlns.problems.base import Problem


class Basins(Problem):
    """``min_k |x - c_k|^2``: one quadratic basin around each centre, all minima 0."""

    def __init__(self, centres, half_width=4.0):
        self.centres = np.asarray(centres, dtype=float)
        self.dim = self.centres.shape[1]
        self.name, self.instance = "basins", {}
        self.lower, self.upper = np.full(self.dim, -half_width), np.full(self.dim, half_width)
        self.global_optima, self.f_star = self.centres, 0.0

    def evaluate(self, X):
        return ((X[:, None, :] - self.centres[None, :, :]) ** 2).sum(axis=2).min(axis=1)


def task_for(problem, seed=0, budget=None):
    return Task(problem, 1, 1, np.random.default_rng(seed), Objective(problem, budget), budget)


# --- the CMSA-ES core -------------------------------------------------------------------


STRATEGIES = {"rs_cmsa": lambda d: RSCMSA().strategy(d, 0.0), "rs_cmsa_esii": lambda d: RSCMSAESII().strategy(d)}


def run_cmsa(fun, mean, sigma, strategy, generations, target, seed=0):
    """Generations of one subpopulation (offspring plus elites, no taboo points) until its
    best value is below ``target``."""
    d = len(mean)
    sub = Subpopulation.start(np.asarray(mean, float), sigma, np.ones(d))
    rng = np.random.default_rng(seed)
    lo, hi = np.full(d, -np.inf), np.full(d, np.inf)
    for _ in range(generations):
        s, X = sub.draw(rng, strategy.lam, strategy.tau_sigma)
        f = fun(X)
        sub.recombine(np.vstack([X, sub.elite_X]), np.concatenate([s, sub.elite_s]), np.concatenate([f, sub.elite_f]), strategy, lo, hi)
        if sub.best_f < target:
            break
    return sub


@pytest.mark.parametrize("name", sorted(STRATEGIES))
def test_cmsa_converges_on_a_sphere(name):
    sub = run_cmsa(lambda X: (X**2).sum(axis=1), np.full(10, 3.0), 1.0, STRATEGIES[name](10), 3000, 1e-12)
    assert sub.best_f < 1e-12 and np.linalg.norm(sub.mean) < 1e-5
    assert sub.condition() < 30  # no axis is singled out on a sphere


@pytest.mark.parametrize("name", sorted(STRATEGIES))
def test_cmsa_learns_a_rotated_ellipsoid(name):
    d = 5
    R, _ = np.linalg.qr(np.random.default_rng(7).standard_normal((d, d)))
    scales = 10.0 ** (3.0 * np.arange(d) / (d - 1))  # axis ratio 1e3, condition 1e6

    def ellipsoid(X):
        return (((X @ R.T) * scales) ** 2).sum(axis=1)

    sub = run_cmsa(ellipsoid, np.full(d, 1.0), 0.5, STRATEGIES[name](d), 3000, 1e-12)
    assert sub.best_f < 1e-12
    # C approximates the inverse Hessian: its condition near 1e6 (seeds 0-2 gave 0.7e6 to
    # 3e6), its longest axis the ellipsoid's flattest direction (R's first row)
    assert 2e5 < sub.condition() < 1e7
    assert abs(sub.axes[:, -1] @ R[0]) > 0.99


# --- the repelling rule -----------------------------------------------------------------


def test_samples_avoid_taboo_regions_and_a_subpopulation_is_pushed_out_of_one():
    """A 2-D two-basin case: the subpopulation starts at the archived minimum (-2, 0); the
    taboo region (normalised distance 1) rejects every sample inside it, and the mean,
    which stays near the archived minimum without the taboo point, is pushed out of it."""
    problem = Basins([[-2.0, 0.0], [2.0, 0.0]])
    T, delta = np.array([[-2.0, 0.0], [0.0, 3.0]]), np.array([1.0, 1.0])
    alg = RSCMSAESII()
    strategy = alg.strategy(2)

    def generations(taboo_points, seed, n=10):
        """Smallest sample ratio to (-2, 0) and the mean's mean normalised distance to it."""
        task = task_for(problem, seed=seed)
        sub = Subpopulation.start(np.array([-2.0, 0.0]), 0.05, problem.upper - problem.lower)
        ratios, L = [], []
        for _ in range(n):
            s, X = alg._sample(task, sub, strategy, taboo_points, delta[: len(taboo_points)])
            ratios.append(taboo.taboo_ratios(sub, X, T[:1], delta[:1]).min())
            sub.recombine(X, s, problem.evaluate(X), strategy, problem.lower, problem.upper)
            L.append(sub.distances(sub.mean[None, :], T[:1])[0, 0])
        return min(ratios), np.mean(L)

    free = np.array([generations(T[:0], seed) for seed in range(4)])
    pushed = np.array([generations(T, seed) for seed in range(4)])
    # seeds 0-3 measured: smallest ratio free 0.13-0.41, taboo 0.99-1.02 (the region shrinks
    # 0.5 % per rejection); mean distance free 0.28-0.71 (average 0.50), taboo 1.4-2.1
    assert free[:, 0].min() < 0.5 and pushed[:, 0].min() > 0.95
    assert free[:, 1].mean() < 0.75 and pushed[:, 1].mean() > 1.2


def test_accept_in_order_shrinks_after_each_rejection():
    accepted, factor = taboo.accept_in_order(np.array([2.0, 0.5, 0.995, 0.98, 0.989]), 1.0, 0.99)
    # 0.5 < 1 (reject, factor .99), 0.995 >= .99, 0.98 < .99 (reject, .9801), 0.989 >= .9801
    assert accepted.tolist() == [True, False, True, False, True] and factor == pytest.approx(0.99**2)


def test_criticality_is_the_normal_mass_of_the_taboo_interval():
    # Phi(L + d) - Phi(L - d) with L = 0, d = 1: 0.682689...; far away: ~0
    c = taboo.criticality(np.array([0.0, 10.0]), np.array([1.0, 1.0]))
    assert c[0] == pytest.approx(0.6826894921) and c[1] < 1e-15


def test_infeasible_samples_are_redrawn_in_the_box_part_symmetric_about_the_mean():
    rng = np.random.default_rng(0)
    lo, hi, m = np.zeros(2), np.ones(2), np.array([0.9, 0.2])
    X = np.tile([[1.5, -0.5]], (2000, 1))
    R = taboo.repair(X, m, lo, hi, rng)
    assert R[:, 0].min() >= 0.8 and R[:, 0].max() <= 1.0  # [2 m - 1, 1] = [0.8, 1]
    assert R[:, 1].min() >= 0.0 and R[:, 1].max() <= 0.4  # [0, 2 m] = [0, 0.4]
    assert abs(R[:, 0].mean() - 0.9) < 0.01 and abs(R[:, 1].mean() - 0.2) < 0.01  # uniform: se ~0.001-0.003


# --- the taboo-distance adaptation against hand computations ----------------------------


def test_esii_adaptation_by_hand():
    delta, tau = np.array([1.0, 2.0, 0.5]), np.sqrt(1 / 2)
    # the second archived minimum re-found: h = (-(1 - .5)/2, 1, -(1 - .5)/2), delta exp(tau h)
    old = taboo.adapt_esii(delta, np.array([0, 1, 0]), "old", tau, 0.5, 0.5)
    np.testing.assert_allclose(old, [0.8379668855787558, 4.056229963294945, 0.4189834427893779], rtol=1e-12)
    # no global minimum: every delta times exp(-tau 0.5 / 3)
    local = taboo.adapt_esii(delta, np.zeros(3), "local", tau, 0.5, 0.5)
    np.testing.assert_allclose(local, [0.88882836246845, 1.7776567249369, 0.444414181234225], rtol=1e-12)
    assert np.array_equal(taboo.adapt_esii(delta, np.zeros(3), "new", tau, 0.5, 0.5), delta)


def test_rs17_adaptation_by_hand():
    # hits (2, 0, 1) of 3 global subpopulations, alpha_new .5: e = hits - .5 = (1.5, -.5, .5)
    tau = np.sqrt(1 / 3)
    out = taboo.adapt_rs17(np.array([1.0, 2.0, 0.5]), np.array([2.0, 0.0, 1.0]), 3, tau, 0.5)
    np.testing.assert_allclose(out, [1 * 2.5**tau, 2 * 1.5**-tau, 0.5 * 1.5**tau], rtol=1e-12)
    np.testing.assert_allclose(out, [1.6972693597991293, 1.5825726640713356, 0.6318825180686454], rtol=1e-12)


def test_esii_restart_end_counts_the_refound_basin_and_adapts_as_by_hand():
    """The wiring: a subpopulation ending in the basin of the second of three archived
    minima leaves the archive's size alone and updates the distances as computed above."""
    problem = Basins([[-3.0, -3.0], [0.0, 3.0], [3.0, -3.0]])
    alg = RSCMSAESII()
    state = ESIIState(X=np.empty((0, 2)), f=np.empty(0), radius=0.5, radius_used=0.5)
    state.archive = taboo.Archive(problem.centres.copy(), np.zeros(3), np.array([1.0, 2.0, 0.5]))
    sub = Subpopulation.start(np.array([0.0, 3.0]), 0.1, np.ones(2))
    sub.best_X, sub.best_f, sub.iteration = np.array([1e-4, 3.0]), 1e-8, 50
    state.sub, state.best = sub, 0.0
    alg._end_restart(task_for(problem), state)
    np.testing.assert_allclose(state.archive.delta, [0.8379668855787558, 4.056229963294945, 0.4189834427893779], rtol=1e-12)
    assert len(state.archive.f) == 3 and state.sub is None
    assert state.default_delta == pytest.approx(np.percentile(state.archive.delta, 10))


def test_esii_restart_end_archives_a_new_basin_with_the_default_distance():
    problem = Basins([[-3.0, -3.0], [3.0, 3.0]])
    alg = RSCMSAESII()
    state = ESIIState(X=np.empty((0, 2)), f=np.empty(0), radius=0.5, radius_used=0.5, default_delta=0.7)
    state.archive = taboo.Archive(problem.centres[:1].copy(), np.zeros(1), np.array([1.5]))
    sub = Subpopulation.start(np.array([3.0, 3.0]), 0.1, np.ones(2))
    sub.best_X, sub.best_f, sub.iteration = np.array([3.0, 3.0]), 0.0, 50
    state.sub = sub
    alg._end_restart(task_for(problem), state)
    np.testing.assert_array_equal(state.archive.delta, [1.5, 0.7])
    np.testing.assert_array_equal(state.archive.X[1], [3.0, 3.0])


# --- seeded runs ------------------------------------------------------------------------


@pytest.mark.parametrize("cls", [RSCMSAESII, RSCMSA])
def test_seeded_run_finds_all_18_optima_of_cec2013_f6(cec2013_data_dir, cls):
    from rlns.metrics import cec2013_count
    from rlns.problems.cec2013 import make

    problem = make(6, data_dir=str(cec2013_data_dir))
    res = minimize(cls(), problem, population=1, seed=0, max_evaluations=problem.max_evaluations)
    assert res.evaluations <= problem.max_evaluations == 200_000
    assert cec2013_count(res.X, res.f, problem, accuracy=1e-4) == 18


@pytest.mark.parametrize("name", ["rs_cmsa", "rs_cmsa_esii"])
def test_same_seed_same_archive_another_seed_another(name):
    problem = get_problem("himmelblau")
    runs = [minimize(get_algorithm(name), problem, population=1, seed=s, max_evaluations=6000) for s in (5, 5, 6)]
    a, b, c = runs
    np.testing.assert_array_equal(a.X, b.X)
    np.testing.assert_array_equal(a.f, b.f)
    assert a.evaluations == b.evaluations and len(a.f) >= 2  # himmelblau: four minima
    assert not np.array_equal(a.X, c.X)


# --- bad input --------------------------------------------------------------------------


@pytest.mark.parametrize(
    "cls, values, field",
    [
        (RSCMSA, {"population_factor": 0.0}, "algorithm.population_factor"),
        (RSCMSA, {"taboo_shrink": 1.0}, "algorithm.taboo_shrink"),
        (RSCMSA, {"expected_minima": 0}, "algorithm.expected_minima"),
        (RSCMSAESII, {"population_factor": -6.0}, "algorithm.population_factor"),
        (RSCMSAESII, {"taboo_shrink": 0.0}, "algorithm.taboo_shrink"),
        (RSCMSAESII, {"target_new_fraction": 1.0}, "algorithm.target_new_fraction"),
    ],
)
def test_bad_parameters_name_the_field(cls, values, field):
    with pytest.raises(ConfigError, match=field):
        cls(**values)


@pytest.mark.parametrize(
    "override, field",
    [
        ("algorithm=rs_cmsa algorithm.expected_minima=-1", "algorithm.expected_minima"),
        ("algorithm=rs_cmsa algorithm.population_factor=0", "algorithm.population_factor"),
        ("algorithm=rs_cmsa_esii algorithm.taboo_shrink=1.5", "algorithm.taboo_shrink"),
    ],
)
def test_bad_parameters_exit_2_naming_the_field_and_write_nothing(tmp_path, override, field):
    out = subprocess.run(
        [sys.executable, "-m", "rlns.cli.run", *override.split(), "problem=himmelblau", "budget.evaluations=500",
         "budget.population=10", "seeds=1", "runner.workers=1", f"runner.results_dir={tmp_path / 'r'}"],
        capture_output=True, text=True,
    )
    assert out.returncode == 2, out.stderr
    assert field in out.stderr
    assert not (tmp_path / "r").exists()


# --- speed changes that must leave every number alone -------------------------------------


def test_accept_in_order_without_rejections_keeps_the_factor():
    accepted, factor = taboo.accept_in_order(np.array([1.5, np.inf, 1.0]), 1.0, 0.5)
    assert accepted.all() and factor == 1.0
    accepted, factor = taboo.accept_in_order(np.array([1.5, 0.2, 1.0]), 1.0, 0.5)
    assert accepted.tolist() == [True, False, True] and factor == 0.5


def sequential_centres(rng, A, delta, n, d, d0, shrink):
    """RS-CMSA's restart centres drawn one candidate at a time (the code before the batched
    draw): the reference the batched search must match bit for bit, rng state included."""
    sigma, centres, rejected = 0.25, np.empty((0, d)), 0
    while len(centres) < n:
        u = rng.random(d)
        ok = np.all(np.linalg.norm(A - u, axis=1) >= (delta + 2.0 * d0) * sigma)
        ok = ok and np.all(np.linalg.norm(centres - u, axis=1) >= 3.0 * d0 * sigma)
        if ok:
            centres, rejected = np.vstack([centres, u]), 0
        else:
            rejected += 1
            if rejected > 100:
                sigma, rejected = sigma * shrink, 0
    return centres, sigma


@pytest.mark.parametrize("d, archived, n", [(2, 0, 10), (2, 30, 10), (3, 200, 10), (1, 5, 3)])
def test_batched_restart_centres_are_the_sequential_draws(d, archived, n):
    """Crowded archives force rejections and shrinks of sigma; the batched search gives the same
    centres, the same sigma and leaves the generator where one draw per candidate would."""
    problem = Basins(np.zeros((1, d)), half_width=1.0)
    X = np.random.default_rng(7).uniform(-1.0, 1.0, (archived, d))
    alg = RSCMSA(expected_minima=n)
    state = RSCMSA().init(task_for(problem, budget=10_000))
    state.archive = taboo.Archive(X, np.zeros(archived), np.full(archived, 2.0))
    state.d0, state.n_subpops = 1.5, n
    task = task_for(problem, seed=3)
    alg._start(task, state)
    rng = np.random.default_rng(3)
    centres, sigma = sequential_centres(rng, (X + 1.0) / 2.0, state.archive.delta, n, d, 1.5, 0.99 ** (1.0 / d))
    assert np.array_equal(np.array([s.mean for s in state.subs]), -1.0 + 2.0 * centres)
    assert state.subs[0].sigma == sigma
    assert task.rng.random() == rng.random()
