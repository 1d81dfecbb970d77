"""The compiled k-nearest search (``neighbour_kernels.nearest_all_pairs``) against scipy's
k-d tree, on the two questions rlns asks it.

- HillVallEA's rejection test (``hillvalley.scattered_sample``): for each of 2N uniform
  candidates, the ``d + 1`` nearest of all earlier samples, as a set. On the league's
  F18-F20 (10-D, 20-D; up to 32 768 earlier samples) the tree took about a fifth of a
  HillVallEA run (docs/cec2013.md, "League time").
- CDE's neighbourhoods ((NC1), ``cde.nearest_others``): each of 1 000 individuals' ``m``
  nearest (m = 50 falling to 20 over a league run), in the tree's order.

In 10-20 dimensions the tree prunes little and costs more per pair than comparing every
pair in a compiled loop; below ``NEAREST_MIN_DIM`` dimensions the callers keep the tree.
Uniform points; the share of rows clear of (near) ties and whether those agree with the
tree are printed. Process CPU time, best of a few calls; the kernel is compiled before the
clock.

    python -m runners.bench nearest_samples
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from rlns.algorithms import neighbour_kernels
from runners.benchmarks.farthest import cpu

SAMPLES = ((5, 16384), (8, 16384), (10, 4096), (10, 16384), (20, 8192), (20, 32768))  # (dimension, earlier samples)
CANDIDATES = 4000
NEIGHBOURHOODS = ((3, 50), (5, 50), (10, 50), (20, 50), (20, 20))  # (dimension, m) on 1 000 individuals


def _tree(P, Q, k):
    return np.asarray(cKDTree(P).query(Q, k=k)[1]).reshape(len(Q), k)


def _best(fn, *args, repeats: int):
    return min((cpu(fn, *args) for _ in range(repeats)), key=lambda r: r[0])


def _row(name, P, Q, k, ordered, repeats):
    tree_s, a = _best(_tree, P, Q, k, repeats=repeats)
    kernel_s, (b, clear) = _best(neighbour_kernels.nearest_all_pairs, P, Q, k, ordered, repeats=repeats)
    same = np.array_equal(a[clear], b[clear]) if ordered else all(set(x) == set(y) for x, y in zip(a[clear], b[clear]))
    return {
        "name": f"{name}: tree / all pairs", "value": tree_s / kernel_s, "unit": "x",
        "note": f"tree {tree_s * 1e3:.1f} ms, all pairs {kernel_s * 1e3:.1f} ms; {clear.mean():.1%} clear, same answers: {same}",
    }  # fmt: skip


def run() -> list[dict]:
    neighbour_kernels.compile_all()
    rows = []
    for dim, size in SAMPLES:
        rng = np.random.default_rng(dim)
        P, Q = rng.random((size, dim)), rng.random((CANDIDATES, dim))
        rows.append(_row(f"nearest samples {dim}-D, {size} rows, {CANDIDATES} candidates, k = {dim + 1}", P, Q, dim + 1, False, 1))
    for dim, m in NEIGHBOURHOODS:
        X = np.random.default_rng(dim + m).random((1000, dim))
        rows.append(_row(f"CDE neighbourhoods {dim}-D, 1000 individuals, m = {m}", X, X, m, True, 5))
    return rows
