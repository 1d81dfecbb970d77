"""Independent replicates of :func:`rlns.find_optima`'s search, and the agreement between
them that *confirms* a minimum (docs/find_optima.md, "Confirmation").

A search that never entered the basin of the global minimum cannot tell "nothing left"
from "never looked" by its own record (issue 38: Rastrigin 5-D, one search of 46 268
evaluations held the local minimum 0.995 from early on, saturated, and claimed it as
global). Two searches that share nothing can: when the best value is reached by one of
them only, the search is not reliable at this budget.

Schedule (:func:`schedule`): the algorithm's budget is cut into ``SHARES`` (1, 1, 2, 4
eighths): two small replicates, then each one twice the previous, so that a minimum
only a large search finds shows up as a disagreement, and the largest search gives a
narrow basin its best chance. Every replicate runs: stopping once the first two or three
agreed let the narrow + wide basins claim success with 3 of 4 minima in 8 (4) of 10
seeds. A replicate runs the algorithm (with its own re-runs, :mod:`rlns.find.search`)
from its own seed (:func:`replicate_seed`). When the budget cannot pay one population
for each of the four shares, fewer replicates run (three: 1, 1, 2 quarters; two
halves; one, which confirms nothing).

Agreement (:func:`reached`): a replicate *reached* a minimum ``x`` (value ``fx``) when its
answer holds a point within ``radius`` of ``x`` whose value is within ``tolerance`` of
``fx`` (or better). The best value is *confirmed* when every replicate reached it
(anywhere, :func:`value_reached`) and there are at least ``AGREE`` replicates
(:func:`best_confirmed`); the reported set is confirmed when, besides, every replicate
reached every reported minimum (:func:`set_confirmed`). Unanimity, because a majority
was measured not to be enough: with "at least half of the replicates" Schwefel 5-D
claimed a local minimum in 3 of 10 seeds, Michalewicz 5-D in 1; with "every minimum
reached by two" a narrow basin (0.03 wide, 2.5e-4 of the box) that all four replicates
missed was not noticed (docs/find_optima.md, "Confirmation").
"""

from __future__ import annotations

import numpy as np

SHARES = {"global": (1, 1, 2, 4), "all": (1, 1)}  # by keep=: parts of the algorithm's budget
AGREE = 2  # replicates at least, all of which must reach a minimum before it is confirmed


def schedule(budget: int, population: int, keep: str) -> list[int]:
    """Budgets of the replicates: the longest prefix of ``SHARES[keep]`` (at least two
    replicates, scaled to sum to ``budget``) whose smallest share pays one ``population``;
    else one replicate of the whole budget."""
    shares = SHARES[keep]
    for count in range(len(shares), 1, -1):
        unit = budget // sum(shares[:count])
        if unit >= population:
            shares = shares[:count]
            budgets = [unit * s for s in shares]
            budgets[-1] += budget - sum(budgets)  # the remainder to the largest
            return budgets
    return [budget]


def replicate_seed(seed: int, k: int) -> int:
    """Replicate 0 is the run ``seed`` gives; replicate ``k >= 1`` draws from child
    ``(2, k)`` of ``SeedSequence(seed)`` (children 0 and 1 are the spread sample and the
    probes; the re-runs inside a replicate use ``SeedSequence([its seed, r])``)."""
    if k == 0:
        return int(seed)
    return int(np.random.SeedSequence(seed, spawn_key=(2, k)).generate_state(1)[0])


def reached(X: np.ndarray, f: np.ndarray, answers: list[tuple[np.ndarray, np.ndarray]], radius: float,
            tolerance: float) -> np.ndarray:
    """For each minimum ``X[i]`` (value ``f[i]``), how many replicates' answers hold a point
    within ``radius`` of it with a value at most ``f[i] + tolerance``."""
    count = np.zeros(len(f), dtype=int)
    for P, fP in answers:
        if len(fP) == 0:
            continue
        near = np.linalg.norm(P[None, :, :] - X[:, None, :], axis=2) <= radius
        count += np.any(near & (fP[None, :] <= f[:, None] + tolerance), axis=1)
    return count


def value_reached(best: float, answers: list[tuple[np.ndarray, np.ndarray]], tolerance: float) -> int:
    """How many replicates' answers hold a value at most ``best + tolerance`` (anywhere)."""
    return sum(bool(len(fP)) and float(fP.min()) <= best + tolerance for _, fP in answers)


def best_confirmed(value_count: int, replicates: int) -> bool:
    """The best value is confirmed: reached by every replicate, and there are ``AGREE``."""
    return value_count >= AGREE and value_count == replicates


def set_confirmed(counts: np.ndarray, value_count: int, replicates: int) -> bool:
    """The best value confirmed (``value_count`` replicates reached it) and every reported
    minimum reached by every replicate (``counts``, :func:`reached`)."""
    return bool(len(counts)) and best_confirmed(value_count, replicates) and bool(np.all(counts == replicates))
