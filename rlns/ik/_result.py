"""The answer of :func:`rlns.solve_ik` for one pose (a :class:`Record`, scipy ``OptimizeResult`` style), and
how it is assembled from the distinct solutions the search kept.

Every reported row is checked again by the numpy forward kinematics of
:class:`rlns.problems.ik.chain.SerialChain` (an implementation apart from the compiled
polish): ``fk_error`` comes from there, and a row above ``tol`` is dropped.

A solution is *singular* when the smallest singular value of its geometric Jacobian is
below ``SINGULAR_RATIO`` times the largest: the solutions near it then form a continuum
(e.g. PUMA560 with theta5 = 0, where only theta4 + theta6 is fixed). The search lands
anywhere on it; the singular rows that differ only along the Jacobian's null direction
are one continuum and are reported once, flagged, and the status is ``singular``.
"""

from __future__ import annotations

import itertools

import numpy as np

from rlns.ik import _kernel
from rlns.ik._arm import Arm
from rlns.problems.ik.pose import rotation_angle

SINGULAR_RATIO = 1e-7
ALONG_NULL = 1e-6  # rad: two singular rows whose difference is this close to the null line are one continuum
STATUSES = ("solved", "singular", "unreachable")


class Record(dict):
    """A dict whose keys are also attributes, printed one key a line, the keys of
    ``_order_keys`` first: scipy's ``OptimizeResult`` habit without importing
    ``scipy.optimize`` (1.5 s of rlns-ik's 5 s start on a loaded 2-core machine)."""

    _order_keys: list[str] = []

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    __setattr__ = dict.__setitem__
    __delattr__ = dict.__delitem__

    def __dir__(self):
        return list(self.keys())

    def __repr__(self) -> str:
        if not self:
            return f"{type(self).__name__}()"
        keys = sorted(self, key=lambda k: (self._order_keys.index(k) if k in self._order_keys else len(self._order_keys), str(k)))
        width = max(len(str(k)) for k in keys) + 1
        lines = []
        for k in keys:
            text = repr(self[k]).replace("\n", "\n" + " " * (width + 2))
            lines.append(f"{str(k).rjust(width)}: {text}")
        return "\n".join(lines)


class IKResult(Record):
    """Every distinct solution of one pose within the joint limits.

    ``q`` (k, n): the solutions, all n joints (locked ones at their value), sorted
    lexicographically; ``fk_error`` (k, 2): position (m) and rotation angle (rad) errors
    of each; ``singular`` (k,): the row stands for a continuum of solutions (see
    :mod:`rlns.ik._result`); ``status``: ``solved``, ``singular`` (some row singular) or
    ``unreachable`` (no solution; ``distance`` = the (position m, rotation rad) errors of
    the closest configuration the search reached, ``outside_limits`` how many starts
    converged on solutions outside the joint limits); ``success`` = k > 0; ``nfev`` pose
    evaluations, ``nstarts`` starts in ``nrounds`` rounds; ``joints`` the joint names,
    ``fixed`` the locked joints by name (None: none); ``seed`` as given.
    """

    _order_keys = ["message", "success", "status", "q", "fk_error", "singular", "distance", "nfev", "nstarts", "nrounds"]


def fk_errors(arm: Arm, q: np.ndarray, R_target: np.ndarray, p_target: np.ndarray) -> np.ndarray:
    """(k, 2) position and rotation errors of full joint vectors ``q`` by the numpy chain."""
    R, p = arm.robot.chain.forward(q)
    return np.stack([np.linalg.norm(p - p_target, axis=1), rotation_angle(R_target, R)], axis=1)


