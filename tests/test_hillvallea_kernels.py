"""The compiled HillVallEA kernels give the numbers of the numpy formulation they replaced,
bit for bit (rlns/algorithms/hillvallea_kernels.py), and so does the numpy path a process
takes until it compiles them (rlns/algorithms/hillvallea_numpy.py, kernel_path.py):
every test below runs on both paths (the ``path`` fixture).

The reference below is the array formulation AMaLGaM-Univariate had before the kernels
(commit fdb9ee1), kept here only as the oracle: both are run from equal states on equal
random numbers and every state array is compared exactly after every generation, over
dimensions and population sizes that take every summation order numpy uses (rows below
and above 8 terms, the members' axis with d == 1 and d > 1)."""

from __future__ import annotations

import copy
import warnings

import numpy as np
import pytest
from scipy.spatial import cKDTree

from rlns import find_optima
from rlns.algorithms import hillvallea_kernels as kernels
from rlns.algorithms import hillvallea_numpy, kernel_path, neighbour_kernels
from rlns.algorithms import hillvalley as hv
from rlns.algorithms.amalgam import (
    AMS_STEPS, DELTA_AMS, ETA_DEC, FITNESS_STD_TOL, MULTIPLIER_TOL, PARAM_STD_TOL, TAU, THETA_SDR, AMaLGaMUnivariate,
)  # fmt: skip
from rlns.problems.function import FunctionProblem


class NumpyAMaLGaM(AMaLGaMUnivariate):
    """The former numpy formulation of one generation (the oracle)."""

    def sample(self, s, rows, size, problem, rng):
        old_mean, mult = s.mean[rows], s.mult[rows]
        first_gen = s.generation[rows] == 0
        later, later_mult = rows, mult
        if first_gen.any():
            self._estimate_first(s, rows[first_gen])
            later, later_mult = rows[~first_gen], mult[~first_gen]
        if len(later):
            S, k = s.sel_X[later], s.sel_X.shape[1]
            mu = np.where((later_mult < 1.0)[:, None], s.best_X[later], S.sum(axis=1) / k)
            s.mean[later] = mu
            s.var[later] = np.full_like(mu, 0.01 * s.edge) if k == 1 else ((S - mu[:, None, :]) ** 2).sum(axis=1) / k
        mean = s.mean[rows]
        scale = np.sqrt(mult[:, None] * s.var[rows])
        Z = rng.standard_normal((len(rows), size - 1, problem.dim))
        new = np.minimum(np.maximum(mean[:, None, :] + scale[:, None, :] * Z, problem.lower), problem.upper)
        n_ams = min(int(0.5 * TAU * size), size - 1)
        shift = (DELTA_AMS * mult)[:, None] * (mean - old_mean)
        base = new[:, :n_ams, :]
        trials = base[None] + AMS_STEPS[:, None, None, None] * shift[None, :, None, :]
        ok = ((trials >= problem.lower) & (trials <= problem.upper)).all(axis=3)
        moved = base + AMS_STEPS[ok.argmax(axis=0)][:, :, None] * shift[:, None, :]
        new[:, :n_ams, :] = np.where(ok.any(axis=0)[:, :, None], moved, base)
        return new

    def update(self, s, rows, new, f_new, size):
        keep = max(int(TAU * size), 1)
        old_best, var = s.best_f[rows], s.var[rows]
        X = np.concatenate([s.best_X[rows][:, None, :], new], axis=1)
        f = np.concatenate([old_best[:, None], f_new], axis=1)
        order = np.argsort(f, axis=1, kind="stable")
        by_row = np.arange(len(rows))[:, None]
        X, f = X[by_row, order], f[by_row, order]
        better = f < old_best[:, None]
        count = better.sum(axis=1)
        improved = count > 0
        sd = np.sqrt(s.mult[rows, None] * var)
        total = np.where(better[:, :, None], X, 0.0).sum(axis=1)
        avg = np.divide(total, count[:, None], out=np.zeros_like(total), where=improved[:, None])
        z = np.divide(avg - s.mean[rows], sd, out=np.zeros_like(sd), where=sd > 0)
        sdr = np.where(improved, np.abs(z).max(axis=1), 0.0)
        nis_max = 25 + s.mean.shape[1]
        mult, nis = s.mult[rows], s.nis[rows]
        up = np.maximum(mult, 1.0)
        up = np.where(sdr > THETA_SDR, up / ETA_DEC, up)
        nis_down = np.where(mult <= 1.0, nis + 1, nis)
        down = np.where((mult > 1.0) | (nis_down >= nis_max), mult * ETA_DEC, mult)
        down = np.where((down < 1.0) & (nis_down < nis_max), 1.0, down)
        mult = np.where(improved, up, down)
        s.mult[rows], s.nis[rows] = mult, np.where(improved, 0, nis_down)
        s.best_X[rows], s.best_f[rows] = X[:, 0], f[:, 0]
        s.generation[rows] += 1
        if s.sel_X is None:
            s.sel_X, s.sel_f = np.empty((s.size, keep, X.shape[2])), np.empty((s.size, keep))
        S, F = X[:, :keep], f[:, :keep]
        s.sel_X[rows], s.sel_f[rows] = S, F
        mean_f = F.sum(axis=1) / keep
        m = np.abs(S.sum(axis=1) / keep).max(axis=1)
        sd = np.sqrt(var.max(axis=1))
        fm = np.abs(mean_f)
        dev = F - mean_f[:, None]
        std_f = np.sqrt((dev * dev).sum(axis=1) / keep)
        rel_f = np.divide(std_f, fm, out=np.zeros(len(F)), where=fm > 0)
        spread = np.divide(sd, m, out=sd.copy(), where=m > 0)
        s.converged[rows] = (spread < PARAM_STD_TOL) | ((keep > 1) & (rel_f < FITNESS_STD_TOL)) | (mult < MULTIPLIER_TOL)
        for r, value in zip(rows.tolist(), mean_f.tolist()):
            s.history[r].append(value)


