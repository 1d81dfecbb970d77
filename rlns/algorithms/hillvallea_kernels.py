"""Compiled (numba) loops of HillVallEA's hot paths: one AMaLGaM-Univariate generation of
many small searches and the greedy farthest-point selection of a sample (and, from
:mod:`rlns.algorithms.neighbour_kernels`, the nearest earlier samples of new candidates).

HillVallEA runs a handful of searches of 8-40 members each; as numpy array operations a
generation is about a hundred calls of a microsecond each, more than the evaluations of
the small CEC 2013 functions cost. These kernels do the same arithmetic in one compiled
loop. They give the very numbers of the numpy formulation they replaced, bit for bit:
every sum adds in numpy's order (:func:`add_reduce`), every other operation is one IEEE
operation in the same order, and no fast-math is used. The rules and their sources are in
:mod:`rlns.algorithms.amalgam` and :mod:`rlns.algorithms.hillvalley`. The nearest
samples are a set, not a sum: a candidate's set is the k-d tree's wherever the kernel's
distances leave no (near) tie at its edge, and the tree answers the rest.
"""

from __future__ import annotations

import numba
import numpy as np

from rlns.algorithms import hillvallea_numpy
from rlns.algorithms.neighbour_kernels import NEAREST_MIN_DIM, nearest_all_pairs, squared_distances

PAIRWISE_BLOCK = 128  # numpy's PW_BLOCKSIZE
jit = numba.njit(cache=True, nogil=True)


