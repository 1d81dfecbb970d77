"""Counting IK solutions in a final population: raw and refined (docs/ik.md).

- **raw**: members whose position error ``||E_hat - E||`` (m) and rotation angle error
  (rad, angle of ``Q_hat^T Q``) are within ``position_tol`` / ``orientation_tol``, merged
  greedily best-first when closer than ``merge_radius`` in joint space with every angle
  difference wrapped to (-pi, pi]. This is the population as the algorithm left it
  (comparable with the paper's Table 11).
- **refined**: every member within the looser ``candidate_*`` tolerances (near-duplicates
  within ``refined_merge_radius`` dropped) is polished by Levenberg-Marquardt (damped least squares)
  on the SE(3) log error with pinocchio's frame Jacobian, kept when both errors fall
  below ``refine_tol``, wrapped into the joint box and deduplicated with the much smaller
  ``refined_merge_radius``: polished solutions agree to ~1e-8 rad, while two true
  solutions near a singularity can be closer than ``merge_radius`` (measured: 0.07 rad).

For a redundant arm (more joints than the 6 pose constraints) the solutions form a
continuum: ``continuum`` is then True and the counts are only "distinct samples".
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin

from rlns.niches import seed_merge
from rlns.problems.base import Problem  # an IKProblem (rlns.problems.ik.problem, which imports this module)
from rlns.problems.ik.pose import rotation_angle

POSE_DIM = 6


@dataclasses.dataclass
class Solutions:
    """Distinct solutions (rows of ``q``) with their pose errors, best first."""

    q: np.ndarray  # (m, dof)
    position_error: np.ndarray  # (m,) metres
    orientation_error: np.ndarray  # (m,) radians

    def __len__(self) -> int:
        return len(self.q)

    def to_dict(self) -> dict[str, list]:
        return {k: v.tolist() for k, v in dataclasses.asdict(self).items()}


def wrap_angles(q: np.ndarray) -> np.ndarray:
    """Angles mapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - q, 2.0 * np.pi)


def pose_errors(problem: Problem, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(position error (n,) in m, rotation angle error (n,) in rad) of the rows of X."""
    Q, E = problem.robot.chain.forward(X)
    return np.linalg.norm(E - problem.target.translation, axis=1), rotation_angle(problem.target.rotation, Q)


def merge(X: np.ndarray, score: np.ndarray, radius: float) -> np.ndarray:
    """Indices of representatives, best ``score`` first: the seed merge of
    :func:`rlns.niches.seed_merge` with wrapped joint differences."""
    return seed_merge(X, score, radius, difference=wrap_angles)


def _select(problem: Problem, X: np.ndarray, position_tol: float, orientation_tol: float, radius: float) -> Solutions:
    pos, rot = pose_errors(problem, X)
    ok = (pos <= position_tol) & (rot <= orientation_tol)
    X, pos, rot = X[ok], pos[ok], rot[ok]
    keep = merge(X, pos + rot, radius)
    return Solutions(X[keep], pos[keep], rot[keep])


def raw_solutions(problem: Problem, X: np.ndarray) -> Solutions:
    """Distinct members of X within the raw tolerances, as they are."""
    p = problem.params
    return _select(problem, X, p.position_tol, p.orientation_tol, p.merge_radius)


def polish(problem: Problem, q0: np.ndarray) -> np.ndarray:
    """Levenberg-Marquardt on ``log6(target^-1 M(q))`` from ``q0`` with damping
    ``lambda = ||e||^2 + 1e-12`` (Yamashita-Fukushima; the floor keeps the normal
    matrix invertible for a redundant arm), Jacobian ``Jlog6 * J_frame(LOCAL)``."""
    robot, target = problem.robot, problem.target
    data = robot.model.createData()
    q = q0.copy()
    for _ in range(problem.params.refine_iterations):
        pin.framesForwardKinematics(robot.model, data, q)
        offset = target.actInv(data.oMf[robot.frame_id])
        error = pin.log6(offset).vector
        if np.max(np.abs(error)) < 0.1 * problem.params.refine_tol:
            break
        J = pin.Jlog6(offset) @ pin.computeFrameJacobian(robot.model, data, q, robot.frame_id, pin.LOCAL)
        damping = error @ error + 1e-12
        q = q - np.linalg.solve(J.T @ J + damping * np.eye(len(q)), J.T @ error)
    return q


def to_box(problem: Problem, q: np.ndarray) -> np.ndarray:
    """Joint vectors shifted by multiples of 2 pi into the joint box where possible."""
    lower = problem.lower
    q = lower + np.mod(q - lower, 2.0 * np.pi)
    return np.where(q > problem.upper, q - 2.0 * np.pi, q)


def refined_solutions(problem: Problem, X: np.ndarray) -> Solutions:
    """Candidates within the candidate tolerances, polished, checked below refine_tol, deduplicated."""
    p = problem.params
    # every candidate is polished (near-duplicates dropped first): merging them with
    # merge_radius would fuse true branches that lie closer than it near a singularity
    starts = _select(problem, X, p.candidate_position_tol, p.candidate_orientation_tol, p.refined_merge_radius).q
    polished = to_box(problem, np.array([polish(problem, q) for q in starts]).reshape(-1, problem.dim))
    inside = np.all((polished >= problem.lower) & (polished <= problem.upper), axis=1)
    return _select(problem, polished[inside], p.refine_tol, p.refine_tol, p.refined_merge_radius)


def ik_solutions(problem: Problem, X: np.ndarray) -> dict:
    """Everything a runner stores for one run: counts, solutions and pose errors, target."""
    raw, refined = raw_solutions(problem, X), refined_solutions(problem, X)
    return {
        "raw_count": len(raw),
        "refined_count": len(refined),
        "continuum": problem.dim > POSE_DIM,
        "raw": raw.to_dict(),
        "refined": refined.to_dict(),
        "target_pose": problem.instance["target_pose"],
    }
