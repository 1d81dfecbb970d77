"""HillVallEA's hot loops as numpy array operations: the formulation the compiled kernels
(:mod:`rlns.algorithms.hillvallea_kernels`) replaced, with their signatures, so a run that
has not compiled them (:mod:`rlns.algorithms.kernel_path`) needs no compiler and gets
the very same numbers: the kernels reproduce these sums and comparisons bit for bit
(tests/test_hillvallea_kernels.py runs both against the former class-based oracle).
The rules and their sources are in :mod:`rlns.algorithms.amalgam` ([AM13]) and
:mod:`rlns.algorithms.hillvalley`. Like the kernels, they stay silent on IEEE events
(``inf - inf`` of a selection of +inf values, a NaN region: NaN, no warning).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

FARTHEST_BLOCK = 64  # rows per block of the ball-query selection's running maxima
FARTHEST_DENSE_POINTS = 4096  # samples of at most this many rows update every gap each step (measured faster there)


@np.errstate(all="ignore")
def estimate_and_sample(sel_X, best_X, mean, var, mult, later, rows, old_mean, Z, lower, upper, n_ams, edge, delta_ams, steps):
    """As :func:`rlns.algorithms.hillvallea_kernels.estimate_and_sample`: [AM13] estimate
    of searches ``later`` (mean: the best solution while ``c < 1``), then ``mean + sqrt(c
    var) Z`` clipped to the box, the first ``n_ams`` moved by the anticipated mean shift
    times the first of ``steps`` that keeps them inside. Writes ``mean``/``var``."""
    if len(later):
        S, k = sel_X[later], sel_X.shape[1]
        mu = np.where((mult[later] < 1.0)[:, None], best_X[later], S.sum(axis=1) / k)
        mean[later] = mu
        var[later] = np.full_like(mu, 0.01 * edge) if k == 1 else ((S - mu[:, None, :]) ** 2).sum(axis=1) / k
    m, c = mean[rows], mult[rows]
    scale = np.sqrt(c[:, None] * var[rows])
    new = np.minimum(np.maximum(m[:, None, :] + scale[:, None, :] * Z, lower), upper)
    shift = (delta_ams * c)[:, None] * (m - old_mean)
    base = new[:, :n_ams, :]
    trials = base[None] + steps[:, None, None, None] * shift[None, :, None, :]
    inside = ((trials >= lower) & (trials <= upper)).all(axis=3)
    moved = base + steps[inside.argmax(axis=0)][:, :, None] * shift[:, None, :]
    new[:, :n_ams, :] = np.where(inside.any(axis=0)[:, :, None], moved, base)
    return new


@np.errstate(all="ignore")
def select_and_adapt(
    best_X, best_f, mean, var, mult, nis, generation, sel_X, sel_f, converged, rows, new, f_new, keep, nis_max,
    eta_dec, theta_sdr, param_tol, fitness_tol, multiplier_tol,
):  # fmt: skip
    """As :func:`rlns.algorithms.hillvallea_kernels.select_and_adapt`: elitist truncation
    selection, the standard-deviation ratio, the multiplier rule and the termination test
    of searches ``rows`` ([AM13]). Writes their state; returns each mean selection value."""
    old_best, v, c = best_f[rows], var[rows], mult[rows]
    X = np.concatenate([best_X[rows][:, None, :], new], axis=1)
    f = np.concatenate([old_best[:, None], f_new], axis=1)
    order = np.argsort(f, axis=1, kind="stable")
    by_row = np.arange(len(rows))[:, None]
    X, f = X[by_row, order], f[by_row, order]
    better = f < old_best[:, None]
    count = better.sum(axis=1)
    improved = count > 0
    sd = np.sqrt(c[:, None] * v)
    total = np.where(better[:, :, None], X, 0.0).sum(axis=1)
    avg = np.divide(total, count[:, None], out=np.zeros_like(total), where=improved[:, None])
    z = np.divide(avg - mean[rows], sd, out=np.zeros_like(sd), where=sd > 0)
    sdr = np.where(improved, np.abs(z).max(axis=1), 0.0)
    up = np.maximum(c, 1.0)
    up = np.where(sdr > theta_sdr, up / eta_dec, up)
    nis_down = np.where(c <= 1.0, nis[rows] + 1, nis[rows])
    down = np.where((c > 1.0) | (nis_down >= nis_max), c * eta_dec, c)
    down = np.where((down < 1.0) & (nis_down < nis_max), 1.0, down)
    c = np.where(improved, up, down)
    mult[rows], nis[rows] = c, np.where(improved, 0, nis_down)
    best_X[rows], best_f[rows] = X[:, 0], f[:, 0]
    generation[rows] += 1
    S, F = X[:, :keep], f[:, :keep]
    sel_X[rows], sel_f[rows] = S, F
    mean_f = F.sum(axis=1) / keep
    m = np.abs(S.sum(axis=1) / keep).max(axis=1)
    sd_max = np.sqrt(v.max(axis=1))
    fm = np.abs(mean_f)
    dev = F - mean_f[:, None]
    std_f = np.sqrt((dev * dev).sum(axis=1) / keep)
    rel_f = np.divide(std_f, fm, out=np.zeros(len(F)), where=fm > 0)
    spread = np.divide(sd_max, m, out=sd_max.copy(), where=m > 0)
    converged[rows] = (spread < param_tol) | ((keep > 1) & (rel_f < fitness_tol)) | (c < multiplier_tol)
    return mean_f


def farthest_points(Y: np.ndarray, n: int, first: int) -> np.ndarray:
    """As :func:`rlns.algorithms.hillvallea_kernels.farthest_points`: greedy scattered
    subset of ``n`` rows of ``Y`` (in a k-d tree's leaf order) from row ``first``, each next
    the first of the largest squared distances to the rows taken. Every gap is updated per
    step up to ``FARTHEST_DENSE_POINTS`` rows; beyond, only the rows a ball query returns (a
    new row can only lower the gaps of rows within the current largest gap of it), and the
    largest gap is found from per-block maxima."""
    if len(Y) > FARTHEST_DENSE_POINTS:
        return _farthest_tree(Y, n, first)
    gap = ((Y - Y[first]) ** 2).sum(axis=1)
    chosen = np.empty(n, np.int64)
    chosen[0] = first
    for step in range(1, n):
        chosen[step] = int(np.argmax(gap))
        if step < n - 1:
            np.minimum(gap, ((Y - Y[chosen[step]]) ** 2).sum(axis=1), out=gap)
    return chosen


def _farthest_tree(Y: np.ndarray, n: int, nxt: int) -> np.ndarray:
    tree = cKDTree(Y)
    B = FARTHEST_BLOCK
    gap = np.full(-(-len(Y) // B) * B, -np.inf)
    gap[: len(Y)] = ((Y - Y[nxt]) ** 2).sum(axis=1)
    blocks = gap.reshape(-1, B)
    top = blocks.max(axis=1)
    chosen = np.empty(n, dtype=np.int64)
    chosen[0] = nxt
    for m in range(1, n):
        b = int(np.argmax(top))
        nxt = b * B + int(np.argmax(blocks[b]))
        chosen[m] = nxt
        near = np.asarray(tree.query_ball_point(Y[nxt], np.sqrt(gap[nxt]) * (1 + 1e-9), return_sorted=False), dtype=int)
        gap[near] = np.minimum(gap[near], ((Y[near] - Y[nxt]) ** 2).sum(axis=1))
        touched = np.unique(near // B)
        top[touched] = blocks[touched].max(axis=1)
    return chosen


def nearest_samples(P: np.ndarray, Q: np.ndarray, k: int) -> np.ndarray:
    """The ``k`` rows of ``P`` nearest each row of ``Q`` (scipy's k-d tree), shape
    ``(len(Q), k)``. Callers use each row as a set (the compiled formulation may list
    near-equal distances in another order)."""
    return np.asarray(cKDTree(P).query(Q, k=k)[1]).reshape(len(Q), k)
