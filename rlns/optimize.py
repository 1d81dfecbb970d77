"""Run one algorithm on one problem: the driver loop, independent of any runner.

``minimize`` seeds one ``numpy.random.Generator`` from ``seed``, calls ``init`` then
``step`` until the run's termination: ``iterations`` steps, an evaluation budget
``max_evaluations`` (:mod:`rlns.objective`: the step that reaches it is truncated, then the
run stops), or whichever comes first when both are given; a method that ends its own run
(``algorithm.finished(state)``, e.g. HillVallEA's restart scheme) stops it earlier. It records per-iteration
history: the best value, and whatever the optional ``observe(state)`` returns (a dict of
scalars, e.g. optima found); ``stop(state)`` returning True ends the run after that
step (the callback of :func:`rlns.find_optima`). It returns a plain :class:`Result` whose ``X`` and ``f`` are
the algorithm's answer (:meth:`rlns.algorithms.base.Algorithm.solutions`: the final
population, or an archive for methods that keep one). Its ``final_X`` and ``final_f`` are the
final population less the points the budget left unevaluated (a truncated last step:
:mod:`rlns.objective`), so that every value stored is the value of its point.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import numpy as np

from rlns.algorithms.base import Algorithm, State, Task
from rlns.errors import ConfigError
from rlns.objective import Objective
from rlns.problems.base import Problem

# A budget-only run whose steps stop evaluating would never end: stop it after this many.
IDLE_STEPS_LIMIT = 1000


@dataclasses.dataclass
class Result:
    X: np.ndarray  # the answer: algorithm.solutions(state)
    f: np.ndarray
    evaluations: int
    nonfinite: int
    iterations: int  # steps done
    runtime_s: float
    history: dict[str, np.ndarray]
    state: State  # the final state (its population: state.X, state.f)
    final_X: np.ndarray  # state.X less the rows the budget left unevaluated (Objective.evaluated)
    final_f: np.ndarray


def check_budget(algorithm: Algorithm, population: int, iterations: int | None, max_evaluations: int | None) -> None:
    """Raise ConfigError naming the ``budget.*`` field that cannot make a run."""
    if population < algorithm.min_population():
        raise ConfigError(
            "budget.population",
            f"{algorithm.name} needs at least {algorithm.min_population()} individuals (got {population})",
        )
    if iterations is None and max_evaluations is None:
        raise ConfigError("budget.iterations", "give budget.iterations, budget.evaluations or both (both are null)")
    if max_evaluations is None and algorithm.needs_evaluations:
        raise ConfigError("budget.evaluations", f"{algorithm.name} divides an evaluation budget between its parts: set it (got null)")
    if max_evaluations is not None and max_evaluations < population:
        raise ConfigError(
            "budget.evaluations",
            f"must be at least one population, budget.population={population} (got {max_evaluations})",
        )


def minimize(
    algorithm: Algorithm,
    problem: Problem,
    *,
    population: int,
    seed: int,
    iterations: int | None = None,
    max_evaluations: int | None = None,
    observe: Callable[[State], dict[str, float]] | None = None,
    stop: Callable[[State], bool] | None = None,
) -> Result:
    check_budget(algorithm, population, iterations, max_evaluations)
    rng = np.random.default_rng(seed)
    objective = Objective(problem, max_evaluations)
    planned = iterations if iterations is not None else algorithm.planned_iterations(population, max_evaluations)
    task = Task(
        problem=problem,
        population=population,
        iterations=planned,
        rng=rng,
        evaluate=objective,
        max_evaluations=max_evaluations,
    )
    history: dict[str, list] = {"best": []}
    observing = 0.0  # time spent in observe(), excluded from the run time
    start = time.perf_counter()
    state = algorithm.init(task)
    done = idle = 0
    while not objective.exhausted and not algorithm.finished(state) and (iterations is None or done < iterations):
        before = objective.evaluations
        state = algorithm.step(task, state)
        done += 1
        state.iteration = done
        idle = idle + 1 if objective.evaluations == before else 0
        history["best"].append(float(np.min(state.f)))
        if observe is not None:
            t0 = time.perf_counter()
            for key, value in observe(state).items():
                history.setdefault(key, []).append(value)
            observing += time.perf_counter() - t0
        if stop is not None and stop(state):
            break
        if iterations is None and idle >= IDLE_STEPS_LIMIT:
            raise RuntimeError(f"{algorithm.name} made no evaluation in {idle} steps: its budget-only run cannot end")
    runtime = time.perf_counter() - start - observing
    X, f = algorithm.solutions(state)
    evaluated = objective.evaluated(state.X, state.f)
    return Result(
        X=X,
        f=f,
        evaluations=objective.evaluations,
        nonfinite=objective.nonfinite,
        iterations=done,
        runtime_s=runtime,
        history={k: np.asarray(v) for k, v in history.items()},
        state=state,
        final_X=np.asarray(state.X)[evaluated],
        final_f=np.asarray(state.f)[evaluated],
    )
