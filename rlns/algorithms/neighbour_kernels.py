"""Compiled (numba) nearest-neighbour searches whose answers are scipy's k-d tree's.

- :func:`nearest_rows` -- the individual nearest each trial, for the crowding replacement
  of CDE and CrowdingDE (:func:`rlns.algorithms.cde.crowding_replace`). A crowding round
  asks it for a batch of 100 trials against 100 individuals; the tree takes some 100-300 us,
  comparing every pair in a compiled loop (the individuals in SIMD lanes) a fraction.
- :func:`nearest_all_pairs` -- the ``k`` nearest rows of a set for each query: CDE's
  neighbourhoods ((NC1), :func:`rlns.algorithms.cde.nearest_others`, ordered) and
  HillVallEA's rejection test of new candidates
  (:func:`rlns.algorithms.hillvallea_kernels.nearest_samples`, as sets). From
  ``NEAREST_MIN_DIM`` dimensions, where the tree prunes little, it is 2-7x faster.

The answer must be the tree's. Both compare squared distances summed in another order than
the tree's, so a row whose answer hangs on two distances within a relative ``CLEAR_MARGIN``
(a tie, or a near one where the two computations' rounding could disagree) is reported
*unclear*, and the caller asks the tree for it. Elsewhere the answer is the same whatever
the order of the sums, so it is the tree's bit for bit (tests/test_neighbour_kernels.py).
"""

from __future__ import annotations

import numba
import numpy as np

CLEAR_MARGIN = 1e-9  # relative gap between two squared distances an answer hangs on
jit = numba.njit(cache=True, nogil=True)


@jit
def squared_distances(points: np.ndarray, q: np.ndarray, w: int, out: np.ndarray) -> None:
    """``out[:w]``: the squared distances to ``q`` of the first ``w`` columns of ``points``
    (d, m), summed over the coordinates in turn, the points in SIMD lanes."""
    for i in range(w):
        t = points[0, i] - q[0]
        out[i] = t * t
    for c in range(1, points.shape[0]):
        for i in range(w):
            t = points[c, i] - q[c]
            out[i] += t * t


