"""rlns.solve_ik (rlns/ik): complete against the independent closed forms of
ik_closed_form.py, locked joints, URDF arms checked by a second method, and bad input."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import rlns
from ik_closed_form import puma560_ik, ur5_ik, wrap
from ik_reference import modified_ur5, second_method
from rlns.errors import ConfigError
from rlns.ik import IKResult, self_motion, solve_ik
from rlns.problems.ik import load_robot
from rlns.problems.ik.robots import URDF_ROBOTS, robots_dir

TOL = 1e-10  # solve_ik's default: every returned row reaches the pose within it


def pose_of(robot, q) -> np.ndarray:
    R, p = robot.chain.forward(np.atleast_2d(q))
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R[0], p[0]
    return T


def random_poses(robot, n, seed, fixed=None):
    """Forward kinematics of joint vectors uniform within the limits (``fixed`` joints at
    their value): reachable poses."""
    rng = np.random.default_rng(seed)
    Q = robot.lower + rng.random((n, robot.dof)) * (robot.upper - robot.lower)
    for index, value in (fixed or {}).items():
        Q[:, index] = value
    return np.array([pose_of(robot, q) for q in Q]), Q


def same_set(found: np.ndarray, truth: np.ndarray, tol: float = 1e-7) -> bool:
    """Every row of each within ``tol`` (wrapped joint distance) of a row of the other."""
    if len(found) != len(truth):
        return False
    if not len(found):
        return True
    d = np.linalg.norm(wrap(found[:, None, :] - truth[None, :, :]), axis=2)
    return bool(np.all(d.min(axis=0) <= tol) and np.all(d.min(axis=1) <= tol))


def check_rows(result: IKResult, robot) -> None:
    assert result.q.shape == (len(result.fk_error), robot.dof)
    assert np.all(result.fk_error <= TOL)
    assert np.all((result.q >= robot.lower) & (result.q <= robot.upper))
    d = np.linalg.norm(wrap(result.q[:, None] - result.q[None]), axis=2) + 10 * np.eye(len(result.q))
    assert len(result.q) < 2 or d.min() > 1e-4  # no duplicates
    assert np.array_equal(np.lexsort(result.q.T[::-1]), np.arange(len(result.q)))  # sorted


# --- completeness against the closed forms --------------------------------------------


@pytest.mark.parametrize("solver,name", [(puma560_ik, "puma560"), (ur5_ik, "ur5")])
def test_every_closed_form_solution_and_nothing_else(solver, name):
    robot = load_robot(name=name)
    poses, _ = random_poses(robot, 25, seed=39)
    results = solve_ik(name, poses)  # a batch: one result per pose
    counts = []
    for T, result in zip(poses, results):
        truth = solver(T)
        check_rows(result, robot)
        assert same_set(result.q, truth), (len(result.q), len(truth))
        assert result.status == "solved" and result.success
        counts.append(len(truth))
    assert counts.count(8) >= 10  # the poses hold the full 8 often (else this checks little)


def test_a_batch_answers_each_pose_as_alone_and_the_seed_fixes_the_answer():
    poses, _ = random_poses(load_robot(name="ur5"), 3, seed=1)
    batch = solve_ik("ur5", poses, seed=5)
    for T, result in zip(poses, batch):
        alone = solve_ik("ur5", T, seed=5)
        assert np.array_equal(alone.q, result.q) and alone.nfev == result.nfev
    again = solve_ik("ur5", poses[0], seed=5)
    other = solve_ik("ur5", poses[0], seed=6)
    assert np.array_equal(again.q, batch[0].q)
    assert same_set(other.q, again.q, 1e-9) and other.nfev != again.nfev  # other starts, same set


def test_the_readme_example_runs_and_gets_the_eight_solutions_it_promises():
    text = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    code = next(b for b in re.findall(r"```python\n(.*?)```", text, flags=re.S) if 'solve_ik("ur5", T)' in b)
    scope: dict = {}
    exec(compile(code, "README.md", "exec"), scope)
    r = scope["r"]
    assert r.q.shape == (8, 6) and r.status == "solved" and np.all(r.fk_error <= TOL)
    assert same_set(r.q, ur5_ik(scope["T"])) and len(scope["rs"]) == 2


def test_public_api_is_re_exported_lazily():
    assert rlns.solve_ik is solve_ik and rlns.IKResult is IKResult and rlns.self_motion is self_motion


# --- locked joints, singular and unreachable poses ------------------------------------


def test_locked_panda_joint_by_name_or_index_matches_a_second_method():
    robot = load_robot(name="panda")
    poses, Q = random_poses(robot, 1, seed=7)
    for T, q in zip(poses, Q):
        by_name = solve_ik("panda", T, fixed={"panda_joint7": q[6]})
        by_index = solve_ik(robot, T, fixed={6: q[6]})
        assert np.array_equal(by_name.q, by_index.q) and by_name.fixed == {"panda_joint7": q[6]}
        check_rows(by_name, robot)
        assert np.all(by_name.q[:, 6] == q[6])
        assert np.min(np.linalg.norm(by_name.q - q, axis=1)) < 1e-7  # the source configuration is one
        locked = _locked_robot(robot, q[6])
        other = second_method(locked, T, 1500, seed=0)
        assert same_set(by_name.q[:, :6], other, 1e-6), (len(by_name.q), len(other))


def _locked_robot(robot, value):
    import pinocchio as pin

    from rlns.problems.ik import Robot
    from rlns.problems.ik.chain import SerialChain

    reference = pin.neutral(robot.model)
    reference[6] = value
    model = pin.buildReducedModel(robot.model, [7], reference)
    frame = model.getFrameId("panda_hand_tcp")
    return Robot("panda6", model, frame, SerialChain.from_model(model, frame), robot.lower[:6], robot.upper[:6], {})


def test_a_continuum_is_flagged_once_and_an_unreachable_pose_says_how_far():
    robot = load_robot(name="puma560")
    q = np.array([0.3, -0.5, 0.4, 0.7, 0.0, -0.2])  # theta5 = 0: only theta4 + theta6 is fixed
    result = solve_ik("puma560", pose_of(robot, q))
    assert result.status == "singular" and result.singular.sum() == 1
    row = result.q[result.singular][0]
    assert np.isclose(wrap(row[3] + row[5] - (q[3] + q[5])), 0.0, atol=1e-8) and abs(row[4]) < 1e-6
    assert len(result.q) == 7  # the other three arm branches keep both wrist solutions
    far = np.eye(4)
    far[0, 3] = 3.0
    result = solve_ik("puma560", far)
    reach = 0.431 + np.hypot(0.0203, 0.4318) + 0.15  # beyond any link-length bound
    assert result.status == "unreachable" and not result.success and result.q.shape == (0, 6)
    assert result.distance[0] >= 3.0 - reach


def test_joint_ranges_wider_than_a_turn_hold_each_solution_once_per_turn():
    robot = load_robot(name="ur5", joint_range="model")  # [-2 pi, 2 pi], the elbow [-pi, pi]
    T, _ = random_poses(load_robot(name="ur5"), 1, seed=2)
    narrow = solve_ik("ur5", T[0])
    wide = solve_ik(robot, T[0])
    assert len(wide.q) == 2**5 * len(narrow.q)
    assert same_set(np.unique(np.round(wrap(wide.q), 9), axis=0), narrow.q, 1e-8)


# --- a URDF arm no analytic decomposition covers ---------------------------------------


def test_urdf_arm_without_special_geometry_matches_a_second_method(tmp_path):
    spec = {"name": "urdf", "urdf": str(modified_ur5(tmp_path)), "end_frame": "tool0", "joint_range": "pi"}
    robot = load_robot(**spec)
    poses, _ = random_poses(robot, 2, seed=3)
    for i, T in enumerate(poses):
        result = solve_ik(spec, T)
        check_rows(result, robot)
        assert same_set(result.q, second_method(robot, T, 1000, seed=i), 1e-6)
        assert len(result.q) >= 2


def test_a_urdf_arm_gets_the_urdf_limits_unless_told(tmp_path):
    spec = {"name": "urdf", "urdf": str(modified_ur5(tmp_path)), "end_frame": "tool0"}
    T, _ = random_poses(load_robot(**spec, joint_range="pi"), 1, seed=4)
    assert len(solve_ik(spec, T[0]).q) == 2**5 * len(solve_ik({**spec, "joint_range": "pi"}, T[0]).q)  # elbow +-pi


# --- bad input --------------------------------------------------------------------------


def urdf_with(tmp_path, joint_type):
    path = tmp_path / f"{joint_type}.urdf"
    path.write_text(f"""<robot name="two">
  <link name="base"/><link name="a"/><link name="b"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="{joint_type}"><parent link="a"/><child link="b"/><origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>""")
    return str(path)


IDENTITY = np.eye(4)
NOT_RIGID = np.diag([1.0, 2.0, 1.0, 1.0])
NAN_POSE = np.where(np.eye(4) == 1, np.nan, 0.0)


@pytest.mark.parametrize(
    "args,kwargs,field",
    [
        (("puma560", NOT_RIGID), {}, "T"),
        (("puma560", np.diag([-1.0, 1.0, 1.0, 1.0])), {}, "T"),  # reflection
        (("puma560", np.diag([1.0, 1.0, 1.0, 2.0])), {}, "T"),  # last row
        (("puma560", NAN_POSE), {}, "T"),
        (("puma560", np.eye(3)), {}, "T"),
        (("puma560", np.zeros((2, 4, 4, 1))), {}, "T"),
        (("puma560", np.zeros((0, 4, 4))), {}, "T"),
        (("puma560", "eye"), {}, "T"),
        (("puma560", np.stack([IDENTITY, NOT_RIGID])), {}, "T[1]"),
        (("kuka", IDENTITY), {}, "robot"),
        ((3, IDENTITY), {}, "robot"),
        (("ur5", IDENTITY), {"fixed": {"nojoint": 0.0}}, "fixed"),
        (("ur5", IDENTITY), {"fixed": {6: 0.0}}, "fixed"),
        (("ur5", IDENTITY), {"fixed": {0: 4.0}}, "fixed"),  # outside [-pi, pi]
        (("ur5", IDENTITY), {"fixed": {0: float("nan")}}, "fixed"),
        (("ur5", IDENTITY), {"fixed": [0.1]}, "fixed"),
        (("panda", IDENTITY), {"fixed": {"panda_joint4": 0.0}}, "fixed"),  # limits [-3.07, -0.07]
        (("panda", IDENTITY), {}, "fixed"),  # 7 free joints: lock one
        (("ur5", IDENTITY), {"seed": -1}, "seed"),
        (("ur5", IDENTITY), {"starts": 0}, "starts"),
        (("ur5", IDENTITY), {"tol": float("nan")}, "tol"),
    ],
)
def test_bad_input_is_a_config_error_naming_the_argument_before_any_work(args, kwargs, field, monkeypatch):
    from rlns.ik import _kernel

    def no_work(*_):
        raise AssertionError("the search started")

    monkeypatch.setattr(_kernel, "polish", no_work)
    with pytest.raises(ConfigError) as err:
        solve_ik(*args, **kwargs)
    assert err.value.field == field


@pytest.mark.parametrize(
    "spec,field",
    [
        ({"name": "urdf", "urdf": "nowhere.urdf", "end_frame": "tool0"}, "robot.urdf"),
        ({"name": "urdf", "urdf": str(robots_dir() / URDF_ROBOTS["ur5"][0])}, "robot.end_frame"),
        ({"name": "urdf", "urdf": str(robots_dir() / URDF_ROBOTS["ur5"][0]), "end_frame": "no_frame"}, "robot.end_frame"),
    ],
)
def test_bad_urdf_robots_are_config_errors(spec, field):
    with pytest.raises(ConfigError) as err:
        solve_ik(spec, IDENTITY)
    assert err.value.field == field


@pytest.mark.parametrize("joint_type", ["prismatic", "continuous"])
def test_a_chain_with_a_prismatic_or_continuous_joint_is_refused(tmp_path, joint_type):
    with pytest.raises(ConfigError, match="revolute") as err:
        solve_ik({"name": "urdf", "urdf": urdf_with(tmp_path, joint_type), "end_frame": "b"}, IDENTITY)
    assert err.value.field == "robot"


def test_joints_off_the_path_to_the_end_frame_are_locked(tmp_path):
    """A branch (the Panda's fingers, or here j2 when the end frame is on link a) is locked
    at its neutral value: the chain to the end frame is what is solved."""
    result = solve_ik({"name": "urdf", "urdf": urdf_with(tmp_path, "revolute"), "end_frame": "a"}, IDENTITY)
    # one joint about z cannot reach every pose, but the identity it can: q = 0
    assert result.status == "solved" and np.allclose(result.q, 0.0)


# --- rlns-ik on solve_ik -----------------------------------------------------------------


def cli(*args, capsys=None):
    """(exit status, stdout) of ``rlns-ik args`` in this process."""
    from rlns.cli.ik import main

    with pytest.raises(SystemExit) as exit_:
        main(list(args))
    return exit_.value.code, capsys.readouterr().out


def test_cli_solves_a_pose_and_a_file_of_poses_with_every_closed_form_solution(tmp_path, capsys):
    import json

    robot = load_robot(name="ur5")
    poses, _ = random_poses(robot, 3, seed=8)
    code, out = cli("robot=ur5", f"pose={poses[0].tolist()}", "--output", "json", capsys=capsys)
    found = json.loads(out)
    assert code == 0 and found["status"] == "solved" and found["count"] == len(ur5_ik(poses[0]))
    assert same_set(np.array([s["q"] for s in found["solutions"]]), ur5_ik(poses[0]))
    np.save(tmp_path / "poses.npy", poses)
    xyz_rpy = np.array([[*T[:3, 3], *_rpy(T[:3, :3])] for T in poses])
    np.savetxt(tmp_path / "poses.csv", xyz_rpy, delimiter=",", header="x,y,z,roll,pitch,yaw", comments="")
    np.savetxt(tmp_path / "rows16.csv", poses.reshape(3, 16), delimiter=",")
    for name in ("poses.npy", "poses.csv", "rows16.csv"):
        code, out = cli("robot=ur5", "--poses", str(tmp_path / name), "--output", "csv", capsys=capsys)
        rows = np.loadtxt(out.splitlines()[1:], delimiter=",")
        assert code == 0 and out.startswith("pose,q1,")
        for i, T in enumerate(poses):
            assert same_set(rows[rows[:, 0] == i, 1:7], ur5_ik(T), 1e-6), name


def _rpy(R):
    import pinocchio as pin

    return pin.rpy.matrixToRpy(R)


def test_cli_locks_a_joint_and_draws_the_pose_of_pose_seed_within_the_lock(capsys):
    import json

    code, out = cli("robot=panda", "--fixed", "panda_joint7=0.3", "pose_seed=2", "--output", "json", capsys=capsys)
    found = json.loads(out)
    assert code == 0 and found["fixed"] == {"panda_joint7": 0.3} and found["count"] >= 1
    assert all(s["q"][6] == 0.3 for s in found["solutions"])
    code, out = cli("robot=ur5", "pose_seed=3", capsys=capsys)  # same target as the paper's route draws
    from rlns.problems.ik import make

    assert code == 0 and f"{len(ur5_ik(make(robot='ur5', pose_seed=3).target.homogeneous))} distinct solutions" in out


@pytest.mark.parametrize(
    "args,status,text",
    [
        (["pose=[3,0,0,0,0,0]"], 1, "unreachable"),
        (["pose=[1,2]"], 2, "pose: expected 6 numbers"),
        (["robot=panda"], 2, "fixed"),
        (["robot=ur5", "--fixed", "elbow=1"], 2, "fixed"),
        (["robot=ur5", "--fixed", "elbow_joint"], 2, "--fixed"),
        (["robot=ur5", "--poses", "missing.npy"], 2, "--poses"),
        (["nokey=1"], 2, "nokey"),
        (["algorithm=random_search", "--fixed", "0=0.1"], 2, "--fixed"),
    ],
)
def test_cli_exit_status_and_message_of_bad_input(args, status, text, capsys):
    import json

    code, out = cli(*args, "--output", "json", capsys=capsys)
    error = json.loads(out)  # one pose: an error is a JSON object {error, kind, exit_status}
    assert code == status == error["exit_status"]
    if status == 2:
        assert text in error["error"] and error["kind"] == "bad_input"
    else:
        assert error["kind"] == text and "position error" in error["error"]
