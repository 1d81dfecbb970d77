"""The arm :func:`rlns.solve_ik` solves for: the robot resolved, its locked joints taken out.

``robot`` is a built-in name (``puma560``, ``ur5``, ``panda``), a mapping of
:class:`rlns.problems.ik.RobotParams` fields (``{"name": "urdf", "urdf": path,
"end_frame": "tool0"}``; such a URDF arm gets the URDF's joint limits unless
``joint_range`` says otherwise), or a :class:`rlns.problems.ik.Robot` as loaded. Joints
off the path to the end frame (the Panda's fingers) are locked at their neutral value by
the loader; a prismatic or continuous joint on the path is refused.

``fixed = {name or 0-based index: value}`` locks joints: pinocchio's
``buildReducedModel`` folds each into the fixed placements, so the search runs on the
free joints only and :meth:`Arm.full` puts the locked values back.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping

import numpy as np
import pinocchio as pin

from rlns.errors import ConfigError
from rlns.problems.ik import Robot, load_robot
from rlns.problems.ik.chain import SerialChain
from rlns.problems.ik.robots import URDF_ROBOTS

ROBOT_NAMES = ("puma560", *URDF_ROBOTS)


@dataclasses.dataclass(frozen=True)
class Arm:
    robot: Robot  # the whole arm
    chain: SerialChain  # the free joints' chain
    free: np.ndarray  # (f,) indices in q of the free joints
    locked: dict[int, float]  # q index -> value
    lower: np.ndarray  # (f,) limits of the free joints
    upper: np.ndarray

    @property
    def names(self) -> list[str]:
        return [self.robot.model.names[i + 1] for i in range(self.robot.dof)]

    def kernel_arrays(self) -> tuple[np.ndarray, ...]:
        """(rotations, translations, unit axes, tool rotation, tool translation) of the
        free chain, contiguous, for :mod:`rlns.ik._kernel`."""
        c = self.chain
        axes = np.stack([c.skews[:, 2, 1], c.skews[:, 0, 2], c.skews[:, 1, 0]], axis=1)
        parts = (c.rotations, c.translations, axes, c.tool.rotation, c.tool.translation)
        return tuple(np.ascontiguousarray(p, dtype=float) for p in parts)

    def full(self, q_free: np.ndarray) -> np.ndarray:
        """(k, n) joint vectors from (k, f) free ones and the locked values."""
        q = np.empty((len(q_free), self.robot.dof))
        q[:, self.free] = q_free
        for index, value in self.locked.items():
            q[:, index] = value
        return q


def resolve_robot(robot) -> Robot:
    if isinstance(robot, Robot):
        return robot
    if isinstance(robot, str):
        spec = {"name": robot}
        if robot not in ROBOT_NAMES:
            raise ConfigError("robot", f"unknown robot {robot!r}; choices: {', '.join(ROBOT_NAMES)}, "
                              "a mapping {'name': 'urdf', 'urdf': path, 'end_frame': frame} or a loaded Robot")
    elif isinstance(robot, Mapping):
        spec = dict(robot)
        if spec.get("name") == "urdf":
            spec.setdefault("joint_range", "model")
    else:
        raise ConfigError("robot", f"expected a robot name, a mapping of robot fields or a Robot, got {type(robot).__name__}")
    try:
        return load_robot(**spec) if len(spec) > 1 else _named(spec["name"])
    except ConfigError as err:  # name the argument of solve_ik, not the config path
        field = "robot" + err.field.removeprefix("problem.robot")
        raise ConfigError(field, str(err).partition(": ")[2]) from None


@functools.lru_cache(maxsize=None)
def _named(name: str) -> Robot:
    """A built-in robot, loaded once per process."""
    return load_robot(name=name)


def _joint_index(robot: Robot, key, field: str = "fixed") -> int:
    names = [robot.model.names[i + 1] for i in range(robot.dof)]
    if isinstance(key, (int, np.integer)) and not isinstance(key, bool):
        if 0 <= key < robot.dof:
            return int(key)
        raise ConfigError(field, f"joint index {key} out of range: {robot.name} has joints 0..{robot.dof - 1}")
    if isinstance(key, str) and key in names:
        return names.index(key)
    raise ConfigError(field, f"unknown joint {key!r}; joints of {robot.name}: {', '.join(names)} (or 0..{robot.dof - 1})")


def lock(robot, fixed: Mapping | None) -> Arm:
    """The :class:`Arm` of ``robot`` with the joints of ``fixed`` locked (checked first)."""
    robot = resolve_robot(robot)
    if fixed is None:
        fixed = {}
    if not isinstance(fixed, Mapping):
        raise ConfigError("fixed", f"expected a mapping {{joint name or index: value}}, got {type(fixed).__name__}")
    locked = {}
    for key, value in fixed.items():
        index = _joint_index(robot, key)
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise ConfigError("fixed", f"joint {key!r}: expected a number, got {value!r}") from None
        lo, hi = robot.lower[index], robot.upper[index]
        if not lo <= value <= hi:  # also NaN
            raise ConfigError("fixed", f"joint {key!r}: {value!r} is outside its limits [{lo:.6g}, {hi:.6g}]")
        if index in locked:
            raise ConfigError("fixed", f"joint {key!r} is given twice")
        locked[index] = value
    free = np.array([i for i in range(robot.dof) if i not in locked], dtype=int)
    if not len(free):
        raise ConfigError("fixed", "every joint is locked: nothing to solve for")
    if locked:
        reference = pin.neutral(robot.model)
        for index, value in locked.items():
            reference[index] = value
        model = pin.buildReducedModel(robot.model, [i + 1 for i in sorted(locked)], reference)
        frame = robot.model.frames[robot.frame_id].name
        chain = SerialChain.from_model(model, model.getFrameId(frame))
    else:
        chain = robot.chain
    return Arm(robot, chain, free, locked, robot.lower[free].copy(), robot.upper[free].copy())
