"""Inverse kinematics problems (rlns/problems/ik): kinematics, objective eq. (11), poses,
and solution counting checked against the independent closed forms of ik_closed_form.py."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import rlns.catalogue
from ik_closed_form import PUMA560_TABLE10, UR5_BASE, UR5_DH, dh_forward, puma560_ik, ur5_ik, wrap
from rlns.algorithms.base import clip_to_bounds, wrap_periodic
from rlns.errors import ConfigError
from rlns.optimize import minimize
from rlns.problems.ik import ik_solutions, load_robot, make, raw_solutions, refined_solutions
from rlns.problems.ik.solutions import merge, pose_errors, wrap_angles

# Random starts for "refinement from many starts": measured on 20 well-separated poses
# per robot, 60 uniform starts already gave all 8 solutions on 20/20; 120 for margin.
STARTS = 120
EVERYWHERE = {"candidate_position_tol": 10.0, "candidate_orientation_tol": 4.0}


def homogeneous(robot, q):
    R, p = robot.chain.forward(np.atleast_2d(q))
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R[0], p[0]
    return T


def matched(found: np.ndarray, truth: np.ndarray, tol: float) -> np.ndarray:
    """For each true solution, the index of the found one within tol (wrapped), or -1."""
    d = np.linalg.norm(wrap(found[None, :, :] - truth[:, None, :]), axis=2)
    return np.where(d.min(axis=1) <= tol, d.argmin(axis=1), -1)


def well_separated_poses(solver, robot, n, rng, min_gap=0.3):
    """Random reachable poses whose closed form gives 8 solutions pairwise >= min_gap apart
    (away from singularities, where two branches coincide and no count can tell them apart)."""
    poses = []
    while len(poses) < n:
        T = homogeneous(robot, rng.uniform(-np.pi, np.pi, 6))
        S = solver(T)
        gaps = np.linalg.norm(wrap(S[:, None] - S[None]), axis=2) + np.eye(len(S)) * 10
        if len(S) == 8 and gaps.min() >= min_gap:
            poses.append((T, S))
    return poses


# --- kinematics ---------------------------------------------------------------------


@pytest.mark.parametrize("name", ["puma560", "ur5", "panda"])
def test_batched_forward_kinematics_matches_pinocchio(name):
    robot = load_robot(name=name)
    q = robot.lower + np.random.default_rng(1).random((100, robot.dof)) * (robot.upper - robot.lower)
    R, p = robot.chain.forward(q)
    data = robot.model.createData()
    for i in range(len(q)):
        pin.framesForwardKinematics(robot.model, data, q[i])
        M = data.oMf[robot.frame_id]
        assert np.max(np.abs(M.rotation - R[i])) <= 1e-12
        assert np.max(np.abs(M.translation - p[i])) <= 1e-12


@pytest.mark.parametrize("a2", [0.431, 0.4318])
def test_puma560_model_is_table10_dh(a2):
    robot = load_robot(name="puma560", a2=a2)
    table = [row if i != 1 else (0.0, a2, 0.0) for i, row in enumerate(PUMA560_TABLE10)]
    for q in np.random.default_rng(2).uniform(-np.pi, np.pi, (30, 6)):
        assert np.max(np.abs(homogeneous(robot, q) - dh_forward(q, table))) <= 1e-12


def test_ur5_urdf_is_the_dh_model_closed_form_uses():
    robot = load_robot(name="ur5")
    for q in np.random.default_rng(3).uniform(-np.pi, np.pi, (30, 6)):
        # 1e-10: the URDF writes pi/2 as 1.57079632679 (error ~5e-12 rad per joint)
        assert np.max(np.abs(homogeneous(robot, q) - UR5_BASE @ dh_forward(q, UR5_DH))) <= 1e-10


@pytest.mark.parametrize("solver,robot_name", [(puma560_ik, "puma560"), (ur5_ik, "ur5")])
def test_closed_forms_reach_the_target(solver, robot_name):
    robot = load_robot(name=robot_name)
    for T, S in well_separated_poses(solver, robot, 5, np.random.default_rng(4)):
        for q in S:
            assert np.max(np.abs(homogeneous(robot, q) - T)) <= 1e-9


# --- objective and targets ----------------------------------------------------------


def test_objective_is_eq11():
    problem = make(robot="puma560", pose_seed=5, alpha=0.3)
    q = np.random.default_rng(5).uniform(-np.pi, np.pi, (4, 6))
    T_hat = problem.target.homogeneous
    expected = [
        0.3 * np.linalg.norm(T_hat[:3, :3] - T[:3, :3], "fro") + 0.7 * np.linalg.norm(T_hat[:3, 3] - T[:3, 3])
        for T in (dh_forward(row, PUMA560_TABLE10) for row in q)
    ]
    np.testing.assert_allclose(problem.evaluate(q), expected, rtol=1e-12)
    assert np.all(problem.evaluate(puma560_ik(T_hat)) <= 1e-12)


def test_pose_seed_gives_reproducible_reachable_targets_on_their_own_stream():
    a, b, c = (make(robot="puma560", pose_seed=s) for s in (7, 7, 8))
    assert np.array_equal(a.target.homogeneous, b.target.homogeneous)
    assert not np.allclose(a.target.homogeneous, c.target.homogeneous)
    assert len(puma560_ik(a.target.homogeneous)) == 8
    # a run seeded like the pose must not start from the pose's source joint vector
    first = a.sample_uniform(1, np.random.default_rng(7))[0]
    assert not np.allclose(first, a.instance["pose_from_q"])


def test_explicit_pose_as_rpy_vector_and_as_matrix():
    xyzrpy = [0.3, 0.2, 0.4, 0.1, -0.2, 0.3]
    p6 = make(robot="ur5", pose=xyzrpy)
    R = pin.rpy.rpyToMatrix(0.1, -0.2, 0.3)
    assert np.allclose(p6.target.rotation, R) and np.allclose(p6.target.translation, xyzrpy[:3])
    p44 = make(robot="ur5", pose=p6.target.homogeneous.tolist())
    assert np.allclose(p44.target.homogeneous, p6.target.homogeneous)


@pytest.mark.parametrize(
    "pose",
    [
        np.diag([1.0, 1.0, 1.0, 2.0]),  # last row not [0, 0, 0, 1]
        np.diag([1.1, 1.0, 1.0, 1.0]),  # scaled rotation
        np.diag([-1.0, 1.0, 1.0, 1.0]),  # reflection, det = -1
        np.eye(3),  # wrong shape
        [0.1, 0.2, 0.3, 0.0, 0.0],  # 5 numbers
        [0.1, 0.2, float("nan"), 0.0, 0.0, 0.0],
        "0.1 0.2 0.3",
    ],
)
def test_malformed_pose_is_a_config_error_naming_problem_pose(pose):
    with pytest.raises(ConfigError) as err:
        make(robot="puma560", pose=pose)
    assert err.value.field == "problem.pose"


def test_pose_beyond_reach_is_a_config_error():
    with pytest.raises(ConfigError, match="unreachable") as err:
        make(robot="puma560", pose=[2.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    assert err.value.field == "problem.pose"


def test_registry_and_robot_options():
    assert rlns.catalogue.get_problem("ur5_ik", pose_seed=1).name == "ur5_ik"
    assert make(robot={"name": "puma560", "a2": 0.4318}).robot.spec["a2"] == 0.4318
    with pytest.raises(ConfigError) as err:
        make(robot={"name": "ur5", "end_frame": "nowhere"})
    assert err.value.field == "problem.robot.end_frame"
    with pytest.raises(ConfigError) as err:
        make(robot="kuka")
    assert err.value.field == "problem.robot.name"


# --- counting -----------------------------------------------------------------------


def test_whole_turn_joints_wrap_around_and_limited_joints_clip():
    puma, panda = make(robot="puma560"), make(robot="panda")
    assert puma.periodic.all() and panda.periodic is None  # Panda's joints span less than a turn
    assert make(robot="puma560", joint_space="clip").periodic is None
    X = np.array([[3.5, -3.5, np.inf, -np.inf, np.pi, 0.1]])
    wrapped = clip_to_bounds(X, puma)
    assert np.allclose(wrapped, [[3.5 - 2 * np.pi, 2 * np.pi - 3.5, np.pi, -np.pi, -np.pi, 0.1]])
    assert np.allclose(puma.evaluate(wrapped), puma.evaluate(np.where(np.isfinite(X), X, wrapped)))
    assert np.allclose(clip_to_bounds(X, make(robot="puma560", joint_space="clip")), np.clip(X, -np.pi, np.pi))
    with pytest.raises(ConfigError, match="problem.joint_space"):
        make(robot="puma560", joint_space="torus")


def test_only_periodic_coordinates_wrap_where_the_box_is_mixed():
    problem = make(robot="puma560")
    problem.periodic = np.array([True, False, True, False, True, False])  # as a mixed URDF arm would have
    X = np.array([[3.5, 3.5, -3.5, -3.5, np.inf, 0.1]])
    assert np.allclose(wrap_periodic(X, problem), [[3.5 - 2 * np.pi, 3.5, 2 * np.pi - 3.5, -3.5, np.inf, 0.1]])
    assert np.allclose(clip_to_bounds(X, problem), [[3.5 - 2 * np.pi, np.pi, 2 * np.pi - 3.5, -np.pi, np.pi, 0.1]])


def test_wrap_and_merge_treat_angles_modulo_two_pi():
    assert np.allclose(wrap_angles(np.array([np.pi, -np.pi, 3 * np.pi, 0.5])), [np.pi, np.pi, np.pi, 0.5])
    X = np.array([[3.1, 0.0], [-3.1, 0.0], [0.0, 0.0], [0.05, 0.0]])  # 3.1 and -3.1 are 0.083 apart
    keep = merge(X, np.array([0.0, 1.0, 2.0, 3.0]), radius=0.1)
    assert keep.tolist() == [0, 2]


def test_raw_count_counts_distinct_members_within_tolerance():
    problem = make(robot="puma560", pose_seed=11)
    truth = puma560_ik(problem.target.homogeneous)
    rng = np.random.default_rng(11)
    # 3 of the 8 solutions, each held by 5 members perturbed by 1e-5 rad (pose error
    # < 1e-4, inside the 1e-3 tolerance), one copy shifted by 2 pi where it stays in the box
    members = np.repeat(truth[:3], 5, axis=0) + 1e-5 * rng.standard_normal((15, 6))
    shifted = np.where(members[:1] > 0, members[:1] - 2 * np.pi, members[:1] + 2 * np.pi)
    far = truth[3:] + 0.3  # near the other 5, but far outside the pose tolerance
    X = np.vstack([members, shifted, far])
    raw = raw_solutions(problem, X)
    assert len(raw) == 3
    assert np.all(matched(raw.q, truth[:3], 1e-3) >= 0)
    assert np.all(raw.position_error <= 1e-3) and np.all(raw.orientation_error <= 1e-3)


@pytest.mark.parametrize("solver,robot_name", [(puma560_ik, "puma560"), (ur5_ik, "ur5")])
def test_refinement_from_many_starts_finds_exactly_the_eight_closed_form_solutions(solver, robot_name):
    robot = load_robot(name=robot_name)
    rng = np.random.default_rng(12)
    for T, truth in well_separated_poses(solver, robot, 3, rng):
        problem = make(robot=robot_name, pose=T, **EVERYWHERE)
        refined = refined_solutions(problem, problem.sample_uniform(STARTS, rng))
        assert len(refined) == 8
        assert sorted(matched(refined.q, truth, 1e-7).tolist()) == list(range(8))
        assert np.all(refined.position_error < 1e-9) and np.all(refined.orientation_error < 1e-9)


def test_refined_dedup_keeps_true_branches_closer_than_the_merge_radius():
    problem = make(robot="puma560", pose_seed=23)  # near the elbow singularity
    truth = puma560_ik(problem.target.homogeneous)
    gaps = np.linalg.norm(wrap(truth[:, None] - truth[None]), axis=2) + 10 * np.eye(8)
    assert gaps.min() < problem.params.merge_radius  # else this test checks nothing
    X = truth + 1e-4 * np.random.default_rng(23).standard_normal(truth.shape)
    assert len(refined_solutions(problem, np.vstack([X, X[::-1]]))) == 8


def test_refinement_only_polishes_what_the_population_holds():
    problem = make(robot="puma560", pose_seed=13)
    truth = puma560_ik(problem.target.homogeneous)
    rng = np.random.default_rng(13)
    # members 0.02 rad from two solutions (inside the candidate tolerances), plus
    # members far from every solution (outside them): refinement must yield those two only
    near = np.repeat(truth[[2, 5]], 10, axis=0) + 0.02 * rng.standard_normal((20, 6)) / np.sqrt(6)
    X = np.vstack([near, problem.sample_uniform(50, rng)])
    pos, rot = pose_errors(problem, X[20:])
    X = np.vstack([near, X[20:][(pos > 0.05) | (rot > 0.2)]])
    refined = refined_solutions(problem, X)
    assert len(refined) == 2
    assert sorted(matched(refined.q, truth, 1e-7)[[2, 5]].tolist()) == [0, 1]


def test_redundant_arm_reports_a_continuum():
    problem = make(robot="panda", pose_seed=0, **EVERYWHERE)
    found = ik_solutions(problem, problem.sample_uniform(100, np.random.default_rng(14)))
    assert found["continuum"] is True
    assert all(e < 1e-9 for e in found["refined"]["position_error"])


def test_result_columns_hold_solutions_and_target():
    import json

    problem = make(robot="puma560", pose_seed=15)
    truth = puma560_ik(problem.target.homogeneous)
    columns = problem.result_columns(truth, problem.evaluate(truth))
    assert columns["ik_raw_count"] == 8 and columns["ik_refined_count"] == 8
    stored = json.loads(columns["ik_solutions"])
    assert np.allclose(stored["target_pose"], problem.target.homogeneous)
    assert sorted(matched(np.array(stored["refined"]["q"]), truth, 1e-9).tolist()) == list(range(8))


def test_optimizer_end_to_end_through_the_counting_objective():
    """A short seeded run: the counting objective sees IK values and refinement of the
    final population yields only true solutions (no count asserted: it depends on the
    algorithm, measured separately in docs/ik.md)."""
    from rlns.catalogue import get_algorithm as get

    problem = make(robot="puma560", pose_seed=16)
    res = minimize(get("random_search"), problem, population=200, iterations=5, seed=0)
    assert res.evaluations >= 200 * 5
    refined = refined_solutions(problem, res.X)
    truth = puma560_ik(problem.target.homogeneous)
    assert np.all(matched(truth, refined.q, 1e-7) >= 0)


# --- rlns-ik ------------------------------------------------------------------------


def run_cli(*overrides):
    import io

    from rich.console import Console

    from rlns.cli.ik import run

    out = io.StringIO()
    status = run(list(overrides), Console(file=out, width=200))
    return status, out.getvalue()


def test_cli_prints_every_solution_of_a_reachable_pose():
    pose = make(robot="ur5", pose_seed=3).target.homogeneous.tolist()
    # tiny budget; refining from everywhere makes the output not depend on the algorithm
    status, text = run_cli(
        "robot=ur5", f"pose={pose}", "algorithm=random_search", "population=120", "iterations=1",
        "problem.candidate_position_tol=10", "problem.candidate_orientation_tol=4",
    )
    assert status == 0, text
    assert f"{len(ur5_ik(np.array(pose)))} distinct solutions" in text


@pytest.mark.parametrize(
    "pose,status,message",
    [
        ("[0,0,0.3,0,0,0]", 1, "no solution found"),  # wrist centre on the shoulder axis: r < d3
        ("[3,0,0.3,0,0,0]", 1, "unreachable"),
        ("[[1,0,0,0],[0,2,0,0],[0,0,1,0],[0,0,0,1]]", 2, "problem.pose"),
        ("[1,2]", 2, "problem.pose"),
    ],
)
def test_cli_exit_status_for_unreachable_and_malformed_poses(pose, status, message):
    code, text = run_cli(f"pose={pose}", "algorithm=random_search", "population=50", "iterations=2")
    assert code == status and message in text


def test_cli_rejects_unknown_robot_and_keys():
    assert run_cli("robot=kuka")[0] == 2
    assert run_cli("nokey=3")[0] == 2


REACHABLE = ["robot=ur5", "algorithm=random_search", "population=120", "iterations=1",
             "problem.candidate_position_tol=10", "problem.candidate_orientation_tol=4"]


def test_cli_help_and_json_and_csv_outputs_hold_every_solution_in_full(capsys):
    import json
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "rlns.cli.ik", "--help"], capture_output=True, text=True)
    assert out.returncode == 0 and "--output {table,json,csv}" in out.stdout and "pose_seed" in out.stdout
    from rlns.cli.ik import main

    pose = make(robot="ur5", pose_seed=3).target.homogeneous.tolist()
    for fmt in ("json", "csv"):
        with pytest.raises(SystemExit) as exit_:
            main([*REACHABLE, f"pose={pose}", "--output", fmt])
        assert exit_.value.code == 0
        text = capsys.readouterr().out
        truth = ur5_ik(np.array(pose))
        if fmt == "json":
            found = json.loads(text)
            q = np.array([s["q"] for s in found["solutions"]])
            assert found["refined_count"] == len(truth) == len(q) and found["robot"] == "ur5"
        else:
            lines = text.strip().splitlines()
            assert lines[0].startswith("q1,q2,q3,q4,q5,q6,position_error")
            q = np.array([[float(v) for v in line.split(",")[:6]] for line in lines[1:]])
        assert np.all(matched(truth, q, 1e-7) >= 0)  # full precision: every closed-form branch


@pytest.mark.parametrize("dof", [6, 7])
def test_solution_tables_keep_every_number_whole_in_80_columns(dof):
    import io

    from rich.console import Console

    from rlns.cli.ik import solutions_table

    q = [[-3.14159265, 2.5, -0.8, 0.123456, 3.0, -2.9, 1.0][:dof]] * 3
    found = {"refined": {"q": q, "position_error": [3e-10] * 3, "orientation_error": [2e-10] * 3}}
    out = io.StringIO()
    Console(file=out, width=80).print(solutions_table(found, dof, "t", 80))
    text = out.getvalue()
    assert "…" not in text and max(map(len, text.splitlines())) <= 80
    assert ("-3.14159" if dof == 6 else "-3.1416") in text and "3e-10" in text
