"""``solve_ik``: the global phase and the restarts (docs/ik.md, "solve_ik").

Each round draws ``starts`` uniform points in the free joints' box from
``numpy.random.default_rng(seed)`` (the same points for every pose of a batch, so a pose's
answer does not depend on the others; uniform, not Sobol: docs/ik.md) and polishes them
all at once (:func:`rlns.ik._kernel.polish`); the converged
ones inside the limits join the pose's set of distinct solutions
(:func:`rlns.ik._kernel.collect`). A pose stops after the first round, from
``min_rounds`` on, that added no solution while every solution was reached by at least
two starts (a solution reached once says its basin is small: others may be missed; the
Good-Turing estimate of the unseen share is that count over the starts); at most
``max_rounds``.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from rlns.errors import ConfigError
from rlns.ik import _kernel
from rlns.ik._arm import Arm, lock
from rlns.ik._result import IKResult, assemble
from rlns.ik._targets import targets

MAX_SOLUTIONS = 64  # distinct solutions kept per pose (a 6R arm has at most 16)
PARTNER_RATIO = 0.05  # a solution with sigma_min / sigma_max of its Jacobian below this gets partner starts
PARTNER_STEPS = np.array([0.03, 0.1, 0.3])  # rad along the weakest direction, both ways
PARTNER_ROUNDS = 3
POSE_DIM = 6


def _positive_int(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ConfigError(name, f"expected a positive integer, got {value!r}")
    return int(value)


def _positive_float(name: str, value) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ConfigError(name, f"expected a positive number, got {value!r}") from None
    if not value > 0 or not np.isfinite(value):
        raise ConfigError(name, f"expected a positive number, got {value!r}")
    return value


def solve_ik(
    robot,
    T,
    fixed: Mapping | None = None,
    seed: int = 0,
    *,
    starts: int = 32,
    min_rounds: int = 2,
    max_rounds: int = 64,
    max_iter: int = 300,
    tol: float = 1e-10,
    merge_radius: float = 1e-4,
) -> IKResult | list[IKResult]:
    """Every distinct inverse kinematics solution of ``robot`` reaching ``T``, within the
    joint limits.

    ``robot``: ``"puma560"``, ``"ur5"``, ``"panda"``, a mapping of robot fields
    (``{"name": "urdf", "urdf": path, "end_frame": frame}``) or a loaded
    :class:`rlns.problems.ik.Robot`. ``T``: the 4x4 pose of the end frame in the base
    frame, or a stack (m, 4, 4) (then a list of m results). ``fixed``: ``{joint name or
    0-based index: value}`` locks joints (a redundant arm needs ``n - 6`` of them).
    ``seed``: of the random starts (same seed, same answer). ``starts`` per round,
    ``min_rounds`` / ``max_rounds``: the restarts; ``max_iter`` Jacobians per start;
    ``tol``: a solution's position (m) and rotation (rad) errors are both <= ``tol``;
    ``merge_radius`` (rad): closer solutions are one.

    Returns an :class:`IKResult` (see there): ``q`` (k, n) sorted, ``fk_error`` (k, 2),
    ``status`` and the counts. Bad input raises :class:`rlns.errors.ConfigError` naming
    the argument, before any work.
    """
    R_target, p_target, single = targets(T)
    arm = lock(robot, fixed)
    starts, min_rounds, max_rounds, max_iter = (
        _positive_int(k, v) for k, v in (("starts", starts), ("min_rounds", min_rounds), ("max_rounds", max_rounds), ("max_iter", max_iter))
    )
    tol, merge_radius = _positive_float("tol", tol), _positive_float("merge_radius", merge_radius)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ConfigError("seed", f"expected a non-negative integer, got {seed!r}")
    if len(arm.free) > POSE_DIM:
        raise ConfigError("fixed", f"{arm.robot.name} has {len(arm.free)} free joints: lock {len(arm.free) - POSE_DIM} "
                          f"with fixed={{name: value}} (joints: {', '.join(arm.names)})")
    found = _search(arm, R_target, p_target, int(seed), starts, min_rounds, max_rounds, max_iter, tol, merge_radius)
    results = assemble(arm, found, R_target, p_target, tol)
    return results[0] if single else results


class _Sets:
    """Per pose: the distinct free-joint solutions found so far, how often each was
    reached, and the counts of the work done."""

    def __init__(self, arm: Arm, R_target, p_target, max_iter: int, tol: float, radius: float):
        m, f = len(R_target), len(arm.free)
        self.arm, self.R_target, self.p_target = arm, R_target, p_target
        self.chain, self.max_iter, self.tol, self.radius = arm.kernel_arrays(), max_iter, tol, radius
        self.known = np.zeros((m, MAX_SOLUTIONS, f))
        self.known_err = np.zeros((m, MAX_SOLUTIONS, 2))
        self.hits = np.zeros((m, MAX_SOLUTIONS), dtype=np.int64)
        self.count = np.zeros(m, dtype=np.int64)
        self.outside = np.zeros(m, dtype=np.int64)
        self.nfev = np.zeros(m, dtype=np.int64)
        self.nstarts = np.zeros(m, dtype=np.int64)
        self.distance = np.full((m, 2), np.inf)

    def polish(self, starts: np.ndarray, pose_of: np.ndarray) -> np.ndarray:
        """Polish ``starts`` (s, f) towards their poses; returns the solutions added per pose."""
        q = np.empty_like(starts)
        err = np.empty((len(starts), 2))
        evaluations = np.empty(len(starts), dtype=np.int64)
        _kernel.polish(starts, pose_of, self.R_target, self.p_target, *self.chain, self.max_iter, 0.01 * self.tol,
                       q, err, evaluations)
        arm = self.arm
        added = _kernel.collect(q, err, pose_of, arm.lower, arm.upper, self.tol, self.radius, self.known,
                                self.known_err, self.hits, self.count, self.outside)
        np.add.at(self.nfev, pose_of, evaluations)
        np.add.at(self.nstarts, pose_of, 1)
        score = err.sum(axis=1)
        order = np.lexsort((score, pose_of))  # per pose, the closest start first
        first = order[np.r_[True, pose_of[order][1:] != pose_of[order][:-1]]]
        better = score[first] < self.distance[pose_of[first]].sum(axis=1)
        self.distance[pose_of[first[better]]] = err[first[better]]
        return added

    def singletons(self, poses: np.ndarray) -> np.ndarray:
        """Whether some solution of each pose was reached by one start only."""
        return ((self.hits[poses] == 1) & (np.arange(MAX_SOLUTIONS) < self.count[poses, None])).any(axis=1)

    def partner_starts(self, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Starts next to each ill-conditioned solution along its weakest direction: near a
        fold two solutions lie close together on that line, and the one with the smaller
        basin is rarely reached from random starts (docs/ik.md)."""
        rows = [(k, i) for k in poses for i in range(self.count[k])]
        if not rows:
            return np.zeros((0, len(self.arm.free))), np.zeros(0, dtype=np.int64)
        k, i = np.array(rows).T
        q = self.known[k, i]
        J = np.empty((len(q), 6, q.shape[1]))
        _kernel.jacobians(q, *self.chain, J)
        _, sv, Vt = np.linalg.svd(J)
        weak = sv[:, -1] < PARTNER_RATIO * sv[:, 0]
        steps = np.concatenate([PARTNER_STEPS, -PARTNER_STEPS])
        starts = (q[weak, None, :] + steps[None, :, None] * Vt[weak, -1, None, :]).reshape(-1, q.shape[1])
        return starts, np.repeat(k[weak], len(steps))

    def found(self, i: int) -> tuple[np.ndarray, dict]:
        return self.known[i, : self.count[i]], {
            "nfev": int(self.nfev[i]), "nstarts": int(self.nstarts[i]), "outside_limits": int(self.outside[i]),
            "distance": self.distance[i],
        }


