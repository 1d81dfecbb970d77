"""Compiled (numba) search for the individual nearest each trial, for the crowding
replacement of CDE and CrowdingDE (:func:`rlns.algorithms.cde.crowding_replace`).

A crowding round asks, for each pending trial, which individual of the current population
lies nearest. scipy's k-d tree answers a batch of 100 trials against 100 individuals in
some 100-300 us; comparing every pair in a compiled loop (the individuals in SIMD lanes)
takes a fraction of that. The answer must be the tree's: a trial whose second-nearest
individual is within a relative ``1e-9`` of its nearest (a tie, or a near one where the
two computations' rounding could disagree) is reported *unclear*, and the caller asks the
tree for it. Elsewhere the nearest is the same whatever the order of the sums, so the
answers are the tree's bit for bit (tests/test_crowding_kernels.py).
"""

from __future__ import annotations

import numba
import numpy as np

CLEAR_MARGIN = 1e-9  # relative gap between the nearest and second-nearest squared distance
jit = numba.njit(cache=True, nogil=True)


@jit
def nearest_rows(X: np.ndarray, V: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each row of ``V``: the row of ``X`` at the smallest squared Euclidean distance
    (the first of equals) and whether that answer is clear of a (near) tie."""
    n, d = X.shape
    XT = np.ascontiguousarray(X.T)
    dist = np.empty(n)
    nearest = np.empty(len(V), np.int64)
    clear = np.empty(len(V), np.bool_)
    for r in range(len(V)):
        for i in range(n):
            t = XT[0, i] - V[r, 0]
            dist[i] = t * t
        for c in range(1, d):
            for i in range(n):
                t = XT[c, i] - V[r, c]
                dist[i] += t * t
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


def compile_all() -> None:
    """Compile (or load from numba's cache) for the types a run passes (:mod:`rlns.warmup`)."""
    nearest_rows.compile((numba.float64[:, ::1], numba.float64[:, ::1]))
