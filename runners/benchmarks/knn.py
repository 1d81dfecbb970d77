"""Eq. (3)'s neighbour query beside its arithmetic floor: is there a cut left in it?

The league profile (docs/cec2013.md) puts 73 % of ssa_rlns on F20 in the one k-nearest
query per iteration (:func:`rlns.operators.neighbourhood.nearest`, a cKDTree). This times
it against a compiled brute force that does only the arithmetic (every pairwise squared
distance, a sorted insertion of the k best per row; numba, one thread), on the league's
shape (n = 1000, k = 40) in 2, 5, 10 and 20 dimensions, on uniform and on clustered
populations (8 clusters of spread 1e-3, as late in a run). Process CPU time per query;
the ratio > 1 means the tree is faster.

A second yardstick, ``candidates``, is the design that would keep the tree's answers bit
for bit: every squared distance summed in a quick order (the points in SIMD lanes), an upper
bound of the (k+1)-th smallest from the minima of 2(k+1) index classes (any k+1 points bound
it), the few points under the bound (times 1 + 1e-12, above any two orders' rounding) summed
again in cKDTree's own order (four interleaved partial sums) and sorted; a row whose k+1
nearest are not clear of (near) ties would go to the tree. Neither is used by rlns
(docs/cec2013.md, "League time").

    python -m runners.bench knn
"""

from __future__ import annotations

import time

import numba
import numpy as np

from rlns.algorithms.neighbour_kernels import class_bound, squared_distances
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


@numba.njit(cache=True, nogil=True)
def _tree_order_square(X: np.ndarray, a: int, q: np.ndarray) -> float:
    """cKDTree's squared distance: four interleaved partial sums, ((a0 + a1) + a2) + a3,
    then the remaining coordinates in turn."""
    d = X.shape[1]
    d4 = d - d % 4
    s = 0.0
    if d4:
        a0 = a1 = a2 = a3 = 0.0
        for c in range(0, d4, 4):
            t0, t1, t2, t3 = X[a, c] - q[c], X[a, c + 1] - q[c + 1], X[a, c + 2] - q[c + 2], X[a, c + 3] - q[c + 3]
            a0 += t0 * t0
            a1 += t1 * t1
            a2 += t2 * t2
            a3 += t3 * t3
        s = ((a0 + a1) + a2) + a3
    for c in range(d4, d):
        t = X[a, c] - q[c]
        s += t * t
    return s


@numba.njit(cache=True, nogil=True)
def candidates(X: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distance-sorted k nearest of every row by the filter described above, and whether
    each row is clear of ties (else the tree would answer it)."""
    n = len(X)
    XT = np.ascontiguousarray(X.T)
    s, low = np.empty(n), np.empty(2 * (k + 1))
    picked, exact = np.empty(n, np.int64), np.empty(n)
    index, square, clear = np.empty((n, k), np.int64), np.empty((n, k)), np.empty(n, np.bool_)
    for r in range(n):
        q = X[r]
        squared_distances(XT, q, n, s)
        bound = class_bound(s, n, k + 1, low) * (1.0 + 1e-12)
        m = 0
        for p in range(n):
            picked[m] = p
            m += s[p] <= bound
        for i in range(m):
            exact[i] = _tree_order_square(X, picked[i], q)
        order = np.argsort(exact[:m])
        ranked = exact[order]
        clear[r] = np.all(ranked[1 : k + 1] > ranked[:k] * (1.0 + 1e-9))
        index[r], square[r] = picked[order[:k]], ranked[:k]
    return index, np.sqrt(square), clear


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
    candidates(rng.random((3 * K, 2)), K)
    rows = []
    for dim in (2, 5, 10, 20):
        for kind in ("uniform", "clustered"):
            X = population(kind, dim, rng)
            tree, brute = cpu_per_call(nearest, X, K), cpu_per_call(brute_force, X, K)
            filtered = cpu_per_call(candidates, X, K)
            nb, (index, distance, clear) = nearest(X, K), candidates(X, K)
            same = np.array_equal(np.sort(nb.index, axis=1), np.sort(brute_force(X, K)[1], axis=1))
            bits = np.array_equal(index[clear], nb.index[clear]) and np.array_equal(distance[clear], nb.distance[clear])
            rows.append({
                "name": f"{dim}-D {kind}: brute force / cKDTree", "value": brute / tree, "unit": "x",
                "note": f"cKDTree {1e3 * tree:.1f} ms, brute force {1e3 * brute:.1f} ms per query; same neighbours: {same}",
            })
            rows.append({
                "name": f"{dim}-D {kind}: candidates / cKDTree", "value": filtered / tree, "unit": "x",
                "note": f"candidates {1e3 * filtered:.1f} ms per query; rows clear {clear.mean():.3f}, the tree's bits there: {bits}",
            })
    return rows
