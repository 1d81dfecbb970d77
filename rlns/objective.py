"""The counting objective handed to algorithms: evaluations, non-finite values and the budget.

A value that is NaN or +-inf is counted in ``nonfinite`` and replaced by ``+inf`` (the
worst possible value for minimisation), so one faulty point can neither crash a run nor
be taken as the best solution.

Evaluation budget (``max_evaluations``): a run never evaluates more points than this. The
call that reaches the budget is truncated: its first ``remaining`` rows are evaluated, the
rows past the budget are not evaluated, not counted, and get ``+inf``, so no algorithm can
select them; later calls evaluate nothing. The driver (:func:`rlns.optimize.minimize`)
stops the run once the objective is ``exhausted``. The same rule holds for every algorithm.
The objective keeps the rows it left unevaluated (:meth:`Objective.evaluated`), so that a
final population holding one is stored without it (a ``+inf`` it was never worth).
"""

from __future__ import annotations

import numpy as np

from rlns.problems.base import Problem

_watcher = None  # called with each batch's evaluations; set by rlns.run.progress.attach (the runner's bar)


def watch_evaluations(add) -> None:
    """Report every batch's evaluations to ``add(n)`` (None: to nobody), in this process."""
    global _watcher
    _watcher = add


class Objective:
    def __init__(self, problem: Problem, max_evaluations: int | None = None):
        self.problem = problem
        self.max_evaluations = max_evaluations
        self.evaluations = 0
        self.nonfinite = 0
        self._unevaluated: set[bytes] = set()  # the rows past the budget, as bytes

    @property
    def remaining(self) -> int | None:
        """Evaluations left in the budget (``None``: no budget)."""
        return None if self.max_evaluations is None else self.max_evaluations - self.evaluations

    @property
    def exhausted(self) -> bool:
        remaining = self.remaining
        return remaining is not None and remaining <= 0

    def __call__(self, X: np.ndarray) -> np.ndarray:
        n = len(X)
        take = n if self.max_evaluations is None else max(0, min(n, self.remaining))
        if take < n:
            f = np.full(n, np.inf)
            if take:
                f[:take] = self._values(X[:take])
            self._skip(X[take:])
            return f
        return self._values(X)

    def _skip(self, X: np.ndarray) -> None:
        self._unevaluated.update(_row_keys(X))

    def evaluated(self, X: np.ndarray, f: np.ndarray) -> np.ndarray:
        """Which rows of a population ``(X, f)`` hold a value: all but those whose value is
        the ``+inf`` of a row this objective left unevaluated (past the budget)."""
        if not self._unevaluated:
            return np.ones(len(f), dtype=bool)
        skipped = np.array([key in self._unevaluated for key in _row_keys(X)], dtype=bool)
        return ~(skipped & np.isposinf(f))

    def _values(self, X: np.ndarray) -> np.ndarray:
        f = np.asarray(self.problem.evaluate(X), dtype=float).reshape(len(X))
        bad = ~np.isfinite(f)
        if bad.any():
            self.nonfinite += int(bad.sum())
            f = np.where(bad, np.inf, f)
        self.evaluations += len(X)
        if _watcher is not None:
            _watcher(len(X))  # the runner's bar, within the run (rlns.run.progress)
        return f


class Share(Objective):
    """A part of a run's budget for one member of a composite method (:mod:`rlns.algorithms.relay`).

    It evaluates through the run's objective (every evaluation counts there too, non-finite
    values included) under the same truncation rule, at ``max_evaluations`` of its own or at
    the run's budget, whichever comes first.
    """

    def __init__(self, run: Objective, max_evaluations: int):
        super().__init__(run.problem, max_evaluations)
        self.run = run

    @property
    def remaining(self) -> int:
        own = super().remaining
        return own if self.run.remaining is None else min(own, self.run.remaining)

    def _values(self, X: np.ndarray) -> np.ndarray:
        f = self.run._values(X)
        self.evaluations += len(X)
        return f

    def _skip(self, X: np.ndarray) -> None:
        self.run._skip(X)  # the run's final population is checked against the run's objective


def _row_keys(X: np.ndarray) -> list[bytes]:
    rows = np.ascontiguousarray(np.asarray(X, dtype=float).reshape(len(X), -1))
    return [row.tobytes() for row in rows]
