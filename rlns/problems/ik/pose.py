"""Target poses: parsing, validation, and the pose errors used for counting solutions.

A target (eq. (9)) is given either as a 4x4 homogeneous matrix or as
``[x, y, z, roll, pitch, yaw]`` (metres, radians; rotation ``Rz(yaw) Ry(pitch) Rx(roll)``,
the URDF convention, via ``pinocchio.rpy.rpyToMatrix``). A 4x4 must be rigid: finite,
last row ``[0, 0, 0, 1]``, rotation block orthonormal with determinant +1 within
:data:`RIGID_TOL`; it is then projected onto the nearest rotation so that the target is
exactly rigid. Anything else is a :class:`~rlns.errors.ConfigError` naming ``problem.pose``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from rlns.errors import ConfigError

FIELD = "problem.pose"


class UnreachablePose(ConfigError):
    """The target pose is well formed but no configuration of the robot can reach it."""

    def __init__(self, message: str):
        super().__init__(FIELD, message)


RIGID_TOL = 1e-6  # allows matrices printed with ~7 significant digits


def _as_array(pose) -> np.ndarray:
    if isinstance(pose, str):
        raise ConfigError(FIELD, f"expected a list of 6 numbers or a 4x4 matrix, got the string {pose!r}")
    try:
        return np.asarray(pose, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(FIELD, f"expected a list of 6 numbers or a 4x4 matrix, got {pose!r}") from None


def parse_pose(pose: Sequence | np.ndarray) -> pin.SE3:
    """The target pose as an SE3 from a 6-vector ``[x, y, z, roll, pitch, yaw]`` or a 4x4."""
    T = _as_array(pose)
    if not np.all(np.isfinite(T)):
        raise ConfigError(FIELD, "every entry must be a finite number")
    if T.shape == (6,):
        return pin.SE3(pin.rpy.rpyToMatrix(*T[3:]), T[:3].copy())
    if T.shape != (4, 4):
        raise ConfigError(FIELD, f"expected 6 numbers [x,y,z,roll,pitch,yaw] or a 4x4 matrix, got shape {T.shape}")
    if np.max(np.abs(T[3] - [0.0, 0.0, 0.0, 1.0])) > RIGID_TOL:
        raise ConfigError(FIELD, f"not a rigid transform: last row must be [0, 0, 0, 1], got {T[3].tolist()}")
    R = T[:3, :3]
    off = np.max(np.abs(R.T @ R - np.eye(3)))
    if off > RIGID_TOL or np.linalg.det(R) < 0:
        raise ConfigError(
            FIELD,
            f"not a rigid transform: the 3x3 rotation block must be orthonormal with determinant +1 "
            f"(max |R^T R - I| = {off:.2g}, det = {np.linalg.det(R):.6g}; tolerance {RIGID_TOL:g})",
        )
    U, _, Vt = np.linalg.svd(R)
    return pin.SE3(U @ Vt, T[:3, 3].copy())


def pose_to_list(M: pin.SE3) -> list[list[float]]:
    """4x4 nested list (for configs and result files)."""
    return M.homogeneous.tolist()


def rotation_angle(R_target: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Angle (rad) of ``R_target^T R`` for a batch ``R`` (n, 3, 3) (``R_target`` one or n), accurate near 0.

    ``atan2(|vee(A - A^T)| / 2, (tr A - 1) / 2)`` instead of ``arccos`` of the trace,
    which loses half the digits for small angles (needed for the 1e-9 refinement test).
    """
    A = np.swapaxes(R_target, -1, -2) @ R  # one target (3, 3) or one per row (n, 3, 3)
    vee = np.stack([A[:, 2, 1] - A[:, 1, 2], A[:, 0, 2] - A[:, 2, 0], A[:, 1, 0] - A[:, 0, 1]], axis=1)
    return np.arctan2(0.5 * np.linalg.norm(vee, axis=1), 0.5 * (np.trace(A, axis1=1, axis2=2) - 1.0))
