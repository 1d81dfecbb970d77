"""Eq. (3)'s neighbour query beside its arithmetic floor: is there a cut left in it?

The league profile (docs/cec2013.md) puts 73 % of ssa_rlns on F20 in the one k-nearest
query per iteration (:func:`rlns.operators.neighbourhood.nearest`, a cKDTree). This times
it against a compiled brute force that does only the arithmetic (every pairwise squared
distance, a sorted insertion of the k best per row; numba, one thread), on the league's
shape (n = 1000, k = 40) in 2, 5, 10 and 20 dimensions, on uniform and on clustered
populations (8 clusters of spread 1e-3, as late in a run). Process CPU time per query;
the ratio > 1 means the tree is faster. The brute force is a yardstick here, not used by rlns.

    python -m runners.bench knn
"""

from __future__ import annotations

import time

import numba
import numpy as np

from rlns.operators.neighbourhood import nearest

N, K, REPEATS = 1000, 40, 10


@numba.njit(cache=True, nogil=True)
def brute_force(X: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Distance-sorted k nearest of every row (itself included), by every pairwise distance."""
    n, d = X.shape
    index = np.empty((n, k), np.int64)
    square = np.empty((n, k))
    for i in range(n):
        filled = 0
        for j in range(n):
            s = 0.0
            for t in range(d):
                u = X[i, t] - X[j, t]
                s += u * u
            if filled < k:
                p = filled
                filled += 1
            elif s < square[i, k - 1]:
                p = k - 1
            else:
                continue
            while p > 0 and square[i, p - 1] > s:
                square[i, p], index[i, p] = square[i, p - 1], index[i, p - 1]
                p -= 1
            square[i, p], index[i, p] = s, j
    return np.sqrt(square), index


def population(kind: str, dim: int, rng: np.random.Generator) -> np.ndarray:
    if kind == "uniform":
        return rng.uniform(-5.0, 5.0, (N, dim))
    centres = rng.uniform(-5.0, 5.0, (8, dim))
    return centres[rng.integers(8, size=N)] + 1e-3 * rng.standard_normal((N, dim))


def cpu_per_call(fn, *args) -> float:
    start = time.process_time()
    for _ in range(REPEATS):
        fn(*args)
    return (time.process_time() - start) / REPEATS


def run() -> list[dict]:
    rng = np.random.default_rng(0)
    brute_force(rng.random((K + 1, 2)), K)  # compile before the clock
    rows = []
    for dim in (2, 5, 10, 20):
        for kind in ("uniform", "clustered"):
            X = population(kind, dim, rng)
            tree, brute = cpu_per_call(nearest, X, K), cpu_per_call(brute_force, X, K)
            same = np.array_equal(np.sort(nearest(X, K).index, axis=1), np.sort(brute_force(X, K)[1], axis=1))
            rows.append({
                "name": f"{dim}-D {kind}: brute force / cKDTree", "value": brute / tree, "unit": "x",
                "note": f"cKDTree {1e3 * tree:.1f} ms, brute force {1e3 * brute:.1f} ms per query; same neighbours: {same}",
            })
    return rows
