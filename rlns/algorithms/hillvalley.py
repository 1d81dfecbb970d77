"""Hill-valley pieces shared by HillVallEA and the hill-valley archive of the RLNS configurations.

Maree, Alderliesten, Thierens, Bosman, "Real-valued evolutionary multi-modal optimization
driven by hill-valley clustering", GECCO 2018 (below: [HV18]) and the GECCO 2019
competition report, arXiv 1907.10988 ([HV19]). Rules and readings: docs/algorithms/hillvallea.md.

- :func:`hill_valley_test` -- [HV18], the hill-valley test: two points belong to
  the same basin unless one of ``trials`` evenly spaced interior points on the segment
  between them is worse than both. Batched over many pairs: round ``k`` evaluates the
  ``k``-th interior point of every pair still undecided in one call, so the evaluations
  spent are those of the one-pair-at-a-time test that stops at the first worse point.
- :func:`hill_valley_clustering` -- [HV18]: each sample joins the cluster of the
  first of its ``d + 1`` nearest better samples it passes the test with; the number of
  interior points grows with the distance over the expected edge length.
- :class:`EliteArchive` -- [HV18]: the elitist archive of distinct optima (a
  candidate within ``tolerance`` of the best value is a duplicate of its nearest elite when
  the 5-point test joins them; the better of the two is kept).
- :func:`scattered_sample` -- [HV19]: 2N uniform candidates, those whose ``d + 1``
  nearest earlier samples share one cluster rejected with probability 0.9, thinned to N by
  greedy scattered (farthest-point) subset selection.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
from scipy.spatial import cKDTree

from rlns.algorithms.kernel_path import kernels
from rlns.problems.base import Problem

Evaluate = Callable[[np.ndarray], np.ndarray]
ARCHIVE_TRIALS = 5  # [HV18]: interior points of the archive's duplicate test
REJECTION = 0.9  # [HV19]: probability that a sample inside an explored cluster is redrawn
RESOLUTION = 16  # an interior point is worse only beyond 16 ulps of the worse end (rounding noise)


def hill_valley_test(
    evaluate: Evaluate, xa: np.ndarray, fa: np.ndarray, xb: np.ndarray, fb: np.ndarray, trials: np.ndarray
) -> tuple[np.ndarray, list[tuple[np.ndarray, np.ndarray, np.ndarray]]]:
    """Same-basin verdict for each pair of rows ``(xa[p], xb[p])`` ([HV18]).

    The ``k``-th of ``trials[p]`` interior points is ``xa + k / (trials + 1) * (xb - xa)``;
    a pair is split as soon as one of them is worse than both ends by more than the
    values' rounding noise (16 ulps: near an optimum two points 1e-10 apart otherwise
    split on the last bits of their values). Returns the verdict
    ``same`` (P,) and, per round, ``(pairs, X, f)`` of the interior points evaluated.
    """
    trials = np.asarray(trials, dtype=int)
    worst = np.maximum(fa, fb)
    worst = worst + RESOLUTION * np.spacing(np.abs(worst))
    same = np.ones(len(xa), dtype=bool)
    rounds = []
    for k in range(1, int(trials.max(initial=0)) + 1):
        pairs = np.flatnonzero(same & (trials >= k))
        if len(pairs) == 0:
            break
        t = (k / (trials[pairs] + 1.0))[:, None]
        X = xa[pairs] + t * (xb[pairs] - xa[pairs])
        f = evaluate(X)
        same[pairs[f > worst[pairs]]] = False
        rounds.append((pairs, X, f))
    return same, rounds


def edge_length(problem: Problem, n: int) -> float:
    """Expected distance between neighbours of ``n`` uniform samples: the geometric mean of
    the box's side lengths times ``n ** (-1/d)`` ([HV18])."""
    side = float(np.exp(np.mean(np.log(problem.upper - problem.lower))))
    return side * max(n, 1) ** (-1.0 / problem.dim)