def _search(arm: Arm, R_target, p_target, seed, starts, min_rounds, max_rounds, max_iter, tol, radius):
    """Rounds of random starts until each pose's set stops growing, then the partner
    starts: per pose, the (c, f) distinct free-joint solutions and the counts."""
    sets = _Sets(arm, R_target, p_target, max_iter, tol, radius)
    rng = np.random.default_rng(seed)
    m, f = len(R_target), len(arm.free)
    rounds = np.zeros(m, dtype=np.int64)
    active = np.arange(m)
    for r in range(max_rounds):
        points = arm.lower + rng.random((starts, f)) * (arm.upper - arm.lower)
        added = sets.polish(np.tile(points, (len(active), 1)), np.repeat(active, starts))
        rounds[active] += 1
        if r + 1 >= min_rounds:
            active = active[((added[active] > 0) | sets.singletons(active)) & (sets.count[active] < MAX_SOLUTIONS)]
        if not len(active):
            break
    poses = np.arange(m)
    for _ in range(PARTNER_ROUNDS):
        begin = sets.count.copy()
        batch, pose_of = sets.partner_starts(poses)
        if not len(batch):
            break
        sets.polish(batch, pose_of)
        poses = np.flatnonzero(sets.count > begin)
        if not len(poses):
            break
    out = []
    for i in range(m):
        q, counts = sets.found(i)
        out.append((q, {**counts, "nrounds": int(rounds[i]), "seed": seed}))
    return out
