"""Niching metrics (paper section 4): optima found, peak ratio, success rate, ANOF.

Two ways of counting the global optima a final population has found:

- ``method="paper"`` (default): the global optimum ``o_j`` is found when some solution
  ``x`` lies within ``radius`` of it (``||x - o_j|| <= radius``) and its value is within
  ``accuracy`` of ``f_star`` (``|f(x) - f_star| <= accuracy``). Each optimum is judged on
  its own, so duplicates crowding one optimum count once. Needs the known optima.
- ``method="cec2013"``: the CEC 2013 niching procedure (Li, Engelbrecht, Epitropakis):
  sort the solutions best first; a solution is a *seed* when it is farther than
  ``radius`` from every earlier seed; the count is the number of seeds within
  ``accuracy`` of ``f_star``, capped at the number of global optima. Needs no positions
  of the optima, only their number.

``radius`` defaults to ``problem.niche_radius`` (documented per problem in
docs/problems.md); ``accuracy`` defaults to 0.1, the level of the paper's Table 3.
Over runs: peak ratio = found / (optima x runs), success rate = share of runs that found
every global optimum, ANOF = mean number found per run.
"""

from __future__ import annotations

import dataclasses
from typing import Protocol

import numpy as np

from rlns.errors import ConfigError
from rlns.metric_methods import METHODS as METHODS  # the names, light (rlns.config.settings reads them)
from rlns.niches import seed_merge

DEFAULT_ACCURACY = 0.1


class Problem(Protocol):
    """What the metrics read of a problem (every rlns.problems.base.Problem has it)."""

    name: str
    f_star: float
    global_optima: np.ndarray
    niche_radius: float | None


def _radius(problem: Problem, radius: float | None) -> float:
    r = problem.niche_radius if radius is None else radius
    if r is None or not r > 0:
        raise ConfigError("metrics.radius", f"a positive niche radius is needed for {problem.name} (got {r!r})")
    return float(r)


def found_optima(
    X: np.ndarray, f: np.ndarray, problem: Problem, accuracy: float = DEFAULT_ACCURACY, radius: float | None = None
) -> np.ndarray:
    """Boolean mask (k,) over ``problem.global_optima``: which were found (paper method)."""
    from scipy.spatial import cKDTree  # here: rlns.config.settings (rlns-run --help) imports this module

    optima = problem.global_optima
    mask = np.zeros(len(optima), dtype=bool)
    near = np.abs(np.asarray(f) - problem.f_star) <= accuracy
    if not near.any() or len(optima) == 0:
        return mask
    dist, _ = cKDTree(np.asarray(X)[near]).query(optima, k=1)
    return dist <= _radius(problem, radius)


def cec2013_count(
    X: np.ndarray, f: np.ndarray, problem: Problem, accuracy: float = DEFAULT_ACCURACY, radius: float | None = None
) -> int:
    """Number of global optima found by the CEC 2013 seed procedure (see module docstring)."""
    r = _radius(problem, radius)
    f = np.asarray(f, dtype=float)
    # Solutions worse than f_star + accuracy can neither count nor block a better seed.
    near = f <= problem.f_star + accuracy
    seeds = seed_merge(np.asarray(X)[near], f[near], r)
    count = int(np.sum(np.abs(f[near][seeds] - problem.f_star) <= accuracy))
    return min(count, len(problem.global_optima))


def count_found(
    X: np.ndarray,
    f: np.ndarray,
    problem: Problem,
    accuracy: float = DEFAULT_ACCURACY,
    radius: float | None = None,
    method: str = "paper",
) -> int:
    """Number of global optima of ``problem`` found by the population ``(X, f)``."""
    if method == "paper":
        return int(found_optima(X, f, problem, accuracy, radius).sum())
    if method == "cec2013":
        return cec2013_count(X, f, problem, accuracy, radius)
    raise ConfigError("metrics.method", f"must be one of {', '.join(METHODS)} (got {method!r})")


@dataclasses.dataclass(frozen=True)
class Summary:
    runs: int
    n_global: int
    peak_ratio: float
    success_rate: float
    anof: float


def summarize(found_per_run, n_global: int) -> Summary:
    """Peak ratio, success rate and ANOF over runs from the number found in each run."""
    found = np.asarray(found_per_run, dtype=float)
    if found.size == 0:
        raise ValueError("no runs to summarise")
    return Summary(
        runs=int(found.size),
        n_global=int(n_global),
        peak_ratio=float(found.sum() / (n_global * found.size)),
        success_rate=float(np.mean(found >= n_global)),
        anof=float(found.mean()),
    )