def nearest_better(X: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """For rows sorted best first: indices (n, k) and distances of the ``k`` nearest earlier
    (better) rows, nearest first; -1 / inf where row ``i`` has fewer than ``k`` predecessors.

    A k-d tree gives each row its ``4k`` nearest rows; when ``k`` of them are earlier rows
    they are its ``k`` nearest better ones. The other rows (mostly the first ones, with few
    predecessors) are measured against all their predecessors.
    """
    n = len(X)
    idx = np.full((n, k), -1)
    dist = np.full((n, k), np.inf)
    if n < 2:
        return idx, dist
    q = min(n, 4 * k + 1)
    dq, iq = cKDTree(X).query(X, k=q)
    dq, iq = dq.reshape(n, q), iq.reshape(n, q)
    rows = np.arange(n)
    better = iq < rows[:, None]
    need = np.minimum(rows, k)
    resolved = better.sum(axis=1) >= need
    order = np.argsort(~better, axis=1, kind="stable")[:, :k]  # better ones first, by distance
    cols = np.arange(k)[None, :] < need[:, None]
    ok = resolved[:, None] & cols
    idx[ok] = np.take_along_axis(iq, order, axis=1)[ok]
    dist[ok] = np.take_along_axis(dq, order, axis=1)[ok]
    for i in np.flatnonzero(~resolved):
        d = np.sqrt(((X[:i] - X[i]) ** 2).sum(axis=1))
        j = np.argpartition(d, need[i] - 1)[: need[i]] if need[i] < i else np.arange(i)
        j = j[np.argsort(d[j], kind="stable")]
        idx[i, : need[i]], dist[i, : need[i]] = j, d[j]
    return idx, dist


@dataclasses.dataclass
class Clustering:
    labels: np.ndarray  # (n,) cluster of each sample
    test_X: np.ndarray  # interior points kept, with their values and clusters
    test_f: np.ndarray
    test_labels: np.ndarray
    count: int


def hill_valley_clustering(
    X: np.ndarray, f: np.ndarray, elite: np.ndarray, evaluate: Evaluate, edge: float
) -> Clustering:
    """[HV18] on samples sorted best first (``elite`` marks archive members).

    Sample ``i`` tries its ``d + 1`` nearest better samples in order of distance, skipping
    one whose cluster it was already split from; the test uses ``1 + floor(dist / edge)``
    interior points. In the second half of the sample an edge needing one point is taken
    without a test ([HV19]). Two elites are distinct without a test (the archive checked
    them). Interior points of an accepted edge join that cluster; those of rejected edges
    (all but the splitting one) join the sample's own cluster when it opens a new one.
    The first test of every sample does not depend on any label: they run as one batch.
    """
    n, d = X.shape
    nb, nd = nearest_better(X, d + 1)
    trials = 1 + np.floor(np.where(np.isfinite(nd), nd, 0.0) / edge).astype(int)
    half = np.arange(n) > 0.5 * n

    def decide(i_rows, j_rows, t):
        """Verdict of the edges (i, j): force-accept, elite pairs, zero distance, else tested."""
        force = (half[i_rows] & (t == 1)) | np.all(X[i_rows] == X[j_rows], axis=1)
        both = elite[i_rows] & elite[j_rows] & ~force
        test = ~force & ~both
        same = force.copy()
        kept: list[list] = [[] for _ in i_rows]
        if test.any():
            rows = np.flatnonzero(test)
            ok, rounds = hill_valley_test(evaluate, X[i_rows[rows]], f[i_rows[rows]], X[j_rows[rows]], f[j_rows[rows]], t[rows])
            same[rows] = ok
            for pairs, Xr, fr in rounds:
                for p, x, v in zip(rows[pairs], Xr, fr):
                    kept[p].append((x, v))
        return same, kept

    labels = np.full(n, -1)
    labels[0] = 0 if n else -1
    first = np.arange(1, n)
    same1, kept1 = decide(first, nb[first, 0], trials[first, 0]) if n > 1 else (np.zeros(0, bool), [])
    test_X, test_f, test_l = [], [], []
    count = 1 if n else 0
    for i in range(1, n):
        pts = kept1[i - 1]
        if same1[i - 1]:
            labels[i] = labels[nb[i, 0]]
            test_l += [labels[i]] * len(pts)
            test_X += [p[0] for p in pts]
            test_f += [p[1] for p in pts]
            continue
        split = {labels[nb[i, 0]]}
        own = pts[:-1]
        for r in range(1, min(i, d + 1)):
            j = nb[i, r]
            if labels[j] in split:
                continue
            ok, kept = decide(np.array([i]), np.array([j]), trials[i, r : r + 1])
            if ok[0]:
                labels[i] = labels[j]
                test_l += [labels[i]] * len(kept[0])
                test_X += [p[0] for p in kept[0]]
                test_f += [p[1] for p in kept[0]]
                break
            split.add(labels[j])
            own += kept[0][:-1]
        if labels[i] < 0:
            labels[i] = count
            count += 1
            test_l += [labels[i]] * len(own)
            test_X += [p[0] for p in own]
            test_f += [p[1] for p in own]
    return Clustering(
        labels=labels,
        test_X=np.array(test_X).reshape(-1, d),
        test_f=np.array(test_f, dtype=float),
        test_labels=np.array(test_l, dtype=int),
        count=count,
    )


def clusters_of(c: Clustering, X: np.ndarray, f: np.ndarray, elite: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Members (samples then interior points, sorted best first) of every cluster whose best
    sample is not an elite ([HV18]: a basin holding an archived optimum is not
    searched again)."""
    out = []
    for k in range(c.count):
        rows = np.flatnonzero(c.labels == k)
        if elite[rows[0]]:
            continue
        tests = c.test_labels == k
        Xk = np.vstack([X[rows], c.test_X[tests]])
        fk = np.concatenate([f[rows], c.test_f[tests]])
        order = np.argsort(fk, kind="stable")
        out.append((Xk[order], fk[order]))
    return out


@dataclasses.dataclass
class EliteArchive:
    """[HV18]: distinct optima within ``tolerance`` of the best value found."""

    X: np.ndarray
    f: np.ndarray
    tolerance: float = 1e-5

    @classmethod
    def empty(cls, dim: int, tolerance: float = 1e-5) -> EliteArchive:
        return cls(X=np.empty((0, dim)), f=np.empty(0), tolerance=tolerance)

    @property
    def best(self) -> float:
        return float(self.f.min()) if len(self.f) else np.inf

    def add(self, evaluate: Evaluate, X: np.ndarray, f: np.ndarray) -> int:
        """Merge candidates; returns how many new distinct optima joined.

        A candidate better than the archive's best by more than the tolerance empties it;
        only candidates within the tolerance of the best value are considered; each is
        compared with its nearest elite by the 5-point hill-valley test (elite first): a
        duplicate replaces the elite when better, a distinct one is appended.
        """
        if len(f) == 0:
            return 0
        if f.min() + self.tolerance < self.best:
            self.X, self.f = self.X[:0], self.f[:0]
        best = min(self.best, float(f.min()))
        new = 0
        for x, v in zip(X[f < best + self.tolerance], f[f < best + self.tolerance]):
            if len(self.f):
                j = int(np.argmin(((self.X - x) ** 2).sum(axis=1)))
                same = np.all(self.X[j] == x) or hill_valley_test(
                    evaluate, self.X[j : j + 1], self.f[j : j + 1], x[None], np.array([v]), np.array([ARCHIVE_TRIALS])
                )[0][0]
                if same:
                    if v < self.f[j]:
                        self.X[j], self.f[j] = x, v
                    continue
            self.X = np.vstack([self.X, x])
            self.f = np.append(self.f, v)
            new += 1
        return new


def farthest_subset(X: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """Greedy scattered subset selection: start at the largest value of a random coordinate,
    then repeatedly take the point farthest from those taken. Indices of ``n`` rows.

    Points are visited in a k-d tree's leaf order (neighbours in space are neighbours in
    index), so the selection (``farthest_points`` of either formulation) can skip regions
    whose points a new point cannot come nearer; every formulation takes the same points
    (the first of equal gaps in leaf order).
    """
    if n >= len(X):
        return np.arange(len(X))
    first = int(np.argmax(X[:, rng.integers(X.shape[1])]))
    order = cKDTree(X).indices
    Y = X[order]
    nxt = int(np.flatnonzero(order == first)[0])
    return order[kernels().farthest_points(Y, n, nxt)]


def scattered_sample(
    problem: Problem, n: int, previous: np.ndarray, labels: np.ndarray, rng: np.random.Generator
) -> np.ndarray:
    """[HV19]: ``n`` points from ``2n`` uniform candidates. A candidate whose
    ``d + 1`` nearest ``previous`` samples all carry one cluster label (>= 0) is redrawn
    with probability 0.9; the ``2n`` kept are thinned by :func:`farthest_subset`."""
    want = 2 * n
    if len(previous) == 0:
        C = problem.sample_uniform(want, rng)
        return C[farthest_subset(C, n, rng)]
    k = min(problem.dim + 1, len(previous))
    kept: list[np.ndarray] = []
    total = 0
    while total < want:
        C = problem.sample_uniform(want - total, rng)
        lab = labels[kernels().nearest_samples(previous, C, k)]
        inside = (lab[:, 0] >= 0) & np.all(lab == lab[:, :1], axis=1)
        keep = ~inside | (rng.random(len(C)) >= REJECTION)
        kept.append(C[keep])
        total += int(keep.sum())
    C = np.vstack(kept)
    return C[farthest_subset(C, n, rng)]
