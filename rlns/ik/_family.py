"""``self_motion``: the solutions of a redundant arm as branches over one swept joint
(docs/ik.md, "Redundant arms without a locked joint").

An arm with 7 joints reaches a pose on 1-dimensional families (the self-motion). The
swept joint (default: the last joint of the chain, the Panda's joint 7, the one EAIK
locks) takes ``m`` values evenly spaced over its limits, both ends included; each slice
is solved by :func:`rlns.solve_ik` with that joint locked. Solutions of neighbouring
slices are linked into branches: the pairs of one slice and the next, closest first,
each row used once, whose wrapped distance over the other joints is at most ``jump``
(default 8 grid steps). Measured on 3 Panda poses, m = 31 and 61, each link checked by a
continuation at the grid midpoint (tests/test_self_motion.py): true links move the
other joints by up to 8.5 grid steps, false ones (two branches joined) by 9.6 or more;
a false link is worse than a branch split in two, hence 8; a row left unlinked starts a branch, a branch left unlinked ends (a fold of the
self-motion, a joint limit, or a grid too coarse to follow it).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np

from rlns.errors import ConfigError
from rlns.ik._arm import _joint_index, resolve_robot
from rlns.ik._result import Record
from rlns.ik._solve import POSE_DIM, _positive_float, _positive_int, solve_ik
from rlns.ik._targets import targets


@dataclasses.dataclass(frozen=True)
class Branch:
    """One branch: ``q`` (s, n) its solutions in grid order, ``slices`` (s,) their grid
    indices (consecutive), ``range`` the (lowest, highest) value of the swept joint on it."""

    q: np.ndarray
    slices: np.ndarray
    range: tuple[float, float]


class SelfMotion(Record):
    """``joint`` the swept joint's name, ``grid`` (m,) its values, ``slices`` the m
    :class:`rlns.ik.IKResult` (one per grid value), ``branches`` the :class:`Branch` es,
    longest first; ``nfev`` the pose evaluations of all slices."""

    _order_keys = ["message", "joint", "grid", "branches", "nfev"]


def _wrapped(d: np.ndarray) -> np.ndarray:
    return np.pi - np.mod(np.pi - d, 2.0 * np.pi)


def self_motion(robot, T, joint=None, m: int = 61, fixed: Mapping | None = None, seed: int = 0,
                jump: float | None = None, **options) -> SelfMotion:
    """The solutions of ``robot`` (7 free joints once ``fixed`` is applied) reaching the
    4x4 pose ``T``, on a grid of ``m`` values of ``joint`` (name or 0-based index; default
    the last joint), linked into branches. ``options`` go to :func:`rlns.solve_ik`
    (every slice uses ``seed``). Cost: m times one locked solve."""
    _, _, single = targets(T)
    if not single:
        raise ConfigError("T", "self_motion takes one 4x4 pose")
    arm = resolve_robot(robot)
    m = _positive_int("m", m)
    if m < 2:
        raise ConfigError("m", f"expected at least 2 grid values, got {m}")
    fixed = dict(fixed or {})
    index = _joint_index(arm, arm.dof - 1 if joint is None else joint, "joint")
    name = arm.model.names[index + 1]
    if index in fixed or name in fixed:
        raise ConfigError("joint", f"{name!r} is swept and cannot be in fixed")
    if arm.dof - len(fixed) != POSE_DIM + 1:
        raise ConfigError("fixed", f"{arm.name} has {arm.dof - len(fixed)} free joints: self_motion needs "
                          f"{POSE_DIM + 1} (lock the others with fixed)")
    values = np.linspace(arm.lower[index], arm.upper[index], m)
    step = float(values[1] - values[0])
    jump = 8.0 * step if jump is None else _positive_float("jump", jump)
    slices = [solve_ik(arm, T, {**fixed, index: v}, seed, **options) for v in values]
    branches = _link([s.q for s in slices], values, index, jump)
    return SelfMotion(
        joint=name, grid=values, slices=slices, branches=branches, nfev=sum(s.nfev for s in slices),
        message=f"{len(branches)} branches over {m} values of {name} ({sum(len(s.q) for s in slices)} solutions)",
    )


def _link(rows: list[np.ndarray], values: np.ndarray, index: int, jump: float) -> list[Branch]:
    """Branches from the solutions of each slice (see the module docstring)."""
    done, open_ = [], []  # a branch: list of (slice, row)
    for j, q in enumerate(rows):
        pairs = []
        for b, branch in enumerate(open_):
            last = rows[branch[-1][0]][branch[-1][1]]
            d = np.linalg.norm(_wrapped(np.delete(q - last, index, axis=1)), axis=1)
            pairs += [(d[r], b, r) for r in np.flatnonzero(d <= jump)]
        used_r, linked = set(), {}  # linked: open branch -> row of slice j
        for _, b, r in sorted(pairs):
            if b not in linked and r not in used_r:
                used_r.add(r)
                linked[b] = r
        done += [branch for b, branch in enumerate(open_) if b not in linked]
        open_ = [branch + [(j, linked[b])] for b, branch in enumerate(open_) if b in linked]
        open_ += [[(j, r)] for r in range(len(q)) if r not in used_r]
    out = []
    for branch in done + open_:
        s = np.array([j for j, _ in branch])
        out.append(Branch(np.array([rows[j][r] for j, r in branch]), s, (float(values[s[0]]), float(values[s[-1]]))))
    return sorted(out, key=lambda b: (-len(b.slices), b.range))
