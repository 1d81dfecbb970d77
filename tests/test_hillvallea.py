"""HillVallEA (docs/algorithms/hillvallea.md): the hill-valley test and clustering on hand-built
functions with two basins or one, the archive's duplicate rule, AMaLGaM-Univariate on a
sphere, the restart scheme's determinism, and a seeded run that finds all 18 global optima
of CEC 2013 F6 (Shubert 2-D).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rlns.algorithms import hillvalley as hv
from rlns.algorithms.amalgam import AMaLGaMUnivariate, recommended_size
from rlns.algorithms.hillvallea import HillVallEA
from rlns.catalogue import get_algorithm
from rlns.errors import ConfigError
from rlns.optimize import minimize
from rlns.problems.base import Problem

ROOT = Path(__file__).resolve().parents[1]


class Counting:
    """An objective that counts rows (what the algorithm spends)."""

    def __init__(self, fn):
        self.fn, self.evaluations = fn, 0

    def __call__(self, X):
        self.evaluations += len(X)
        return self.fn(np.asarray(X))


def double_well(X):  # 1-D: minima at x = -1 and x = +1, a hill at 0
    return (X[:, 0] ** 2 - 1.0) ** 2


def bowl(X):  # one basin in any dimension
    return (X**2).sum(axis=1)


def two_holes(X):  # 2-D: Gaussian holes at (-2, 0) and (2, 0), a ridge between
    return -np.exp(-((X - [-2.0, 0.0]) ** 2).sum(axis=1)) - np.exp(-((X - [2.0, 0.0]) ** 2).sum(axis=1))


class Box(Problem):
    def __init__(self, fn, lower, upper):
        self.fn, self.lower, self.upper = fn, np.asarray(lower, float), np.asarray(upper, float)
        self.dim, self.name, self.instance = len(self.lower), "box", {}
        self.global_optima = np.empty((0, self.dim))

    def evaluate(self, X):
        return self.fn(X)


def _pair(fn, a, b, trials):
    xa, xb = np.atleast_2d(np.asarray(a, float)), np.atleast_2d(np.asarray(b, float))
    ev = Counting(fn)
    same, _ = hv.hill_valley_test(ev, xa, fn(xa), xb, fn(xb), np.array([trials]))
    return bool(same[0]), ev.evaluations


# --- the hill-valley test ([HV18] Algorithm 1) -----------------------------------------


def test_one_dimensional_two_basins_are_split_and_one_basin_is_joined():
    assert _pair(double_well, [-1.0], [1.0], 1) == (False, 1)  # x = 0 is a hill
    assert _pair(bowl, [-1.0], [1.0], 5)[0] is True
    # the same two points of the double well, seen through one interior point off the hill
    assert _pair(double_well, [-1.0], [0.9], 3)[0] is False


def test_two_dimensional_two_basins_are_split_and_one_basin_is_joined():
    assert _pair(two_holes, [-2.0, 0.0], [2.0, 0.0], 1)[0] is False
    assert _pair(two_holes, [-2.0, 0.0], [-1.5, 0.3], 5)[0] is True
    assert _pair(bowl, [-1.0, 2.0], [1.5, -1.0], 5)[0] is True


def test_the_test_stops_at_the_first_worse_interior_point():
    # 9 interior points between -1 and 1: the 5th is x = 0, the first worse than both ends
    same, evaluations = _pair(double_well, [-1.0], [1.0], 9)
    assert not same and evaluations <= 9
    same, evaluations = _pair(bowl, [-1.0], [1.0], 9)
    assert same and evaluations == 9


def test_batched_pairs_give_the_verdicts_and_costs_of_single_pairs():
    rng = np.random.default_rng(3)
    xa, xb = rng.uniform(-2, 2, (40, 1)), rng.uniform(-2, 2, (40, 1))
    trials = rng.integers(1, 7, 40)
    ev = Counting(double_well)
    same, _ = hv.hill_valley_test(ev, xa, double_well(xa), xb, double_well(xb), trials)
    singles = [_pair(double_well, a, b, t) for a, b, t in zip(xa, xb, trials)]
    assert list(same) == [s for s, _ in singles]
    assert ev.evaluations == sum(n for _, n in singles)


# --- hill-valley clustering ([HV18] Algorithm 2) ---------------------------------------


def _cluster(fn, X):
    f = fn(X)
    order = np.argsort(f)
    X, f = X[order], f[order]
    return hv.hill_valley_clustering(X, f, np.zeros(len(f), bool), Counting(fn), 4.0 / len(X) ** (1 / X.shape[1])), X


def test_clustering_finds_two_basins_of_the_double_well_and_one_of_a_bowl():
    X = np.random.default_rng(0).uniform(-2, 2, (60, 1))
    c, Xs = _cluster(double_well, X)
    assert c.count == 2
    assert set(np.sign(Xs[c.labels == 0, 0])) != set(np.sign(Xs[c.labels == 1, 0]))
    c, _ = _cluster(bowl, X)
    assert c.count == 1


def test_clustering_in_two_dimensions_two_holes_and_one_bowl():
    X = np.random.default_rng(1).uniform(-4, 4, (150, 2))
    X = X[np.abs(X[:, 0]) < 3.5]
    c, Xs = _cluster(two_holes, X)
    best = [Xs[c.labels == k][0] for k in range(c.count)]
    left = [b for b in best if b[0] < -1]
    right = [b for b in best if b[0] > 1]
    assert left and right  # the two holes are in different clusters
    assert _cluster(bowl, X)[0].count == 1


def test_nearest_better_matches_brute_force():
    X = np.random.default_rng(2).random((300, 3))
    idx, dist = hv.nearest_better(X, 4)
    for i in range(1, 300):
        d = np.linalg.norm(X[:i] - X[i], axis=1)
        k = min(4, i)
        assert list(idx[i, :k]) == list(np.argsort(d)[:k])
        np.testing.assert_allclose(dist[i, :k], np.sort(d)[:k], rtol=1e-12)
    assert idx[0, 0] == -1


# --- the elitist archive ([HV18] 4.3) ---------------------------------------------------


def test_archive_keeps_one_optimum_per_basin_and_the_better_duplicate():
    arch = hv.EliteArchive.empty(1, tolerance=1e-5)
    ev = Counting(double_well)
    X = np.array([[-1.0], [1.0]])
    assert arch.add(ev, X, double_well(X)) == 2  # distinct basins
    dup = np.array([[1.0 + 1e-4]])  # same basin as +1, slightly worse (within the tolerance)
    assert arch.add(ev, dup, double_well(dup)) == 0
    assert len(arch.f) == 2 and sorted(arch.X[:, 0]) == [-1.0, 1.0]
    better = np.array([[-1.0 + 1e-7]])
    arch.X[0], arch.f[0] = [-1.0 + 1e-3], double_well(np.array([[-1.0 + 1e-3]]))[0]
    assert arch.add(ev, better, double_well(better)) == 0  # replaces the worse elite of its basin
    assert np.isclose(arch.X[:, 0], -1.0 + 1e-7).any()


def test_archive_ignores_local_optima_and_is_emptied_by_a_clearly_better_optimum():
    arch = hv.EliteArchive.empty(1, tolerance=1e-5)
    fn = lambda X: double_well(X) + 0.5 * (X[:, 0] > 0)  # noqa: E731  +1 is only local
    ev = Counting(fn)
    X = np.array([[1.0]])
    assert arch.add(ev, X, fn(X)) == 1  # the best seen so far
    X = np.array([[-1.0], [1.0]])
    assert arch.add(ev, X, fn(X)) == 1
    assert arch.X.tolist() == [[-1.0]]


# --- AMaLGaM-Univariate ([AM13]) --------------------------------------------------------


def test_amalgam_univariate_converges_on_a_sphere():
    problem = Box(lambda X: ((X - 0.3) ** 2).sum(axis=1), [-5.0] * 4, [5.0] * 4)
    rng = np.random.default_rng(0)
    X = problem.sample_uniform(20, rng)
    f = problem.evaluate(X)
    order = np.argsort(f)
    core = AMaLGaMUnivariate()
    s = core.start([(X[order], f[order])], edge=1.0)
    size, rows = recommended_size(4), np.array([0])
    assert size == 20  # 10 sqrt(4)
    for generation in range(400):  # noqa: B007 (read after the loop: it stopped before 400)
        if core.terminated(s, rows)[0]:
            break
        new = core.sample(s, rows, size, problem, rng)
        core.update(s, rows, new, problem.evaluate(new[0])[None], size)
    assert s.best_f[0] < 1e-10
    np.testing.assert_allclose(s.best_X[0], 0.3, atol=1e-5)
    assert generation < 400  # it stopped by its own termination rule


# --- the algorithm --------------------------------------------------------------------


def test_config_builds_hillvallea_with_the_shortcut_off():
    alg = get_algorithm("hillvallea")
    assert type(alg) is HillVallEA and alg.params.stop_at_known_optima is False
    with pytest.raises(ConfigError, match="algorithm.tolerance"):
        HillVallEA(tolerance=0.0)


# --- a seeded run on CEC 2013 F6 (Shubert 2-D, 18 global optima) ------------------------


def test_seeded_run_finds_all_18_optima_of_cec2013_f6(cec2013_data_dir):
    from rlns.metrics import cec2013_count
    from rlns.problems.cec2013 import make

    problem = make(6, data_dir=str(cec2013_data_dir))
    res = minimize(HillVallEA(), problem, population=1, seed=0, max_evaluations=problem.max_evaluations)
    assert res.evaluations <= problem.max_evaluations == 200_000
    assert cec2013_count(res.X, res.f, problem, accuracy=1e-4) == 18 == len(res.f)  # every optimum, once
