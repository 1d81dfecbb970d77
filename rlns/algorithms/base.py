"""The algorithm protocol: ``init`` and ``step`` over a population state.

An algorithm is a small object holding validated parameters (a dataclass ``Params``,
see :mod:`rlns.params`). It knows nothing of runners, files or metrics:

- ``init(task) -> State`` draws and evaluates the initial population;
- ``step(task, state) -> State`` performs one iteration (one generation).

``task`` (a :class:`Task`) carries the problem, the population size, the planned number
of iterations (the ``T`` of schedules such as EO's eq. (9)), the evaluation budget, the
run's only random generator and the counting objective (which enforces the budget,
:mod:`rlns.objective`). ``State`` holds at
least the positions ``X`` (n, dim) and values ``f`` (n,); algorithms subclass it for
their own arrays (velocities, Q tables, ...). Bounds handling is
:func:`clip_to_bounds` for every algorithm unless its docs say otherwise.
"""

from __future__ import annotations

import abc
import dataclasses
from typing import Any, ClassVar

import numpy as np

from rlns.errors import ConfigError
from rlns.objective import Objective
from rlns.params import build_params
from rlns.problems.base import Problem


@dataclasses.dataclass
class Task:
    problem: Problem
    population: int
    iterations: int
    rng: np.random.Generator
    evaluate: Objective
    max_evaluations: int | None = None


@dataclasses.dataclass
class State:
    X: np.ndarray
    f: np.ndarray
    iteration: int = 0


@dataclasses.dataclass(frozen=True)
class NoParams:
    """The parameters of an algorithm that declares no ``Params`` (a plug-in may leave it out)."""


class Algorithm(abc.ABC):
    """Base class: subclasses set ``name`` (and ``Params``, unless they take no parameters)
    and implement init/step."""

    name: ClassVar[str]  # = its config's name, conf/algorithm/<name>.yaml
    label: ClassVar[str | None] = None  # how tables name it (the paper's name); None = name
    needs_evaluations: ClassVar[bool] = False  # True: a run must have an evaluation budget (budget.evaluations)
    Params: ClassVar[type] = NoParams

    def __init__(self, **params: Any):
        if self.Params is NoParams and params:
            first = sorted(params)[0]
            raise ConfigError(f"algorithm.{first}", f"{type(self).__name__} takes no parameters (its class declares no Params)")
        self.params = build_params(self.Params, params, prefix="algorithm")

    def min_population(self) -> int:
        """Smallest population this algorithm can run with."""
        return 2

    def own_population(self, max_evaluations: int) -> int | None:
        """The population this method's settings source gives for a run on an evaluation
        budget alone (``budget.population=null``), or None for the suite rule of
        :func:`rlns.config.resolve_budget`. Per entry: docs/league_settings.md."""
        return None

    def evaluations_per_iteration(self, population: int) -> int:
        """Evaluations one ``step`` makes (at most); one per individual unless overridden."""
        return population

    def planned_iterations(self, population: int, max_evaluations: int) -> int:
        """Iterations a run on an evaluation budget alone plans for (its schedules' ``T``):
        the budget left after the initial population, divided by the evaluations of a step,
        rounded up so that the last step may be truncated rather than the budget left unused."""
        per_step = self.evaluations_per_iteration(population)
        return max(1, -(-(max_evaluations - population) // per_step))

    def finished(self, state: State) -> bool:
        """Whether the method has ended its own run (e.g. HillVallEA's restart scheme) before
        the budget; the driver then stops. Never, unless a method says otherwise."""
        return False

    def solutions(self, state: State) -> tuple[np.ndarray, np.ndarray]:
        """Positions and values the run answers with (what the metrics score): the final
        population, unless a method keeps an archive of its own (e.g. WSA-IC's record)."""
        return state.X, state.f

    @abc.abstractmethod
    def init(self, task: Task) -> State: ...

    @abc.abstractmethod
    def step(self, task: Task, state: State) -> State: ...

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.params})"


def wrap_periodic(X: np.ndarray, problem: Problem) -> np.ndarray:
    """Periodic coordinates (``problem.periodic``, e.g. revolute joints) wrapped into
    ``[lower, upper)``; every other coordinate, and a non-finite value, left as it is."""
    if problem.periodic is None:
        return X
    with np.errstate(invalid="ignore"):
        wrapped = problem.lower + np.mod(X - problem.lower, problem.upper - problem.lower)
    return np.where(problem.periodic & np.isfinite(X), wrapped, X)


def clip_to_bounds(X: np.ndarray, problem: Problem) -> np.ndarray:
    """Project positions onto the search box (the bounds policy of every algorithm here):
    periodic coordinates wrap around (:func:`wrap_periodic`), the rest are clipped."""
    return np.clip(wrap_periodic(X, problem), problem.lower, problem.upper)


def greedy_select(X: np.ndarray, f: np.ndarray, X_new: np.ndarray, f_new: np.ndarray):
    """Keep each new position only where it is no worse than the old one (``<=``)."""
    keep = f_new <= f
    return np.where(keep[:, None], X_new, X), np.where(keep, f_new, f), keep