@pytest.fixture(params=["compiled", "numpy"])
def path(request):
    """Run the test on the compiled kernels, then on the numpy formulation."""
    if request.param == "compiled":
        kernel_path.use_compiled()
    else:
        kernel_path.use_numpy()
    assert kernel_path.kernels() is (kernels if request.param == "compiled" else kernel_path.hillvallea_numpy)
    yield request.param
    kernel_path.use_numpy()  # a process's default: nothing compiled


STATE = ("mean", "var", "mult", "nis", "best_X", "best_f", "generation", "sel_X", "sel_f", "converged")


@pytest.mark.parametrize("dim, size", [(1, 8), (1, 40), (2, 11), (3, 60), (20, 35), (5, 400)])
def test_kernels_reproduce_the_numpy_generation_bit_for_bit(dim, size, path):
    # a sphere rounded to 4 decimals: ties (the stable sort), generations without improvement (c < 1, NIS)
    stepped = lambda X: np.round(((X - 0.3) ** 2).sum(axis=1), 4)  # noqa: E731
    problem = FunctionProblem(stepped, [(-2.0, 1.0)] * dim, vectorized=True)
    rng = np.random.default_rng(dim * 1000 + size)
    clusters = []
    for members in (1, 3, 12, 30):
        X = problem.sample_uniform(members, rng)
        f = problem.evaluate(X)
        order = np.argsort(f, kind="stable")
        clusters.append((X[order], f[order]))
    ours, oracle = AMaLGaMUnivariate(), NumpyAMaLGaM()
    s = ours.start(clusters, edge=0.05)
    t = copy.deepcopy(s)
    rng_s, rng_t = np.random.default_rng(7), np.random.default_rng(7)
    seen_up = seen_down = False
    for generation in range(250):
        rows = np.arange(s.size)[generation % 2 :: 1 + generation % 2]  # varying subsets of searches
        new_s = ours.sample(s, rows, size, problem, rng_s)
        new_t = oracle.sample(t, rows, size, problem, rng_t)
        assert np.array_equal(new_s, new_t)
        f_new = problem.evaluate(new_s.reshape(-1, dim)).reshape(new_s.shape[:2])
        ours.update(s, rows, new_s, f_new, size)
        oracle.update(t, rows, new_t, f_new.copy(), size)
        for name in STATE:
            assert np.array_equal(getattr(s, name), getattr(t, name)), (generation, name)
        assert s.history == t.history
        seen_up, seen_down = seen_up or (s.mult > 1.0).any(), seen_down or (s.mult < 1.0).any()
    assert seen_up and seen_down and s.converged.any()  # the multiplier rule and the termination test were exercised