def singular_rows(arm: Arm, q_free: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(mask (k,), null directions (k, f)) of the rows whose Jacobian is rank deficient."""
    J = np.empty((len(q_free), 6, q_free.shape[1]))
    _kernel.jacobians(np.ascontiguousarray(q_free), *arm.kernel_arrays(), J)
    _, s, Vt = np.linalg.svd(J, full_matrices=True)
    smallest = s[:, -1] if J.shape[2] <= 6 else np.zeros(len(J))
    return smallest < SINGULAR_RATIO * s[:, 0], Vt[:, -1, :]


def _on_line(d: np.ndarray, v: np.ndarray) -> bool:
    """Whether the wrapped difference ``d`` is a multiple of the unit direction ``v``
    modulo whole turns: min over s of |wrap(d - s v)|, on a grid then one projection step."""
    half = np.pi * np.sqrt(len(d))
    s = np.linspace(-half, half, 4001)
    residual = _wrap(d[None, :] - s[:, None] * v[None, :])
    best = np.argmin(np.linalg.norm(residual, axis=1))
    s_best = s[best] + residual[best] @ v
    return bool(np.linalg.norm(_wrap(d - s_best * v)) <= ALONG_NULL)


def _wrap(x: np.ndarray) -> np.ndarray:
    return np.pi - np.mod(np.pi - x, 2.0 * np.pi)


def _one_per_continuum(q: np.ndarray, singular: np.ndarray, null: np.ndarray) -> np.ndarray:
    keep = np.ones(len(q), dtype=bool)
    for a, b in itertools.combinations(np.flatnonzero(singular), 2):
        if keep[a] and keep[b] and _on_line(_wrap(q[b] - q[a]), null[a]):
            keep[b] = False
    return keep


def _whole_turn_copies(arm: Arm, q_free: np.ndarray) -> np.ndarray:
    """Every copy shifted by whole turns that stays inside the limits (a joint whose range
    exceeds 2 pi holds a solution more than once)."""
    span = np.floor((arm.upper - arm.lower) / (2.0 * np.pi) - 1e-9).astype(int)  # extra whole turns
    if not span.any():
        return q_free
    copies = [q_free + 2.0 * np.pi * np.array(k) for k in itertools.product(*(range(s + 1) for s in span))]
    out = np.concatenate(copies)
    return out[np.all(out <= arm.upper, axis=1)]


def assemble(arm: Arm, found: list, R_target, p_target, tol: float) -> list[IKResult]:
    """The :class:`IKResult` of every pose from its distinct free-joint solutions and
    counts (``found``: one ``(q_free, counts)`` per pose). The Jacobians and the numpy
    forward kinematics run once on the rows of all poses together."""
    q_free = [_whole_turn_copies(arm, q.reshape(-1, len(arm.free))) for q, _ in found]
    sizes = np.array([len(q) for q in q_free])
    pose_of = np.repeat(np.arange(len(found)), sizes)
    rows = np.concatenate(q_free)
    singular, null = singular_rows(arm, rows) if len(rows) else (np.zeros(0, bool), np.zeros((0, len(arm.free))))
    keep = np.ones(len(rows), dtype=bool)
    for i in np.unique(pose_of[singular]):
        part = pose_of == i
        keep[part] = _one_per_continuum(rows[part], singular[part], null[part])
    q = arm.full(rows)
    error = fk_errors(arm, q, R_target[pose_of], p_target[pose_of])
    keep &= np.all(error <= tol, axis=1)
    results = []
    for i, (_, counts) in enumerate(found):
        part = keep & (pose_of == i)
        results.append(_result(arm, q[part], error[part], singular[part], counts))
    return results


def _result(arm: Arm, q: np.ndarray, error: np.ndarray, singular: np.ndarray, counts: dict) -> IKResult:
    order = np.lexsort(q.T[::-1])
    q, error, singular = q[order], error[order], singular[order]
    if len(q) == 0:
        status = "unreachable"
        dist = counts["distance"]
        message = (f"no solution within the joint limits; closest configuration reached: position error "
                   f"{dist[0]:.3g} m, rotation error {dist[1]:.3g} rad")
        if counts["outside_limits"]:
            message += f" ({counts['outside_limits']} starts converged on solutions outside the joint limits)"
    elif singular.any():
        status = "singular"
        message = f"{len(q)} solutions, {int(singular.sum())} of them on a continuum (singular, flagged)"
    else:
        status, message = "solved", f"{len(q)} distinct solutions"
    return IKResult(
        q=q, fk_error=error, singular=singular, status=status, success=bool(len(q)), message=message,
        distance=np.zeros(2) if len(q) else counts["distance"], outside_limits=counts["outside_limits"],
        nfev=counts["nfev"], nstarts=counts["nstarts"], nrounds=counts["nrounds"],
        joints=arm.names, fixed={arm.names[i]: v for i, v in arm.locked.items()} or None, seed=counts["seed"],
    )
