"""A scripted search for the find_optima tests: it holds fixed points from its first
iteration, so a test of the rules around the search (saturation, probes, the success claim)
does not hang on any float's last bit."""

from __future__ import annotations

import dataclasses

import numpy as np

from rlns.algorithms.base import Algorithm, State, Task


@dataclasses.dataclass(frozen=True)
class _NoParams:
    pass


class FixedAnswer(Algorithm):
    """Its population is ``POINTS`` (each repeated, in order, to fill it) at every
    iteration; a subclass sets ``name`` and ``POINTS``."""

    name = "fixed_answer"
    Params = _NoParams
    POINTS = np.zeros((1, 1))

    def init(self, task: Task) -> State:
        X = np.repeat(self.POINTS, task.population // len(self.POINTS), axis=0)
        return State(X=X, f=task.evaluate(X))

    def step(self, task: Task, state: State) -> State:
        # the same points again: a point the budget could not pay for (+inf) keeps its value
        state.f = np.minimum(state.f, task.evaluate(state.X))
        return state
