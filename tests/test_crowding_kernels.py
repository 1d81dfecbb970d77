"""The crowding replacement's compiled nearest-individual search answers as scipy's k-d
tree does (rlns/algorithms/crowding_kernels.py), ties and near ties included, so CDE and
CrowdingDE runs give the same numbers on either path (rlns/algorithms/kernel_path.py)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from rlns.algorithms import crowding_kernels, kernel_path
from rlns.algorithms.cde import CDE, nearest_individuals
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
    first_row, clear = crowding_kernels.nearest_rows(X, V)
    assert not clear.any()
    tree = _tree(X, V)
    assert (first_row != tree).any()  # the case exists: a first-of-equals answer would differ
    assert np.array_equal(nearest_individuals(X, V), tree)


def test_near_ties_and_duplicates_are_left_to_the_tree(compiled):
    """0.4 is 0.1 from 0.3 and 0.5 but for rounding; 0.9 is held twice; NaN has no nearest."""
    X = np.array([[0.3], [0.5], [0.9], [0.9]])
    V = np.array([[0.4], [0.9], [0.2], [0.6], [np.nan]])
    _, clear = crowding_kernels.nearest_rows(X, V)
    assert clear.tolist() == [False, False, True, True, False]
    assert np.array_equal(nearest_individuals(X, V[:-1]), _tree(X, V[:-1]))


@pytest.mark.parametrize("algorithm", [CDE, CrowdingDE])
@pytest.mark.parametrize("function, evaluations", [(1, 50_000), (6, 20_000), (12, 10_000)])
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
