"""Random probes of :func:`rlns.find_optima`: a check of the answer that does not come
from the search.

After polishing, up to ``PROBES`` L-BFGS-B descents (:func:`rlns.find.polish.polish`)
start from uniform points of the box, on what the budget has left (the polishing reserve
the starts did not use, and what the algorithm left unspent). A probe that converges to a
minimum farther than ``radius`` from every polished answer found one the search missed:
it is reported with the others, and the run is not saturated (the search's own record
cannot see such a miss: two wells in 10-D, seed 6, held one of its two minima from 10 % of
the search to the end). No hill-valley test absorbs a probe: that test is what lets a
start high on the slope of an unseen basin merge into a polished one.

A missed minimum whose basin of attraction (for the descent) covers a share ``p`` of the
box escapes ``k`` probes with probability ``(1 - p) ** k``: a check of large basins only.
The probes draw from their own random stream (child 1 of ``SeedSequence(seed)``; child 0
is the spread sample), so the search is the one its seed gives.
"""

from __future__ import annotations

import numpy as np

from rlns.find.polish import POLISH_CALLS, polish
from rlns.objective import Objective

PROBES = 8  # at most this many descents from uniform points, while the budget lasts


def probe_rng(seed: int) -> np.random.Generator:
    """The probes' own stream: child 1 of ``SeedSequence(seed)``."""
    return np.random.default_rng(np.random.SeedSequence(seed).spawn(2)[1])


def probe(objective: Objective, X: np.ndarray, radius: float, rng: np.random.Generator, probes: int = PROBES):
    """Descents from up to ``probes`` uniform points while the budget pays for one (a
    value and two gradients). Returns the converged minima farther than ``radius`` from
    every row of ``X`` and from each other (points, values) and the number of probes
    run. A probe within ``radius`` of a known point is that point's basin whichever is
    lower (unlike :func:`rlns.niches.seed_merge`, where the better point absorbs): the
    probes add minima, they never replace an answer."""
    problem = objective.problem
    per_call = 2 * problem.dim + 1
    new_X, new_f, run = [], [], 0
    while run < probes and objective.remaining >= 1 + 2 * per_call:
        x0 = problem.sample_uniform(1, rng)[0]
        f0 = float(objective(x0[None, :])[0])
        run += 1
        if not np.isfinite(f0):
            continue
        xp, fp, ok = polish(objective, x0, f0, min(POLISH_CALLS, objective.remaining // per_call))
        known = np.vstack([X.reshape(-1, problem.dim), *[p[None, :] for p in new_X]])
        if ok and not np.any(np.linalg.norm(known - xp, axis=1) <= radius):
            new_X.append(xp), new_f.append(fp)
    return np.array(new_X).reshape(-1, problem.dim), np.array(new_f, dtype=float), run
