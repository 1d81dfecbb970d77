"""The compiled nearest-neighbour searches answer as scipy's k-d tree does
(rlns/algorithms/neighbour_kernels.py), ties and near ties included: the crowding
replacement's nearest individual and CDE's ordered neighbourhoods, so CDE and CrowdingDE
runs give the same numbers on either path (rlns/algorithms/kernel_path.py). HillVallEA's
use of the k-nearest kernel (as sets) is tested in tests/test_hillvallea_kernels.py."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from rlns.algorithms import neighbour_kernels, kernel_path
from rlns.algorithms.cde import CDE, nearest_individuals, nearest_others
from rlns.algorithms.crowding_de import CrowdingDE
from rlns.optimize import minimize
from rlns.problems.cec2013 import make


@pytest.fixture
def compiled():
    kernel_path.use_compiled()
    yield
    kernel_path.use_numpy()  # a process's default: nothing compiled


def _tree(X, V):
    return cKDTree(X).query(V, k=1)[1]


@pytest.mark.parametrize("n, d", [(1, 3), (2, 1), (100, 1), (100, 2), (100, 10), (1000, 20)])
def test_uniform_points_get_the_trees_answer(n, d, compiled):
    rng = np.random.default_rng(n * d)
    X, V = rng.random((n, d)), rng.random((300, d))
    assert np.array_equal(nearest_individuals(X, V), _tree(X, V))


def test_ties_are_left_to_the_tree(compiled):
    """A lattice with queries at the midpoints of its cells: every nearest is a tie the
    compiled loop would settle by the first row; the tree settles some otherwise, and its
    answer is the one returned."""
    g = np.arange(6.0)
    X = np.array(np.meshgrid(g, g, indexing="ij")).reshape(2, -1).T[np.random.default_rng(1).permutation(36)]
    V = np.array(np.meshgrid(g[:-1] + 0.5, g[:-1] + 0.5, indexing="ij")).reshape(2, -1).T
    first_row, clear = neighbour_kernels.nearest_rows(X, V)
    assert not clear.any()
    tree = _tree(X, V)
    assert (first_row != tree).any()  # the case exists: a first-of-equals answer would differ
    assert np.array_equal(nearest_individuals(X, V), tree)


def test_near_ties_and_duplicates_are_left_to_the_tree(compiled):
    """0.4 is 0.1 from 0.3 and 0.5 but for rounding; 0.9 is held twice; NaN has no nearest."""
    X = np.array([[0.3], [0.5], [0.9], [0.9]])
    V = np.array([[0.4], [0.9], [0.2], [0.6], [np.nan]])
    _, clear = neighbour_kernels.nearest_rows(X, V)
    assert clear.tolist() == [False, False, True, True, False]
    assert np.array_equal(nearest_individuals(X, V[:-1]), _tree(X, V[:-1]))


@pytest.mark.parametrize("d", [neighbour_kernels.NEAREST_MIN_DIM, 20])
@pytest.mark.parametrize("m", [4, 50])
def test_neighbourhoods_are_the_trees_rows_in_its_order(d, m, compiled):
    """CDE's (NC1) neighbourhoods from the ordered kernel are the tree's rows, order
    included, on 1 000 points of which 200 are held twice and 300 lie in tight clusters (as
    late in a run): exactly the rows whose ``m + 1`` nearest (tree distances) have two
    within ``CLEAR_MARGIN`` of each other are unclear, and those go to the tree."""
    rng = np.random.default_rng(d + m)
    base = rng.random((500, d))
    tight = rng.random((3, d))[rng.integers(3, size=300)] + 1e-6 * rng.standard_normal((300, d))
    X = np.vstack([base, base[:200], tight])[rng.permutation(1000)]
    tree = cKDTree(X)
    _, clear = neighbour_kernels.nearest_all_pairs(X, X, m, True)
    square = np.asarray(tree.query(X, k=m + 1)[0]) ** 2  # the kernel compares squared distances
    tied = (square[:, 1:] <= square[:, :-1] * (1 + neighbour_kernels.CLEAR_MARGIN)).any(axis=1)
    assert 150 <= tied.sum() <= 800 and np.array_equal(~clear, tied)
    kernel_path.use_numpy()
    expected = nearest_others(tree, X, m)
    kernel_path.use_compiled()
    assert np.array_equal(nearest_others(tree, X, m), expected)


@pytest.mark.parametrize("algorithm", [CDE, CrowdingDE])
@pytest.mark.parametrize("function, evaluations", [(1, 50_000), (6, 20_000), (12, 10_000), (18, 20_000)])
def test_runs_give_the_same_numbers_on_both_paths(algorithm, function, evaluations, cec2013_data_dir):
    """Seeded runs; on F1 (1-D) CDE's population converges onto few optima, and some 4 000
    of its 80 000 nearest-individual questions are (near) ties left to the tree."""
    runs = []
    for use in (kernel_path.use_numpy, kernel_path.use_compiled):
        use()
        res = minimize(algorithm(), make(function), population=100, max_evaluations=evaluations, seed=4)
        runs.append((res.state.X, res.state.f, res.evaluations))
    kernel_path.use_numpy()
    (X0, f0, e0), (X1, f1, e1) = runs
    assert np.array_equal(X0, X1) and np.array_equal(f0, f1) and e0 == e1


@pytest.mark.parametrize("ordered", [False, True])
@pytest.mark.parametrize("k", [1, 4, 40])
@pytest.mark.parametrize("layout", ["distinct classes", "shuffled"])
def test_a_near_tie_at_the_kth_neighbour_is_unclear(k, layout, ordered):
    """The ``(k + 1)``-th nearest a relative 2e-11 (in squared distance) beyond the
    ``k``-th, not equal to it: the row is unclear however the rows are numbered. Numbered
    0 ... k, the ``k + 1`` nearest are the minima of distinct index classes, so the class
    bound *is* the ``(k + 1)``-th distance, and only a pool that keeps the values equal to
    the bound sees the tie. Moved to a clear gap behind the ``k``-th, the same point leaves
    the row clear, with the tree's rows (in its order, if ``ordered``)."""
    d, n = neighbour_kernels.NEAREST_MIN_DIM, 2 * (k + 1) + 5
    order = np.random.default_rng(k).permutation(n) if layout == "shuffled" else np.arange(n)
    Q = np.zeros((1, d))
    for gap, expect_clear in [(1e-11, False), (0.5, True)]:
        P = np.zeros((n, d))
        P[:, 0] = np.concatenate([np.arange(1.0, k + 1), [k * (1 + gap)], 10.0 * k + np.arange(n - k - 1)])
        P = P[order]
        near, clear = neighbour_kernels.nearest_all_pairs(P, Q, k, ordered)
        assert clear[0] == expect_clear
        if expect_clear:
            tree = np.asarray(cKDTree(P).query(Q, k=k)[1]).reshape(-1)
            assert np.array_equal(near[0], tree) if ordered else set(near[0]) == set(tree)