@pytest.mark.parametrize("n", [1, 2, 7, 8, 9, 15, 16, 17, 127, 128, 129, 130, 255, 256, 257, 1000, 1031])
def test_add_reduce_sums_in_numpys_order(n):
    rng = np.random.default_rng(n)
    a = rng.standard_normal(n) * 10.0 ** rng.integers(-8, 8, n)  # magnitudes where the order shows
    assert kernels.add_reduce(a, True) == a.sum()  # a row: pairwise
    S = rng.standard_normal((2, n, 3)) * 10.0 ** rng.integers(-8, 8, (2, n, 3))
    assert all(kernels.add_reduce(S[r, :, c], False) == S.sum(axis=1)[r, c] for r in range(2) for c in range(3))  # d > 1
    S1 = S[:, :, :1]
    assert all(kernels.add_reduce(S1[r, :, 0], True) == S1.sum(axis=1)[r, 0] for r in range(2))  # d == 1: pairwise again


def _greedy(X, n, first):
    """Farthest-point selection updating every gap every step; ties: the first row."""
    chosen = [first]
    gap = ((X - X[first]) ** 2).sum(axis=1)
    for _ in range(n - 1):
        chosen.append(int(np.argmax(gap)))
        gap = np.minimum(gap, ((X - X[chosen[-1]]) ** 2).sum(axis=1))
    return np.array(chosen)


@pytest.mark.parametrize("d", [1, 2, 7, 8, 9, 15, 16, 17, 20, 33, 128, 129, 300])
def test_block_distances_sum_in_numpys_order(d):
    """The farthest-point kernel's SIMD-lane distances are numpy's row sums, bit for bit."""
    rng = np.random.default_rng(d)
    Y = rng.standard_normal((300, d)) * 10.0 ** rng.integers(-6, 6, (300, d))  # magnitudes where the order shows
    p = Y[7].copy()
    res = np.empty(128)
    for start, end in ((0, 128), (128, 256), (256, 300)):
        block = np.zeros((d, 128))
        block[:, : end - start] = Y[start:end].T
        kernels._block_distances(block, p, end - start, np.empty((8, 128)), res)
        assert np.array_equal(res[: end - start], ((Y[start:end] - p) ** 2).sum(axis=1))


@pytest.mark.parametrize("dim", [1, 3, 10, 20])
@pytest.mark.parametrize("dense_up_to", [0, 10**6])  # the numpy path's ball queries, its every-gap loop
def test_farthest_subset_matches_the_plain_greedy_selection(dim, dense_up_to, monkeypatch, path):
    """Either path (the compiled blocks with bounding boxes, or numpy's two loops) takes the
    points of updating every gap every step: 1 500 uniform points (blocks of 128 and a
    partial last one), and a lattice in leaf order, whose many equal gaps need the first."""
    monkeypatch.setattr(hillvallea_numpy, "FARTHEST_DENSE_POINTS", dense_up_to)
    X = np.random.default_rng(5).random((1500, dim))
    first = int(np.argmax(X[:, np.random.default_rng(1).integers(dim)]))
    assert np.array_equal(hv.farthest_subset(X, 700, np.random.default_rng(1)), _greedy(X, 700, first))
    side, spanned = {1: (900, 1), 3: (10, 3), 10: (2, 10), 20: (2, 10)}[dim]
    L = np.array(np.meshgrid(*[np.arange(side)] * spanned, indexing="ij"), dtype=float).reshape(spanned, -1).T
    L = np.hstack([L, np.zeros((len(L), dim - spanned))])[np.random.default_rng(2).permutation(len(L))]
    Y = L[cKDTree(L).indices]
    n = len(Y) // 2
    assert np.array_equal(kernel_path.kernels().farthest_points(Y, n, 0), _greedy(Y, n, 0))


def _tree_sets(P, Q, k):
    return [set(row) for row in np.asarray(cKDTree(P).query(Q, k=k)[1]).reshape(len(Q), k)]


