"""Polishing the starts of :func:`rlns.find_optima`: L-BFGS-B inside the box on
central-difference gradients, with a hill-valley test that lets a start already inside a
polished basin be absorbed for ``HV_TRIALS`` evaluations instead of a polish (~100).

Every evaluation goes through the counting :class:`~rlns.objective.Objective` whose budget
is the polishing reserve (plus what the algorithm left unspent).
"""

from __future__ import annotations

import numpy as np
import scipy.optimize

from rlns.objective import Objective

HV_NEIGHBOURS = 3  # hill-valley test before polishing a start: against this many nearest optima
# where on the segment the trials go: not at 1/4, 1/2, 3/4, which land on the other
# minima of an evenly spaced row (the start 0.1 of -sin(5 pi x)^6 was absorbed by 0.9
# through 0.3, 0.5 and 0.7), nor only near the middle (the golden-section points missed
# the ridge of camel back's shallow local minima, next to them: 4 of 6 minima)
HV_POINTS = np.array([0.2, 0.5, 0.8])
HV_TRIALS = len(HV_POINTS)  # evaluations of one hill-valley test
POLISH_CALLS = 50  # value-and-gradient calls (2 d + 1 evaluations each) per polished start
STATIONARY = 1e-6  # a polished point is a minimum when L-BFGS-B converged or |projected gradient| <= this x max(1, |f|)
# L-BFGS-B stopping rules tight enough for ~1e-8 in x on a well-scaled minimum
_LBFGSB = {"ftol": 1e-15, "gtol": 1e-10}
_STEP = np.finfo(float).eps ** (1.0 / 3.0)  # central-difference step (relative)


class _Exhausted(Exception):
    """The polishing reserve cannot pay for one more gradient."""


def polish_all(objective: Objective, X: np.ndarray, f: np.ndarray):
    """Each start, best first, refined while the objective's budget lasts; a start that
    the hill-valley test puts in the basin of one of its ``HV_NEIGHBOURS`` nearest
    polished optima is absorbed by it instead. Returns points, values, whether each
    is a confirmed minimum, and how many starts were left untried (the budget could not
    pay for two gradients: they are kept as they are, unconfirmed)."""
    problem = objective.problem
    out_X, out_f, out_ok = [], [], []
    per_call = 2 * problem.dim + 1
    untried = 0
    for x, fx in zip(X, f):
        if objective.remaining < 2 * per_call:
            out_X.append(x), out_f.append(fx), out_ok.append(False)
            untried += 1
            continue
        if out_X and in_basin_of(objective, x, fx, np.array(out_X), np.array(out_f)):
            continue
        calls = min(POLISH_CALLS, objective.remaining // per_call)
        xp, fp, ok = polish(objective, x, fx, calls)
        out_X.append(xp), out_f.append(fp), out_ok.append(ok)
    return np.array(out_X).reshape(-1, problem.dim), np.array(out_f), np.array(out_ok, dtype=bool), untried


def in_basin_of(objective: Objective, x: np.ndarray, fx: float, P: np.ndarray, fP: np.ndarray) -> bool:
    """Hill-valley test (Ursem 1999; Maree et al. 2018, Algorithm 1) of ``x`` against its
    nearest optima: same basin when no interior point of the segment is worse than both
    ends (the worse end, ``max(fx, fP[j])``)."""
    nearest = np.argsort(np.linalg.norm(P - x, axis=1), kind="stable")[:HV_NEIGHBOURS]
    t = HV_POINTS[:, None]
    for j in nearest:
        if objective.remaining < HV_TRIALS:
            return False
        inner = objective(x + t * (P[j] - x))
        if np.all(inner <= max(fx, fP[j])):
            return True
    return False


def polish(objective: Objective, x0: np.ndarray, f0: float, calls: int):
    """L-BFGS-B from ``x0`` inside the box with at most ``calls`` value-and-gradient calls;
    returns the best point evaluated, its value, and whether it is a minimum (L-BFGS-B
    converged there, or its projected gradient is below ``STATIONARY``)."""
    problem = objective.problem
    lower, upper, d = problem.lower, problem.upper, problem.dim
    best = [x0.copy(), float(f0), np.inf]  # point, value, projected gradient norm

    def value_and_gradient(x):
        if objective.remaining < 2 * d + 1:
            raise _Exhausted
        h = _STEP * np.maximum(1.0, np.abs(x))
        up, down = np.minimum(x + h, upper), np.maximum(x - h, lower)
        P = np.repeat(x[None, :], 2 * d + 1, axis=0)
        idx = np.arange(d)
        P[1 + idx, idx] = up
        P[1 + d + idx, idx] = down
        values = objective(P)
        if not np.all(np.isfinite(values)):
            raise _Exhausted  # a non-finite value: L-BFGS-B cannot go on from here
        gradient = (values[1 : d + 1] - values[d + 1 :]) / (up - down)
        if values[0] <= best[1]:
            blocked = ((x <= lower) & (gradient > 0)) | ((x >= upper) & (gradient < 0))
            best[:] = x.copy(), float(values[0]), float(np.linalg.norm(np.where(blocked, 0.0, gradient)))
        return values[0], gradient

    try:
        out = scipy.optimize.minimize(
            value_and_gradient,
            x0,
            jac=True,
            method="L-BFGS-B",
            bounds=scipy.optimize.Bounds(lower, upper),
            options={**_LBFGSB, "maxfun": calls, "maxiter": calls},
        )
        converged = bool(out.success)
    except _Exhausted:
        converged = False
    # a start already at its minimum ends in a failed line search: judge by the gradient
    converged = converged or best[2] <= STATIONARY * max(1.0, abs(best[1]))
    return best[0], best[1], converged
