"""What a :func:`rlns.find_optima` run saw: the spread of ``fun``'s values, the best
point evaluated, and when each reported minimum first appeared (saturation).

Spread (``value_spread``): ``median - min`` of the finite values of ``SPREAD_SAMPLE``
points drawn uniformly in the box before the run (counted in the budget; their own
random stream, so the algorithm's run is the one its seed gives). Adding a constant to
``fun`` or scaling it by a positive factor moves the spread with it, so the global rule
``fun <= best + accuracy * spread`` marks the same minima in every variant. A flat
sample (spread 0) falls back to ``|median|``, then to 1.

The algorithm and polishing see ``fun`` divided by the spread rounded to a power of two
(:class:`ScaledProblem`): their absolute tolerances (HillVallEA's 1e-5, the polishing's
stationarity) then mean the same on any scale, and dividing by a power of two is exact,
so the values reported are ``fun``'s own.

Saturation (:class:`Discovery`): the algorithm's answer is recorded every
``1 / CHECKPOINTS`` of its budget; a reported minimum was *found* at the first
checkpoint whose answer holds a point within ``radius`` of it whose value is within
``max(threshold, DISCOVERY_SHARE x spread)`` of its own. The search *saturated* when no
reported minimum was found in the last ``SATURATION_SHARE`` of the evaluations the
algorithm used; a minimum that no checkpoint held (polishing walked to it) counts as
found at the end.

``SATURATION_SHARE = 0.4`` is measured (docs/find_optima.md, 16 functions x 10 seeds):
a run whose last reported minimum appeared at a fraction ``t`` of the search found
>= 95 % of the known minima for every ``t <= 0.50`` seen (double wells 3-D: 0.40-0.50),
and runs that missed some had ``t >= 0.70`` (Shubert 2-D, Vincent 2-D); 0.4 puts the
cut (``t <= 0.6``) in the middle of that gap. 0.2 let 4 of those misses report success;
0.5 leaves no margin to the double wells.
"""

from __future__ import annotations

import math

import numpy as np

from rlns.problems.base import Problem

SPREAD_SAMPLE = 64
CHECKPOINTS = 50
DISCOVERY_SHARE = 1e-2
SATURATION_SHARE = 0.4


def value_spread(f: np.ndarray) -> float:
    """``median - min`` of the finite values of ``f`` (fallbacks in the module docstring)."""
    f = f[np.isfinite(f)]
    if len(f) == 0:
        return 1.0
    median = float(np.median(f))
    for spread in (median - float(f.min()), abs(median)):
        if np.isfinite(spread) and spread > 0:
            return spread
    return 1.0


class ScaledProblem(Problem):
    """``problem``'s values times ``2 ** -round(log2(spread))`` (exact); keeps the best
    point evaluated and how many finite values were seen."""

    def __init__(self, problem: Problem, spread: float, watch=None):
        self.inner, self.watch = problem, watch  # watch(evaluations): after every batch (a progress bar)
        self.name, self.dim, self.lower, self.upper = problem.name, problem.dim, problem.lower, problem.upper
        self.global_optima, self.instance = np.zeros((0, problem.dim)), problem.instance
        self.factor = math.ldexp(1.0, -round(math.log2(spread)))
        self.best_x, self.best_f, self.finite, self.evaluations = None, np.inf, 0, 0

    def evaluate(self, X: np.ndarray) -> np.ndarray:
        f = np.asarray(self.inner.evaluate(X), dtype=float) * self.factor
        self.evaluations += len(f)
        if self.watch is not None:
            self.watch(self.evaluations)
        ok = np.isfinite(f)
        self.finite += int(ok.sum())
        if ok.any():
            i = int(np.argmin(np.where(ok, f, np.inf)))
            if f[i] < self.best_f:
                self.best_x, self.best_f = np.array(X[i], dtype=float), float(f[i])
        return f

    def unscaled(self, f: np.ndarray) -> np.ndarray:
        return np.asarray(f, dtype=float) / self.factor


class Discovery:
    """Snapshots of the algorithm's answer every ``budget / CHECKPOINTS`` evaluations
    (``observe``), and the evaluation at which each reported minimum first appeared."""

    def __init__(self, problem: ScaledProblem, solutions, budget: int):
        self.problem, self.solutions = problem, solutions
        self.every = max(1, budget // CHECKPOINTS)
        self.start = problem.evaluations
        self.snapshots: list[tuple[int, np.ndarray, np.ndarray]] = []

    def used(self) -> int:
        return self.problem.evaluations - self.start

    def observe(self, state) -> dict:
        if self.used() >= self.every * (len(self.snapshots) + 1):
            self.record(*self.solutions(state))
        return {}

    def record(self, X: np.ndarray, f: np.ndarray) -> None:
        X, f = np.asarray(X, dtype=float), np.asarray(f, dtype=float)
        keep = np.isfinite(f)
        self.snapshots.append((self.used(), X[keep].copy(), f[keep].copy()))

    def found_at(self, X: np.ndarray, f: np.ndarray, radius: float, tolerance: float) -> np.ndarray:
        """For each minimum ``X[i]`` (scaled value ``f[i]``), the evaluations the algorithm
        had used at the first snapshot holding it (``used()`` when none does)."""
        out = np.full(len(f), self.used())
        for i, (x, fx) in enumerate(zip(X, f)):
            for used, P, fP in self.snapshots:
                near = np.linalg.norm(P - x, axis=1) <= radius
                if np.any(near & (fP <= fx + tolerance)):
                    out[i] = used
                    break
        return out

    def saturated(self, X: np.ndarray, f: np.ndarray, radius: float, tolerance: float) -> bool:
        """No minimum of ``X`` appeared in the last ``SATURATION_SHARE`` of the run."""
        if len(f) == 0:
            return False
        return bool(self.found_at(X, f, radius, tolerance).max() <= (1 - SATURATION_SHARE) * self.used())