@pytest.mark.parametrize("size", [999, 3000])  # one chunk of the kernel's, three
@pytest.mark.parametrize("dim", [neighbour_kernels.NEAREST_MIN_DIM, 10, 20])
def test_nearest_samples_are_the_trees_sets_and_ties_go_to_the_tree(dim, size):
    """The all-pairs kernel's ``k`` nearest (``ordered=False``) are the k-d tree's, as
    sets, on points two thirds of which are in coincident pairs, so that many queries
    (uniform ones, at a sample's own place) see their ``k``-th and ``(k + 1)``-th nearest
    tied: exactly those rows are reported unclear (a tie at the boundary, found with the
    tree's own distances), and ``nearest_samples`` takes them from the tree."""
    rng = np.random.default_rng(dim)
    third = size // 3
    P = np.vstack([np.repeat(rng.random((third, dim)), 2, axis=0), rng.random((size - 2 * third, dim))])[rng.permutation(size)]
    Q = np.vstack([rng.random((400, dim)), P[:300]])
    k = dim + 2 if dim % 2 else dim + 1  # odd, so the boundary can split a coincident pair
    near, clear = neighbour_kernels.nearest_all_pairs(P, Q, k, False)
    square = np.asarray(cKDTree(P).query(Q, k=k + 1)[0]) ** 2  # the kernel compares squared distances
    tied = square[:, k - 1] * (1 + neighbour_kernels.CLEAR_MARGIN) >= square[:, k]
    assert 50 <= tied.sum() <= 500 and np.array_equal(~clear, tied)
    expected = _tree_sets(P, Q, k)
    assert [set(row) for row in near[clear]] == [e for e, c in zip(expected, clear) if c]
    assert [set(row) for row in kernels.nearest_samples(P, Q, k)] == expected


@pytest.mark.parametrize("dim, n", [(neighbour_kernels.NEAREST_MIN_DIM - 1, 700), (10, 5), (10, 1100), (20, 1500)])
def test_scattered_sample_is_the_same_on_both_paths(dim, n):
    """The candidates kept and thinned are the same on either path: below
    ``NEAREST_MIN_DIM`` the compiled path asks the tree too; fewer earlier samples than
    ``d + 1``; samples in three labelled clusters and an unlabelled rest, so that
    rejections happen (chunks of 512 earlier samples and a partial last one)."""
    problem = FunctionProblem(lambda X: X.sum(axis=1), [(0.0, 1.0)] * dim, vectorized=True)
    rng = np.random.default_rng(dim)
    previous = rng.random((n, dim))
    centres = rng.random((3, dim))
    gaps = ((previous[:, None, :] - centres[None]) ** 2).sum(axis=2)
    labels = np.where(gaps.min(axis=1) < np.quantile(gaps.min(axis=1), 0.7), gaps.argmin(axis=1), -1)
    samples = []
    for use in (kernel_path.use_numpy, kernel_path.use_compiled):
        use()
        samples.append(hv.scattered_sample(problem, 400, previous, labels, np.random.default_rng(7)))
    kernel_path.use_numpy()
    assert samples[0].shape == (400, dim) and np.array_equal(samples[0], samples[1])


def _himmelblau(X):
    return (X[:, 0] ** 2 + X[:, 1] - 11) ** 2 + (X[:, 0] + X[:, 1] ** 2 - 7) ** 2


@pytest.mark.parametrize("fun, bounds", [(_himmelblau, [(-6, 6)] * 2), (lambda X: np.sum((X**2 - 1) ** 2, axis=1), [(-2, 2)] * 3)])
def test_find_optima_gives_the_same_answer_on_both_paths(fun, bounds):
    """A whole default run (HillVallEA's restarts, re-runs, polishing) on each path."""
    answers = []
    for use in (kernel_path.use_numpy, kernel_path.use_compiled):
        use()
        res = find_optima(fun, bounds, vectorized=True, seed=3)
        answers.append((res.x, res.fun, res.nfev, res.nit, res.message))
    kernel_path.use_numpy()
    (x0, f0, *rest0), (x1, f1, *rest1) = answers
    assert np.array_equal(x0, x1) and np.array_equal(f0, f1) and rest0 == rest1


def test_the_numpy_path_is_silent_on_non_finite_values(path):
    """A NaN region (+inf values, so inf - inf inside a selection) raises no warning on
    either path (the kernels never warn; the numpy path must not either)."""
    def holey(X):
        return np.where(X[:, 0] + X[:, 1] > 4.5, np.nan, _himmelblau(X))

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = find_optima(holey, [(-6, 6)] * 2, vectorized=True, seed=0)
    assert len(res.x) == 3
