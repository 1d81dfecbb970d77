"""rlns.self_motion (rlns/ik/_family.py): the Panda's solutions as branches over joint 7,
each link checked by an independent continuation (pinocchio's polish at the midpoint)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from ik_closed_form import wrap
from rlns.errors import ConfigError
from rlns.ik import self_motion
from rlns.params import build_params
from rlns.problems.ik import Robot, load_robot
from rlns.problems.ik.chain import SerialChain
from rlns.problems.ik.problem import IKParams, IKProblem
from rlns.problems.ik.solutions import refined_solutions
from test_solve_ik import check_rows, pose_of

M = 31


@pytest.fixture(scope="module")
def panda():
    robot = load_robot(name="panda")
    rng = np.random.default_rng(0)
    q = robot.lower + (0.3 + 0.4 * rng.random(7)) * (robot.upper - robot.lower)  # away from the limits
    T = pose_of(robot, q)
    return robot, q, T, self_motion("panda", T, m=M)


def _locked(robot, value) -> Robot:
    reference = pin.neutral(robot.model)
    reference[6] = value
    model = pin.buildReducedModel(robot.model, [7], reference)
    frame = model.getFrameId("panda_hand_tcp")
    return Robot("panda6", model, frame, SerialChain.from_model(model, frame), robot.lower[:6], robot.upper[:6], {})


def test_every_slice_holds_solutions_at_its_grid_value_and_each_is_in_one_branch(panda):
    robot, q, _, result = panda
    assert result.joint == "panda_joint7" and np.allclose(result.grid, np.linspace(robot.lower[6], robot.upper[6], M))
    for value, s in zip(result.grid, result.slices):
        check_rows(s, robot)
        assert np.all(s.q[:, 6] == value)
    members = sorted((int(j), tuple(row)) for b in result.branches for j, row in zip(b.slices, b.q))
    assert members == sorted((j, tuple(row)) for j, s in enumerate(result.slices) for row in s.q)  # a partition
    for b in result.branches:
        assert np.array_equal(b.slices, np.arange(b.slices[0], b.slices[-1] + 1))
        assert b.range == (result.grid[b.slices[0]], result.grid[b.slices[-1]])
    assert max(len(b.slices) for b in result.branches) >= 5  # the family is followed, not cut in pieces
    lo, hi = result.grid[[0, -1]]
    assert any(b.range[0] - (hi - lo) / (M - 1) <= q[6] <= b.range[1] + (hi - lo) / (M - 1) for b in result.branches)


def test_each_link_of_a_branch_is_continuous_by_an_independent_continuation(panda):
    robot, _, T, result = panda
    links = 0
    for b in result.branches:
        for a, c, j in zip(b.q[:-1], b.q[1:], b.slices[:-1]):
            middle = 0.5 * (result.grid[j] + result.grid[j + 1])
            params = build_params(IKParams, {"pose": T, "candidate_position_tol": 10.0, "candidate_orientation_tol": 4.0},
                                  prefix="problem")
            start = a[:6] + 0.5 * wrap(c[:6] - a[:6])
            found = refined_solutions(IKProblem(_locked(robot, middle), params), start[None]).q
            assert len(found) == 1
            gap = np.linalg.norm(wrap(c[:6] - a[:6]))
            assert np.linalg.norm(wrap(found[0] - a[:6])) <= gap and np.linalg.norm(wrap(found[0] - c[:6])) <= gap
            links += 1
    assert links >= 8


def test_same_seed_same_branches(panda):
    robot, _, T, result = panda
    again = self_motion("panda", T, m=M)
    assert [b.range for b in again.branches] == [b.range for b in result.branches]
    assert all(np.array_equal(a.q, b.q) for a, b in zip(again.branches, result.branches))


@pytest.mark.parametrize("args,kwargs,field", [
    (("puma560",), {}, "fixed"),
    (("panda",), {"m": 1}, "m"),
    (("panda",), {"joint": "panda_joint3", "fixed": {"panda_joint3": 0.1}}, "joint"),
    (("panda",), {"joint": "wrist"}, "joint"),
    (("panda",), {"jump": -1.0}, "jump"),
])
def test_bad_input_names_the_argument(args, kwargs, field):
    T = pose_of(load_robot(name="panda"), np.zeros(7))
    with pytest.raises(ConfigError) as err:
        self_motion(*args, T, **kwargs)
    assert err.value.field == field


def test_a_stack_of_poses_is_refused():
    T = pose_of(load_robot(name="panda"), np.zeros(7))
    with pytest.raises(ConfigError) as err:
        self_motion("panda", np.stack([T, T]))
    assert err.value.field == "T"
