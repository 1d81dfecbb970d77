"""``rlns.solve_ik`` on 100 random reachable poses per robot, beside EAIK when installed
(``pip install rlns[peers]``; otherwise the closed forms of tests/ik_closed_form.py are the
reference for PUMA560 and UR5, and the Panda has none).

Per robot: median process CPU time per pose (one pose a call, after a warm-up call), the
same for one call on the batch of 100, coverage of the reference set (its solutions
within the joint limits, matched to 1e-6 rad), rows that match no reference solution,
poses with two rows closer than the merge radius, the largest FK error, and EAIK's
median time. Then the UR5 changed so that EAIK has no decomposition (tests/ik_reference.py)
on 20 poses, against a second polish from 1000 starts a pose.
``python -m runners.bench ik_solve``; ``python -m runners.benchmarks.ik_solve``
prints the markdown table of docs/ik.md.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from rlns.ik import solve_ik
from rlns.problems.ik import load_robot
from rlns.problems.ik.solutions import wrap_angles

POSES = 100
SEED = 39
MATCH = 1e-6  # rad, wrapped joint distance: a returned row is a reference solution
PANDA_LOCKED = 6  # joint 7, 0-based (the joint EAIK's examples lock)
ROBOTS = ("puma560", "ur5", "panda")
MODIFIED_POSES = 20
SECOND_STARTS = 1000


def _poses(robot, rng):
    Q = robot.lower + rng.random((POSES, robot.dof)) * (robot.upper - robot.lower)
    R, p = robot.chain.forward(Q)
    T = np.tile(np.eye(4), (POSES, 1, 1))
    T[:, :3, :3], T[:, :3, 3] = R, p
    return T, Q


def _home_frames(chain):
    """World axes and origins of every joint, and the end pose, at q = 0 (for EAIK's H, P)."""
    R, p = np.eye(3), np.zeros(3)
    axes, origins = [], []
    for t in range(chain.dof):
        p = p + R @ chain.translations[t]
        R = R @ chain.rotations[t]
        K = chain.skews[t]
        axes.append(R @ np.array([K[2, 1], K[0, 2], K[1, 0]]))
        origins.append(p)
    return np.array(axes), np.array(origins), R @ chain.tool.rotation, p + R @ chain.tool.translation


def eaik_robot(robot, fixed=()):
    """EAIK's robot with this chain's kinematics (H, P built from its home frames), or None."""
    try:
        import eaik.pybindings.EAIK as EAIK
    except ImportError:
        return None
    H, O, R_end, p_end = _home_frames(robot.chain)
    P = np.vstack([O[0], np.diff(O, axis=0), p_end - O[-1]])
    return EAIK.Robot(H.T.copy(), P.T.copy(), R_end.copy(), list(fixed), True)


def _in_limits(robot, Q):
    """Distinct rows of Q shifted by whole turns into the limits (every copy), the others dropped."""
    Q = robot.lower + np.mod(Q - robot.lower, 2.0 * np.pi)
    extra = np.floor((robot.upper - robot.lower) / (2.0 * np.pi) - 1e-9).astype(int)
    copies = [Q + 2.0 * np.pi * np.array(k) for k in np.ndindex(*(extra + 1))]
    Q = np.concatenate(copies) if copies else Q
    Q = Q[np.all(Q <= robot.upper, axis=1)]
    keep = []
    for row in Q:
        if all(np.linalg.norm(row - other) > MATCH for other in keep):
            keep.append(row)
    return np.array(keep).reshape(-1, robot.dof)


def _eaik_sets(robot, T, fixed_value):
    """(EAIK's solutions within the limits per pose, median CPU s per pose), or None."""
    sets, times = [], []
    for i in range(len(T)):
        model = eaik_robot(robot, [] if fixed_value is None else [(PANDA_LOCKED, fixed_value[i])])
        if model is None:
            return None
        start = time.process_time()
        solution = model.calculate_IK(T[i])
        times.append(time.process_time() - start)
        Q = np.asarray(solution.Q).reshape(-1, robot.dof)
        sets.append(_in_limits(robot, Q[~np.asarray(solution.is_LS, dtype=bool)] if len(Q) else Q))
    return sets, float(np.median(times))


TESTS = Path(__file__).resolve().parents[2] / "tests"


def _closed_form_sets(name, T):
    sys.path.insert(0, str(TESTS))
    from ik_closed_form import puma560_ik, ur5_ik

    solver = {"puma560": puma560_ik, "ur5": ur5_ik}[name]
    robot = load_robot(name=name)
    return [_in_limits(robot, solver(M)) for M in T]


def _coverage(results, reference):
    found = total = unmatched = 0
    for result, truth in zip(results, reference):
        total += len(truth)
        if len(truth) and len(result.q):
            d = np.linalg.norm(wrap_angles(truth[:, None] - result.q[None]), axis=2)
            found += int((d.min(axis=1) <= MATCH).sum())
            unmatched += int((d.min(axis=0) > MATCH).sum())
        else:
            unmatched += len(result.q)
    return found, total, unmatched


def measure(name: str) -> dict:
    robot = load_robot(name=name)
    T, Q = _poses(robot, np.random.default_rng(SEED))
    locked = Q[:, PANDA_LOCKED] if name == "panda" else None

    def fixed(i):
        return None if locked is None else {PANDA_LOCKED: locked[i]}

    solve_ik(name, T[0], fixed(0))  # warm-up: numba's cache loaded
    results, times = [], []
    for i in range(POSES):
        start = time.process_time()
        results.append(solve_ik(name, T[i], fixed(i)))
        times.append(time.process_time() - start)
    row = {"robot": name if locked is None else "panda, joint 7 locked", "ms": 1e3 * float(np.median(times)),
           "ms_max": 1e3 * max(times), "solutions": sum(len(r.q) for r in results),
           "fk_error": max(float(r.fk_error.max()) if len(r.q) else 0.0 for r in results),
           "duplicates": sum(_has_duplicates(r.q) for r in results)}
    if locked is None:
        start = time.process_time()
        solve_ik(name, T)
        row["batch_ms"] = 1e3 * (time.process_time() - start) / POSES
    eaik = _eaik_sets(robot, T, locked)
    if eaik is not None:
        row["eaik_us"] = 1e6 * eaik[1]
        row["eaik"] = _coverage(results, eaik[0])
    if name in ("puma560", "ur5"):
        row["closed_form"] = _coverage(results, _closed_form_sets(name, T))
    return row


def measure_modified() -> dict:
    """The UR5 of tests/ik_reference.py (wrist 1 tilted, wrist 3 offset: EAIK has no
    decomposition for it) on MODIFIED_POSES poses, against the second polish (pinocchio,
    one start at a time, SECOND_STARTS uniform starts)."""
    sys.path.insert(0, str(TESTS))
    from ik_reference import modified_ur5, second_method

    with tempfile.TemporaryDirectory() as folder:
        spec = {"name": "urdf", "urdf": str(modified_ur5(Path(folder))), "end_frame": "tool0", "joint_range": "pi"}
        robot = load_robot(**spec)
    T, _ = _poses(robot, np.random.default_rng(SEED))
    T = T[:MODIFIED_POSES]
    solve_ik(robot, T[0])
    results, times = [], []
    for M in T:
        start = time.process_time()
        results.append(solve_ik(robot, M))
        times.append(time.process_time() - start)
    model = eaik_robot(robot)
    decomposed = None if model is None else bool(model.has_known_decomposition())
    reference = [second_method(robot, M, SECOND_STARTS, seed=0) for M in T]
    return {"robot": f"ur5 modified ({MODIFIED_POSES} poses)", "ms": 1e3 * float(np.median(times)), "ms_max": 1e3 * max(times),
            "solutions": sum(len(r.q) for r in results), "duplicates": sum(_has_duplicates(r.q) for r in results),
            "fk_error": max(float(r.fk_error.max()) if len(r.q) else 0.0 for r in results),
            "second": _coverage(results, reference), "eaik_decomposes": decomposed}


def _has_duplicates(q) -> bool:
    if len(q) < 2:
        return False
    d = np.linalg.norm(wrap_angles(q[:, None] - q[None]), axis=2) + 10.0 * np.eye(len(q))
    return bool(d.min() <= 1e-4)


def _ratio(cov) -> str:
    found, total, unmatched = cov
    return f"{found}/{total} ({100.0 * found / max(total, 1):.2f} %), {unmatched} unmatched"


def run() -> list[dict]:
    rows = []
    for name in ROBOTS:
        m = measure(name)
        note = f"max {m['ms_max']:.1f} ms; {m['solutions']} solutions; duplicates on {m['duplicates']} poses"
        rows.append({"name": f"{m['robot']}: time per pose, median", "value": m["ms"], "unit": "ms CPU", "note": note})
        if "batch_ms" in m:
            rows.append({"name": f"{m['robot']}: batch of {POSES}, per pose", "value": m["batch_ms"], "unit": "ms CPU", "note": ""})
        rows.append({"name": f"{m['robot']}: max FK error", "value": m["fk_error"], "unit": "m | rad", "note": ""})
        if "eaik" in m:
            rows.append({"name": f"{m['robot']}: EAIK time per pose", "value": m["eaik_us"], "unit": "us CPU",
                         "note": f"solve_ik / EAIK = {1e3 * m['ms'] / m['eaik_us']:.0f}; coverage of EAIK's set {_ratio(m['eaik'])}"})
        else:
            rows.append({"name": f"{m['robot']}: EAIK", "value": "not installed", "unit": "", "note": "pip install rlns[peers]"})
        if "closed_form" in m:
            rows.append({"name": f"{m['robot']}: coverage of the closed forms", "value": _ratio(m["closed_form"]), "unit": "", "note": ""})
    m = measure_modified()
    rows.append({"name": f"{m['robot']}: time per pose, median", "value": m["ms"], "unit": "ms CPU",
                 "note": f"max {m['ms_max']:.1f} ms; EAIK decomposes it: {m['eaik_decomposes']}"})
    rows.append({"name": f"{m['robot']}: coverage of the second polish", "value": _ratio(m["second"]), "unit": "",
                 "note": f"{SECOND_STARTS} starts a pose; max FK error {m['fk_error']:.1e}"})
    return rows


def markdown() -> str:
    lines = ["| robot | solve_ik ms/pose, median (max) | batch of 100, ms/pose | EAIK us/pose | coverage of EAIK's set "
             "| coverage of the closed forms | max FK error | poses with duplicates |", "|---|---|---|---|---|---|---|---|"]
    for name in ROBOTS:
        m = measure(name)
        eaik = f"{m['eaik_us']:.0f}" if "eaik" in m else "not installed"
        cov = _ratio(m["eaik"]) if "eaik" in m else "-"
        closed = _ratio(m["closed_form"]) if "closed_form" in m else "-"
        batch = f"{m['batch_ms']:.2f}" if "batch_ms" in m else "-"
        lines.append(f"| {m['robot']} | {m['ms']:.2f} ({m['ms_max']:.0f}) | {batch} | {eaik} | {cov} | {closed} "
                     f"| {m['fk_error']:.1e} | {m['duplicates']} |")
    m = measure_modified()
    eaik = "not installed" if m["eaik_decomposes"] is None else ("decomposes it" if m["eaik_decomposes"] else "no decomposition")
    lines.append(f"| {m['robot']} | {m['ms']:.2f} ({m['ms_max']:.0f}) | - | {eaik} | - "
                 f"| second polish: {_ratio(m['second'])} | {m['fk_error']:.1e} | {m['duplicates']} |")
    return "\n".join(lines)


if __name__ == "__main__":
    print(markdown())
