"""The default path of ``rlns-ik``: :func:`rlns.solve_ik` on one pose or a file of poses.

    rlns-ik robot=ur5 pose="[0.4,0.1,0.3,0,3.14159,0]"
    rlns-ik robot=panda --fixed panda_joint7=0.3 --poses poses.npy --output json

Keys: ``robot``, ``pose`` (``[x,y,z,roll,pitch,yaw]`` or a 4x4; none: a random reachable
pose from ``pose_seed``, drawn as :class:`rlns.problems.ik.IKProblem` draws it), ``pose_seed``,
``seed``, and the robot fields ``end_frame``, ``urdf``, ``joint_range``, ``a2`` (also as
``problem.robot.<field>``). ``--poses FILE``: ``.npy`` or ``.csv`` rows of 16 numbers (a 4x4,
row by row) or 6 (x, y, z, roll, pitch, yaw); a csv may start with one header line.
``--fixed NAME=VALUE`` (repeatable; NAME a joint name or a 0-based index) locks joints.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from rlns.errors import ConfigError

ROBOT_FIELDS = ("end_frame", "urdf", "joint_range", "a2")
KEYS = ("robot", "pose", "pose_seed", "seed", *ROBOT_FIELDS)
PAPER_KEYS = ("algorithm", "population", "iterations", "algorithm.*", "problem.*")  # the paper's route (rlns.cli.ik)


def parse_overrides(overrides: list[str]) -> dict:
    """``key=value`` arguments as a dict of Python values (YAML scalars and lists)."""
    import yaml

    out = {}
    for item in overrides:
        key, sep, value = item.partition("=")
        key = key.removeprefix("problem.robot.")
        if not sep or key not in KEYS:
            raise ConfigError(key or item, _unknown(key))
        try:
            out[key] = yaml.safe_load(value)
        except yaml.YAMLError as err:
            raise ConfigError(key, f"cannot read {value!r}: {err}") from None
    return out


def parse_fixed(items: list[str] | None) -> dict:
    fixed = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep:
            raise ConfigError("--fixed", f"expected NAME=VALUE, got {item!r}")
        try:
            fixed[int(name) if name.lstrip("-").isdigit() else name] = float(value)
        except ValueError:
            raise ConfigError("--fixed", f"{name}: expected a number, got {value!r}") from None
    return fixed


def read_poses(path: str) -> np.ndarray:
    """(m, 4, 4) poses from a .npy or .csv file of 4x4 or xyz-rpy rows."""
    from rlns.problems.ik.pose import parse_pose

    file = Path(path)
    if not file.is_file():
        raise ConfigError("--poses", f"file not found: {file}")
    try:
        if file.suffix == ".npy":
            rows = np.load(file, allow_pickle=False)
        elif file.suffix == ".csv":
            rows = _read_csv(file)
        else:
            raise ConfigError("--poses", f"{file}: expected a .npy or .csv file")
    except ValueError as err:
        raise ConfigError("--poses", f"{file}: {err}") from None
    rows = np.asarray(rows, dtype=float)
    if rows.shape[-2:] == (4, 4):
        return rows.reshape(-1, 4, 4)
    rows = rows.reshape(-1, rows.shape[-1]) if rows.ndim else rows
    if rows.ndim != 2 or rows.shape[1] not in (6, 16) or not len(rows):
        raise ConfigError("--poses", f"{file}: expected rows of 16 numbers (4x4) or 6 (x,y,z,roll,pitch,yaw), got shape {rows.shape}")
    if rows.shape[1] == 16:
        return rows.reshape(-1, 4, 4)
    out = []
    for i, row in enumerate(rows):
        try:
            out.append(parse_pose(row).homogeneous)
        except ConfigError as err:
            raise ConfigError("--poses", f"{file}, row {i}: {str(err).partition(': ')[2]}") from None
    return np.array(out)


def _read_csv(file: Path) -> np.ndarray:
    try:
        return np.loadtxt(file, delimiter=",", ndmin=2)
    except ValueError:
        return np.loadtxt(file, delimiter=",", ndmin=2, skiprows=1)  # a header line


def random_pose(robot, pose_seed: int, locked: dict[int, float]) -> np.ndarray:
    """The reachable pose of ``pose_seed``: forward kinematics of a joint vector drawn in the
    limits from ``default_rng([POSE_STREAM, pose_seed])`` (IKProblem's draw), locked joints
    at their values."""
    from rlns.problems.ik.problem import POSE_STREAM

    if isinstance(pose_seed, bool) or not isinstance(pose_seed, int) or pose_seed < 0:
        raise ConfigError("pose_seed", f"expected a non-negative integer, got {pose_seed!r}")
    rng = np.random.default_rng([POSE_STREAM, pose_seed])
    q = robot.lower + rng.random((1, robot.dof)) * (robot.upper - robot.lower)
    for index, value in locked.items():
        q[0, index] = value
    R, p = robot.chain.forward(q)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R[0], p[0]
    return T


def to_dict(result, target: np.ndarray, seconds: float) -> dict:
    return {
        "joints": result.joints,
        "fixed": result.fixed,
        "target": target.tolist(),
        "status": result.status,
        "message": result.message,
        "count": len(result.q),
        "solutions": [
            {"q": q.tolist(), "position_error": float(e[0]), "orientation_error": float(e[1]), "singular": bool(s)}
            for q, e, s in zip(result.q, result.fk_error, result.singular)
        ],
        "distance": result.distance.tolist(),
        "nfev": result.nfev,
        "nstarts": result.nstarts,
        "seed": result.seed,
        "seconds": seconds,
    }


def _unknown(key: str) -> str:
    import difflib

    close = difflib.get_close_matches(key, KEYS + PAPER_KEYS[:3], n=1)
    hint = f"did you mean {close[0]}? " if close else ""
    return f"unknown key; {hint}allowed: {', '.join(KEYS + PAPER_KEYS)} (the last ones run the paper's algorithms)"


def solve(overrides: list[str], poses_file: str | None, fixed_items: list[str] | None):
    """(robot name, targets (m, 4, 4), results, seconds) of the command; ConfigError on bad input."""
    from rlns.ik import solve_ik
    from rlns.ik._arm import lock, resolve_robot
    from rlns.problems.ik.pose import parse_pose

    keys = parse_overrides(overrides)
    fixed = parse_fixed(fixed_items)
    spec = {"name": keys.get("robot", "puma560"), **{f: keys[f] for f in ROBOT_FIELDS if f in keys}}
    robot = resolve_robot(spec["name"] if len(spec) == 1 else spec)
    if poses_file is not None and keys.get("pose") is not None:
        raise ConfigError("--poses", "give either pose=... or --poses FILE, not both")
    if poses_file is not None:
        targets = read_poses(poses_file)
    elif keys.get("pose") is not None:
        try:
            targets = parse_pose(keys["pose"]).homogeneous[None]
        except ConfigError as err:
            raise ConfigError("pose", str(err).partition(": ")[2]) from None
    else:
        targets = random_pose(robot, keys.get("pose_seed", 0), lock(robot, fixed).locked)[None]
    start = time.perf_counter()
    results = solve_ik(robot, targets, fixed, seed=keys.get("seed", 0))
    return robot, targets, results, time.perf_counter() - start


def json_text(robot, targets, results, seconds) -> str:
    items = [{"robot": robot.name, **to_dict(r, T, seconds / len(results))} for r, T in zip(results, targets)]
    return json.dumps(items[0] if len(items) == 1 else items, indent=2)


def csv_text(results) -> str:
    import csv
    import io

    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    dof = len(results[0].joints)
    writer.writerow(["pose", *(f"q{j + 1}" for j in range(dof)), "position_error", "orientation_error", "singular"])
    for i, r in enumerate(results):
        for q, e, s in zip(r.q, r.fk_error, r.singular):
            writer.writerow([i, *(repr(float(v)) for v in q), repr(float(e[0])), repr(float(e[1])), int(s)])
    return out.getvalue()