@jit
def nearest_rows(X: np.ndarray, V: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each row of ``V``: the row of ``X`` at the smallest squared Euclidean distance
    (the first of equals) and whether that answer is clear of a (near) tie."""
    n = len(X)
    XT = np.ascontiguousarray(X.T)
    dist = np.empty(n)
    nearest = np.empty(len(V), np.int64)
    clear = np.empty(len(V), np.bool_)
    for r in range(len(V)):
        squared_distances(XT, V[r], n, dist)
        best = 0
        for i in range(1, n):
            if dist[i] < dist[best]:
                best = i
        second = np.inf
        for i in range(n):
            if i != best and dist[i] < second:
                second = dist[i]
        nearest[r] = best
        clear[r] = second > dist[best] * (1.0 + CLEAR_MARGIN)
    return nearest, clear


NEAREST_CHUNK = 1024  # sample points measured at a time, stored together
NEAREST_QUERY_BLOCK = 32  # query points measured against each chunk while it is in cache
NEAREST_MIN_DIM = 8  # below, scipy's k-d tree answers faster (measured: runners/benchmarks/nearest_samples.py)


@jit
def _select(v: np.ndarray, ix: np.ndarray, n: int, k: int) -> None:
    """Reorder ``v[:n]`` (``ix`` alongside) so that its ``k`` smallest come first, ascending
    (ties in any order): Hoare's selection of the ``k``-th, then insertion sort of ``k``."""
    lo, hi = 0, n - 1
    while lo < hi:
        pivot = v[(lo + hi) // 2]
        i, j = lo, hi
        while i <= j:
            while v[i] < pivot:
                i += 1
            while v[j] > pivot:
                j -= 1
            if i <= j:
                v[i], v[j], ix[i], ix[j] = v[j], v[i], ix[j], ix[i]
                i += 1
                j -= 1
        if k - 1 <= j:
            hi = j
        elif k - 1 >= i:
            lo = i
        else:
            break
    for i in range(1, min(k, n)):
        x, xi, j = v[i], ix[i], i
        while j > 0 and v[j - 1] > x:
            v[j], ix[j] = v[j - 1], ix[j - 1]
            j -= 1
        v[j], ix[j] = x, xi


@jit
def class_bound(dist: np.ndarray, w: int, keep: int, minima: np.ndarray) -> float:
    """An upper bound of the ``keep``-th smallest of ``dist[:w]``: the ``keep``-th smallest
    of the minima of the ``len(minima)`` index classes ``i mod len(minima)`` (any ``keep``
    values bound it; a class without values counts as +inf), found in two passes over the
    ``w`` values instead of a sort. ``nearest_all_pairs`` takes ``2 keep`` classes."""
    C = len(minima)
    minima[:] = np.inf
    full = w - w % C
    for j in range(0, full, C):
        for c in range(C):
            minima[c] = min(minima[c], dist[j + c])
    for c in range(w - full):
        minima[c] = min(minima[c], dist[full + c])
    _select(minima, np.empty(C, np.int64), C, keep)
    return minima[keep - 1]


@jit
def nearest_all_pairs(P: np.ndarray, Q: np.ndarray, k: int, ordered: bool) -> tuple[np.ndarray, np.ndarray]:
    """For each row of ``Q``: the ``k`` rows of ``P`` at the smallest squared distances,
    nearest first, and whether the answer is clear of (near) ties: the ``(k + 1)``-th
    smallest exceeds the ``k``-th by a relative ``CLEAR_MARGIN`` (then the *set* is the
    tree's) and, if ``ordered``, so does each of the ``k`` its predecessor (then the
    *order* is the tree's too).

    Every pair is measured, the points in SIMD lanes; ``P`` is copied in chunks of
    ``NEAREST_CHUNK`` points, each chunk's coordinates together (a plain transpose puts a
    chunk's rows a power-of-two stride apart, onto the same cache sets: 5x slower), and
    each chunk serves a block of queries while it is in cache. A row's first chunk is cut
    down by :func:`class_bound` before the best ``k + 1`` are selected and sorted."""
    n, d = P.shape
    B = NEAREST_CHUNK
    chunks = (n + B - 1) // B
    PB = np.empty((chunks, d, B))
    for i in range(n):
        for c in range(d):
            PB[i // B, c, i % B] = P[i, c]
    keep = min(k + 1, n)
    top_d = np.full((len(Q), keep), np.inf)
    top_i = np.zeros((len(Q), keep), np.int64)
    dist, minima = np.empty(B), np.empty(2 * keep)
    pool_d, pool_i = np.empty(B + keep), np.empty(B + keep, np.int64)
    for q0 in range(0, len(Q), NEAREST_QUERY_BLOCK):
        for b in range(chunks):
            w, chunk = min(B, n - b * B), PB[b]
            for r in range(q0, min(len(Q), q0 + NEAREST_QUERY_BLOCK)):
                squared_distances(chunk, Q[r], w, dist)
                bound = top_d[r, keep - 1]
                filled = bound < np.inf
                if not filled and w >= 2 * keep:
                    bound = class_bound(dist, w, keep, minima)
                pool = 0  # the row's best so far and the chunk's values under the bound
                for j in range(keep):
                    if top_d[r, j] < np.inf:
                        pool_d[pool], pool_i[pool] = top_d[r, j], top_i[r, j]
                        pool += 1
                for i in range(w):
                    if dist[i] <= bound:
                        pool_d[pool], pool_i[pool] = dist[i], b * B + i
                        pool += 1
                if pool > keep or not filled:
                    _select(pool_d, pool_i, pool, keep)
                    m = min(pool, keep)
                    top_d[r, :m], top_i[r, :m] = pool_d[:m], pool_i[:m]
    clear = np.empty(len(Q), np.bool_)
    for r in range(len(Q)):
        clear[r] = keep == k or top_d[r, k] > top_d[r, k - 1] * (1.0 + CLEAR_MARGIN)
        if ordered:
            for j in range(1, k):
                clear[r] = clear[r] and top_d[r, j] > top_d[r, j - 1] * (1.0 + CLEAR_MARGIN)
    return top_i[:, :k].copy(), clear



def compile_all() -> None:
    """Compile (or load from numba's cache) for the types a run passes (:mod:`rlns.warmup`)."""
    f2 = numba.float64[:, ::1]
    nearest_rows.compile((f2, f2))
    nearest_all_pairs.compile((f2, f2, numba.int64, numba.boolean))
