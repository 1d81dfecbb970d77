"""References for rlns.solve_ik beyond the closed forms (tests and
runners/benchmarks/ik_solve.py): a UR5 changed so that no analytic decomposition applies,
and a second, independent polish."""

from __future__ import annotations

import numpy as np

from rlns.params import build_params
from rlns.problems.ik.problem import IKParams, IKProblem
from rlns.problems.ik.robots import URDF_ROBOTS, robots_dir
from rlns.problems.ik.solutions import refined_solutions


def second_method(robot, T, starts, seed):
    """The package's other polish (pinocchio's frame Jacobian and log6, one start at a
    time: rlns.problems.ik.solutions) from many uniform starts."""
    params = build_params(IKParams, {"pose": T, "candidate_position_tol": 10.0, "candidate_orientation_tol": 4.0},
                          prefix="problem")
    problem = IKProblem(robot, params)
    return refined_solutions(problem, problem.sample_uniform(starts, np.random.default_rng(seed))).q


def modified_ur5(tmp_path):
    """UR5 with wrist 1 tilted by 0.3 rad and wrist 3 offset by 4 cm: axes 2-4 are no longer
    parallel and the wrist axes do not meet (EAIK 1.2.2: no known decomposition, docs/ik.md)."""
    text = (robots_dir() / URDF_ROBOTS["ur5"][0]).read_text()
    for old, new in [('rpy="0.0 1.57079632679 0.0" xyz="0.0 0.0 0.39225"', 'rpy="0.3 1.57079632679 0.0" xyz="0.0 0.0 0.39225"'),
                     ('rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.09465"', 'rpy="0.0 0.0 0.0" xyz="0.04 0.0 0.09465"')]:
        assert text.count(old) == 1
        text = text.replace(old, new)
    path = tmp_path / "ur5_modified.urdf"
    path.write_text(text)
    return path
