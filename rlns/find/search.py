"""The search phase of :func:`rlns.find_optima`: the algorithm, run again while it ends
its own run early (HillVallEA's restart scheme does) and the budget allows.

A method that ends before its budget (``algorithm.finished``) has stopped finding new
optima *by its own rule*; its rule can miss a narrow basin (a narrow + wide mix: 3 of 4
minima after 4 045 of 20 000 evaluations, seed 0). So while at least ``RERUN_SHARE`` of
the algorithm's budget (and one population) is left, the algorithm runs again with a
new seed (``SeedSequence([seed, k])``, the first run uses ``seed`` itself) on what is
left, and the answers are pooled (a re-run that finds nothing new is what makes the
search *saturated*, :mod:`rlns.find.record`; stopping at the first such re-run lost that
narrow basin again, so the budget is spent).
The callback sees the iterations counted across runs and a stop ends every run.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from rlns.optimize import minimize

RERUN_SHARE = 0.1


@dataclasses.dataclass
class Search:
    X: np.ndarray  # the pooled answers
    f: np.ndarray
    state: object  # the last run's final state (its population)
    iterations: int
    runs: int


def search(algo, problem, *, population: int, seed: int, budget: int, observe, stop) -> Search:
    start = problem.evaluations
    X, f = np.empty((0, problem.dim)), np.empty(0)
    iterations, runs = 0, 0
    while True:
        before = problem.evaluations
        left = budget - (before - start)
        run_seed = seed if runs == 0 else int(np.random.SeedSequence([seed, runs]).generate_state(1)[0])
        asked = []

        def shifted(state, base=iterations):
            asked.append(stop(state, base))  # noqa: B023 (called only by this iteration's minimize)
            return asked[-1]  # noqa: B023 (the same)

        run = minimize(algo, problem, population=population, seed=run_seed, max_evaluations=left, observe=observe, stop=None if stop is None else shifted)
        rX, rf = np.asarray(run.X, dtype=float).reshape(-1, problem.dim), np.asarray(run.f, dtype=float)
        X, f = np.vstack([X, rX]), np.concatenate([f, rf])
        iterations, runs = iterations + run.iterations, runs + 1
        left = budget - (problem.evaluations - start)
        ended_early = algo.finished(run.state)
        idle = problem.evaluations == before  # a run that evaluated nothing would be run again for ever
        if any(asked) or not ended_early or idle or left < max(population, RERUN_SHARE * budget):
            return Search(X, f, run.state, iterations, runs)

