"""The target poses of :func:`rlns.solve_ik`: one 4x4 or a stack (m, 4, 4), each checked
rigid by :func:`rlns.problems.ik.pose.parse_pose` (finite, last row [0, 0, 0, 1],
orthonormal rotation with determinant +1 within 1e-6, then projected onto the nearest
rotation); a bad one is a :class:`~rlns.errors.ConfigError` on ``T`` (or ``T[i]``)."""

from __future__ import annotations

import numpy as np

from rlns.errors import ConfigError
from rlns.problems.ik.pose import parse_pose


def targets(T) -> tuple[np.ndarray, np.ndarray, bool]:
    """(rotations (m, 3, 3), positions (m, 3), whether ``T`` was one pose)."""
    if isinstance(T, str):
        raise ConfigError("T", f"expected a 4x4 matrix or an (m, 4, 4) stack, got the string {T!r}")
    try:
        A = np.asarray(T, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError("T", "expected a 4x4 matrix or an (m, 4, 4) stack of numbers") from None
    single = A.ndim == 2
    if A.shape[-2:] != (4, 4) or A.ndim not in (2, 3) or not A.size:
        raise ConfigError("T", f"expected a 4x4 matrix or an (m, 4, 4) stack, got shape {A.shape}")
    A = A.reshape(-1, 4, 4)
    R, p = np.empty((len(A), 3, 3)), np.empty((len(A), 3))
    for i, M in enumerate(A):
        try:
            pose = parse_pose(M)
        except ConfigError as err:
            where = "T" if single else f"T[{i}]"
            raise ConfigError(where, str(err).partition(": ")[2]) from None
        R[i], p[i] = pose.rotation, pose.translation
    return R, p, single