@jit
def _pairwise_block(a: np.ndarray, start: int, n: int) -> float:
    """numpy's pairwise summation of ``a[start:start + n]`` for ``n <= 128``
    (numpy/_core/src/umath/loops_utils.h): below 8 terms one by one from 0, else in eight
    interleaved partial sums combined as a tree, then the remainder one by one."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[start + i]
        return res
    r0, r1, r2, r3 = a[start], a[start + 1], a[start + 2], a[start + 3]
    r4, r5, r6, r7 = a[start + 4], a[start + 5], a[start + 6], a[start + 7]
    i = 8
    while i < n - n % 8:
        j = start + i
        r0 += a[j]
        r1 += a[j + 1]
        r2 += a[j + 2]
        r3 += a[j + 3]
        r4 += a[j + 4]
        r5 += a[j + 5]
        r6 += a[j + 6]
        r7 += a[j + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[start + i]
        i += 1
    return res


@jit
def _pairwise(a: np.ndarray, start: int, n: int) -> float:
    """numpy's pairwise summation of ``a[start:start + n]``: beyond 128 terms, the sum of
    the two halves' sums (the first half a multiple of 8 long), each formed alike. The
    halving is walked with an explicit stack (numba's cache does not keep recursive
    functions safely)."""
    if n <= PAIRWISE_BLOCK:
        return _pairwise_block(a, start, n)
    depth = 64
    f_start = np.empty(depth, np.int64)
    f_n = np.empty(depth, np.int64)
    f_phase = np.empty(depth, np.int64)
    sums = np.empty(depth)
    f_start[0], f_n[0], f_phase[0] = start, n, 0
    top, done = 1, 0
    while top:
        t = top - 1
        if f_n[t] <= PAIRWISE_BLOCK:
            sums[done] = _pairwise_block(a, f_start[t], f_n[t])
            done += 1
            top -= 1
            continue
        half = f_n[t] // 2
        half -= half % 8
        if f_phase[t] == 0:  # the first half next
            f_phase[t] = 1
            f_start[top], f_n[top], f_phase[top] = f_start[t], half, 0
            top += 1
        elif f_phase[t] == 1:  # then the second
            f_phase[t] = 2
            f_start[top], f_n[top], f_phase[top] = f_start[t] + half, f_n[t] - half, 0
            top += 1
        else:  # both known: their sum
            sums[done - 2] = sums[done - 2] + sums[done - 1]
            done -= 1
            top -= 1
    return sums[0]


@jit
def add_reduce(a: np.ndarray, inner: bool) -> float:
    """``a``'s sum as numpy's ``sum(axis)`` forms it: pairwise when the summed axis is the
    inner loop of the reduction (a row of a 2-D array; the members' axis of a
    (searches, members, d) array when ``d == 1``), else one by one from the first term
    (the members' axis when ``d > 1``: numpy adds whole member rows in turn)."""
    if inner:
        return _pairwise(a, 0, len(a))
    res = a[0]
    for i in range(1, len(a)):
        res += a[i]
    return res


@jit
def estimate_and_sample(sel_X, best_X, mean, var, mult, later, rows, old_mean, Z, lower, upper, n_ams, edge, delta_ams, steps):
    """[AM13] maximum-likelihood estimate of searches ``later`` from their selections (the
    mean is the best solution while ``c < 1``; one member: variance ``0.01 * edge``), then
    the generation's points of searches ``rows``: ``mean + sqrt(c var) * Z`` clipped to the
    box, the first ``n_ams`` moved by the anticipated mean shift ``delta_ams * c *
    (mean - old_mean)`` times the first of ``steps`` that keeps them in the box.
    Writes ``mean``/``var`` of ``later``; returns the points (len(rows), members, d)."""
    k, d = sel_X.shape[1], mean.shape[1]
    inner = d == 1
    for r in later:
        S = sel_X[r]
        for c in range(d):
            mean[r, c] = best_X[r, c] if mult[r] < 1.0 else add_reduce(S[:, c], inner) / k
        if k == 1:
            var[r, :] = 0.01 * edge
        else:
            for c in range(d):
                dev = S[:, c] - mean[r, c]
                var[r, c] = add_reduce(dev * dev, inner) / k
    n, members = len(rows), Z.shape[1]
    new = np.empty((n, members, d))
    shift = np.empty(d)
    for i in range(n):
        r = rows[i]
        for c in range(d):
            scale = np.sqrt(mult[r] * var[r, c])
            new[i, :, c] = np.minimum(np.maximum(mean[r, c] + scale * Z[i, :, c], lower[c]), upper[c])
            shift[c] = (delta_ams * mult[r]) * (mean[r, c] - old_mean[i, c])
        for j in range(n_ams):
            for step in steps:
                inside = True
                for c in range(d):
                    t = new[i, j, c] + step * shift[c]
                    if not (t >= lower[c] and t <= upper[c]):
                        inside = False
                        break
                if inside:
                    for c in range(d):
                        new[i, j, c] = new[i, j, c] + step * shift[c]
                    break
    return new


@jit
def _stable_order(f: np.ndarray) -> np.ndarray:
    """``np.argsort(f, kind="stable")`` for a short row (insertion sort; NaN last)."""
    n = len(f)
    order = np.arange(n)
    for i in range(1, n):
        o = order[i]
        v = f[o]
        j = i - 1
        while j >= 0 and (v < f[order[j]] or (f[order[j]] != f[order[j]] and v == v)):
            order[j + 1] = order[j]
            j -= 1
        order[j + 1] = o
    return order


@jit
def select_and_adapt(
    best_X, best_f, mean, var, mult, nis, generation, sel_X, sel_f, converged, rows, new, f_new, keep, nis_max,
    eta_dec, theta_sdr, param_tol, fitness_tol, multiplier_tol,
):  # fmt: skip
    """One generation's end for searches ``rows`` ([AM13]): elitist truncation selection of
    the best ``keep`` of the elite and ``new``; the standard-deviation ratio of the points
    that beat the elite; the distribution multiplier rule; the termination test of the new
    selection. Writes the searches' state; returns each search's mean selection value."""
    n, d = len(rows), mean.shape[1]
    size = new.shape[1] + 1
    inner = d == 1
    X = np.empty((size, d))
    f = np.empty(size)
    total = np.empty(size)
    mean_f = np.empty(n)
    for i in range(n):
        r = rows[i]
        old_best = best_f[r]
        X[0] = best_X[r]
        X[1:] = new[i]
        f[0] = old_best
        f[1:] = f_new[i]
        order = _stable_order(f)
        X, f = X[order], f[order]
        count = 0
        for j in range(size):
            if f[j] < old_best:
                count += 1
        improved = count > 0
        sdr = 0.0
        if improved:
            for c in range(d):
                for j in range(size):
                    total[j] = X[j, c] if f[j] < old_best else 0.0
                avg = add_reduce(total, inner) / count
                sd = np.sqrt(mult[r] * var[r, c])
                z = (avg - mean[r, c]) / sd if sd > 0 else 0.0
                if abs(z) > sdr or abs(z) != abs(z):  # a NaN stays, as in numpy's max
                    sdr = abs(z)
        # the distribution multiplier ([AM13]) with NIS_MAX
        c_old = mult[r]
        if improved:
            up = max(c_old, 1.0)
            mult[r] = up / eta_dec if sdr > theta_sdr else up
            nis[r] = 0.0
        else:
            nis_down = nis[r] + 1 if c_old <= 1.0 else nis[r]
            down = c_old * eta_dec if (c_old > 1.0 or nis_down >= nis_max) else c_old
            mult[r] = 1.0 if (down < 1.0 and nis_down < nis_max) else down
            nis[r] = nis_down
        best_X[r] = X[0]
        best_f[r] = f[0]
        generation[r] += 1
        sel_X[r] = X[:keep]
        sel_f[r] = f[:keep]
        mean_f[i] = _pairwise(f, 0, keep) / keep
        # termination of the new selection
        m, sd_max = 0.0, 0.0
        for c in range(d):
            m = max(m, abs(add_reduce(X[:keep, c], inner) / keep))
            sd_max = max(sd_max, var[r, c])
        sd_max = np.sqrt(sd_max)
        for j in range(keep):
            total[j] = (f[j] - mean_f[i]) * (f[j] - mean_f[i])
        std_f = np.sqrt(_pairwise(total, 0, keep) / keep)
        fm = abs(mean_f[i])
        rel_f = std_f / fm if fm > 0 else 0.0
        spread = sd_max / m if m > 0 else sd_max
        converged[r] = spread < param_tol or (keep > 1 and rel_f < fitness_tol) or mult[r] < multiplier_tol
    return mean_f


FARTHEST_BLOCK = 128  # rows per block of farthest_points (measured: runners/benchmarks/farthest.py)


@jit
def _block_distances(block: np.ndarray, p: np.ndarray, w: int, R: np.ndarray, res: np.ndarray) -> None:
    """``res[:w]``: the squared distances to ``p`` of the first ``w`` columns of ``block``
    (d, B), each summed as numpy sums a row (below 8 terms in turn; up to 128, eight
    interleaved partial sums, combined as a tree, then the remainder; beyond, halves). Up
    to 128 terms the points are the inner loops, so they run in SIMD lanes: the same IEEE
    operations in the same order, so the same sums."""
    d = block.shape[0]
    if d > PAIRWISE_BLOCK:
        sq = np.empty(d)
        for i in range(w):
            for c in range(d):
                t = block[c, i] - p[c]
                sq[c] = t * t
            res[i] = _pairwise(sq, 0, d)
        return
    if d < 8:
        squared_distances(block, p, w, res)
        return
    for c in range(8):
        for i in range(w):
            t = block[c, i] - p[c]
            R[c, i] = t * t
    d8 = d - d % 8
    for c in range(8, d8):
        k = c % 8
        for i in range(w):
            t = block[c, i] - p[c]
            R[k, i] += t * t
    for i in range(w):
        res[i] = ((R[0, i] + R[1, i]) + (R[2, i] + R[3, i])) + ((R[4, i] + R[5, i]) + (R[6, i] + R[7, i]))
    for c in range(d8, d):
        for i in range(w):
            t = block[c, i] - p[c]
            res[i] += t * t


@jit
def farthest_points(Y: np.ndarray, n: int, first: int) -> np.ndarray:
    """Greedy scattered subset of ``n`` rows of ``Y`` starting at row ``first``: each next
    row is the first of the largest squared distances to the rows taken (the gaps).

    The rows, in a spatially coherent order (a k-d tree's leaves), are held in blocks of
    ``FARTHEST_BLOCK`` with each block's bounding box and largest gap. A new row can lower
    a gap only in a block whose box is nearer to it than the block's largest gap; the other
    blocks are skipped (the box must be farther by a relative 1e-9, far above the rounding
    of either sum), so the gaps are those of updating every row every step. The next row is
    the first largest gap of the first block holding the largest: the first in row order."""
    m, d = Y.shape
    B = FARTHEST_BLOCK
    nb = (m + B - 1) // B
    YB = np.empty((nb, d, B))  # each block's coordinates together: rows of a plain transpose
    for i in range(m):  # lie a power-of-two stride apart, on the same cache sets (3x slower)
        for c in range(d):
            YB[i // B, c, i % B] = Y[i, c]
    lo, hi = np.empty((nb, d)), np.empty((nb, d))
    gap, top = np.empty(m), np.empty(nb)
    R, res = np.empty((8, B)), np.empty(B)
    p = Y[first].copy()
    for b in range(nb):
        start, end = b * B, min(m, (b + 1) * B)
        for c in range(d):
            lo[b, c] = YB[b, c, : end - start].min()
            hi[b, c] = YB[b, c, : end - start].max()
        _block_distances(YB[b], p, end - start, R, res)
        gap[start:end] = res[: end - start]
        top[b] = gap[start:end].max()
    chosen = np.empty(n, np.int64)
    chosen[0] = first
    for step in range(1, n):
        best = 0
        for b in range(1, nb):
            if top[b] > top[best]:
                best = b
        nxt = best * B
        for i in range(nxt + 1, min(m, (best + 1) * B)):
            if gap[i] > gap[nxt]:
                nxt = i
        chosen[step] = nxt
        if step == n - 1:
            break
        p[:] = Y[nxt]
        for b in range(nb):
            reach = 0.0
            for c in range(d):
                t = max(lo[b, c] - p[c], p[c] - hi[b, c], 0.0)
                reach += t * t
            if reach > top[b] * (1.0 + 1e-9):
                continue
            start, end = b * B, min(m, (b + 1) * B)
            _block_distances(YB[b], p, end - start, R, res)
            lowered = False
            for i in range(end - start):
                if res[i] < gap[start + i]:
                    gap[start + i] = res[i]
                    lowered = True
            if lowered:
                top[b] = gap[start:end].max()
    return chosen


def nearest_samples(P: np.ndarray, Q: np.ndarray, k: int) -> np.ndarray:
    """As :func:`rlns.algorithms.hillvallea_numpy.nearest_samples`: the ``k`` rows of ``P``
    nearest each row of ``Q``, each row the same *set* as scipy's k-d tree gives. From
    ``NEAREST_MIN_DIM`` dimensions by comparing every pair
    (:func:`rlns.algorithms.neighbour_kernels.nearest_all_pairs`); the rows it reports near
    a tie at the ``k``-th, and lower dimensions, by the tree."""
    if P.shape[1] < NEAREST_MIN_DIM:
        return hillvallea_numpy.nearest_samples(P, Q, k)
    nearest, clear = nearest_all_pairs(P, Q, k, False)
    if not clear.all():
        nearest[~clear] = hillvallea_numpy.nearest_samples(P, Q[~clear], k)
    return nearest


def _signatures() -> dict:
    """The argument types the call sites pass (rlns.algorithms.amalgam, hillvalley), for
    :func:`compile_all`: C-contiguous float64 / int64 / bool arrays and int64 / float64."""
    f1, f2, f3 = numba.float64[::1], numba.float64[:, ::1], numba.float64[:, :, ::1]
    i1, b1, i, f = numba.int64[::1], numba.boolean[::1], numba.int64, numba.float64
    return {
        estimate_and_sample: (f3, f2, f2, f2, f1, i1, i1, f2, f3, f1, f1, i, f, f, f1),
        select_and_adapt: (f2, f1, f2, f2, f1, f1, i1, f3, f2, b1, i1, f3, f2, i, i, f, f, f, f, f),
        farthest_points: (f2, i, i),
    }


def compile_all() -> None:
    """Compile (or load from numba's cache) every kernel for the types a run passes, so a
    timed run never compiles (:mod:`rlns.warmup`)."""
    for kernel, signature in _signatures().items():
        kernel.compile(signature)
