"""``rlns-ik``: every distinct inverse kinematics solution of a pose, in a rich table.

    rlns-ik robot=ur5 pose="[x,y,z,roll,pitch,yaw]"     (or a 4x4 as nested lists)
    rlns-ik robot=panda --fixed panda_joint7=0.3 --poses poses.csv --output json

By default :func:`rlns.solve_ik` answers (:mod:`rlns.cli.ik_solve`: keys, ``--poses``,
``--fixed``). With ``algorithm=<name>`` (or ``population``, ``iterations``, any
``algorithm.*`` / ``problem.*`` key) the paper's route runs instead: Hydra-style overrides
of ``conf/ik.yaml`` (composed with Hydra's compose API, so the problem and algorithm groups
are the runner's), the algorithm once, then its final population counted and refined
(rlns.problems.ik.solutions). Exit status: 0 solutions printed; 1 unreachable pose
(beyond the arm's reach, or no solution found); 2 bad input (malformed pose, unknown
key...), the message naming the field.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import sys
import time

import numpy as np
from rich import box
from rich.console import Console
from rich.measure import Measurement
from rich.markup import escape
from rich.table import Table

SHORTHANDS = {
    "robot": "problem/robot",
    "pose": "problem.pose",
    "pose_seed": "problem.pose_seed",
    "end_frame": "problem.robot.end_frame",
}
EXIT_UNREACHABLE, EXIT_BAD_INPUT = 1, 2
# the keys rlns-ik takes (rlns.cli.overrides.prepare): the shorthands and those of conf/ik.yaml;
# algorithm.* and problem.* are checked when built
IK_KEYS = {**dict.fromkeys(SHORTHANDS), "population": None, "iterations": None, "seed": None, "algorithm": "*", "problem": "*"}
ERROR_KINDS = {EXIT_UNREACHABLE: "unreachable", EXIT_BAD_INPUT: "bad_input"}


def expand(overrides: list[str]) -> list[str]:
    """``robot=ur5`` -> ``problem/robot=ur5`` etc.; other overrides unchanged."""
    out = []
    for item in overrides:
        key, sep, value = item.partition("=")
        out.append(f"{SHORTHANDS[key]}={value}" if sep and key in SHORTHANDS else item)
    return out


def compose(overrides: list[str]) -> dict:
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from omegaconf import OmegaConf

    from rlns import catalogue
    from rlns.cli.overrides import prepare

    catalogue.register()  # the params/ nodes conf/ik.yaml merges under its selections
    with initialize_config_dir(config_dir=str(catalogue.CONF_DIR), version_base="1.3"):
        cfg = hydra_compose("ik", overrides=prepare(expand(overrides), catalogue.CONF_DIR, IK_KEYS))
    return OmegaConf.to_container(cfg, resolve=True)


def solutions_table(found: dict, dof: int, title: str, width: int = 80) -> Table:
    """The refined solutions, with as many decimals (5 down to 2) as fit in ``width``
    columns: a number is never cut (rich would end it with an ellipsis)."""
    for decimals in (5, 4, 3, 2):
        table = _table(found, dof, title, decimals)
        if _width(table) <= width:
            break
    return table


def _table(found: dict, dof: int, title: str, decimals: int) -> Table:
    table = Table(
        title=title,
        caption="joint angles in rad; position error in m, orientation error in rad",
        box=box.SIMPLE_HEAD,
        padding=(0, 0),  # columns apart by the box's one-space divider
    )
    table.add_column("#", justify="right", no_wrap=True)
    for j in range(dof):
        table.add_column(f"q{j + 1}", justify="right", no_wrap=True)
    table.add_column("pos err", justify="right", no_wrap=True)
    table.add_column("rot err", justify="right", no_wrap=True)
    refined = found["refined"]
    for i, (q, pos, rot) in enumerate(zip(refined["q"], refined["position_error"], refined["orientation_error"]), 1):
        table.add_row(str(i), *(f"{v:+.{decimals}f}" for v in q), f"{pos:.0e}", f"{rot:.0e}")
    return table


def _width(table: Table) -> int:
    """Width of ``table`` drawn without a width limit."""
    wide = Console(width=10_000, file=io.StringIO())
    return Measurement.get(wide, wide.options, table).maximum


def to_json(found: dict, problem, algorithm, seconds: float) -> str:
    """Everything the table shows, at full precision, for scripts (``--output json``)."""
    return json.dumps(
        {
            "robot": problem.robot.name,
            "joints": problem.dim,
            "target": problem.target.homogeneous.tolist(),
            "algorithm": algorithm.name,
            "seconds": seconds,
            "raw_count": found["raw_count"],
            "refined_count": found["refined_count"],
            "continuum": found["continuum"],
            "solutions": [
                {"q": q, "position_error": p, "orientation_error": r}
                for q, p, r in zip(found["refined"]["q"], found["refined"]["position_error"], found["refined"]["orientation_error"])
            ],
        },
        indent=2,
    )


def to_csv(found: dict, dof: int) -> str:
    """One refined solution a row, full precision (``--output csv``)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow([*(f"q{j + 1}" for j in range(dof)), "position_error", "orientation_error"])
    refined = found["refined"]
    for q, pos, rot in zip(refined["q"], refined["position_error"], refined["orientation_error"]):
        writer.writerow([*(repr(float(v)) for v in q), repr(float(pos)), repr(float(rot))])
    return out.getvalue()


def _fail(console: Console, output: str, status: int, markup: str, text: str) -> int:
    """Report an error (``text`` plain, ``markup`` for the console) and return ``status``;
    ``--output json`` also prints it to stdout as ``{"error", "kind", "exit_status"}``."""
    console.print(markup, soft_wrap=True)
    if output == "json":
        print(json.dumps({"error": text, "kind": ERROR_KINDS[status], "exit_status": status}, indent=2))
    return status


def paper_route(overrides: list[str]) -> bool:
    """Whether the arguments ask for one of the paper's algorithms (the Hydra route)."""
    keys = [item.partition("=")[0].lstrip("+~") for item in overrides]
    return any(
        k in ("algorithm", "population", "iterations") or k.startswith(("algorithm.", "algorithm/", "problem/"))
        or (k.startswith("problem.") and not k.startswith("problem.robot."))
        for k in keys
    )


def run(overrides: list[str], console: Console, output: str = "table", poses: str | None = None,
        fixed: list[str] | None = None) -> int:
    """Solve (:func:`run_solve_ik`) or, for the paper's algorithms, compose, run, print;
    ``output`` json or csv prints the solutions to stdout alone (the messages then go to
    ``console``, stderr; with json an error is also a JSON object on stdout)."""
    if not paper_route(overrides):
        return run_solve_ik(overrides, console, output, poses, fixed)
    if poses is not None or fixed:
        return _fail(console, output, EXIT_BAD_INPUT, "[bold red]error:[/bold red] --poses and --fixed go with solve_ik "
                     "(without algorithm=...)", "--poses and --fixed go with solve_ik (without algorithm=...)")
    from rlns.catalogue import build
    from rlns.errors import ConfigError
    from rlns.optimize import minimize
    from rlns.problems.ik import ik_solutions
    from rlns.problems.ik.pose import UnreachablePose
    from rlns.problems.ik.solutions import pose_errors

    try:
        cfg = compose(overrides)
        algorithm, problem = build(cfg)
        start = time.perf_counter()
        budget = {key: cfg[key] for key in ("population", "iterations", "seed")}
        result = minimize(algorithm, problem, **budget)
    except UnreachablePose as err:
        return _fail(console, output, EXIT_UNREACHABLE, f"[bold red]error:[/bold red] {escape(str(err))}", str(err))
    except ConfigError as err:
        return _fail(console, output, EXIT_BAD_INPUT, f"[bold red]error:[/bold red] {escape(str(err))}", str(err))
    except Exception as err:  # Hydra's override and composition errors
        if type(err).__module__.split(".")[0] not in ("hydra", "omegaconf"):
            raise
        return _fail(console, output, EXIT_BAD_INPUT, f"[bold red]error:[/bold red] {escape(str(err))}", str(err))
    found = ik_solutions(problem, result.X)
    seconds = time.perf_counter() - start
    T = problem.target.homogeneous
    robot = problem.robot
    console.print(f"robot [bold]{robot.name}[/bold] ({problem.dim} joints), end frame {robot.spec['end_frame']}")
    console.print(f"target position {np.round(T[:3, 3], 6).tolist()} m, rotation {np.round(T[:3, :3], 6).tolist()}")
    console.print(
        f"{algorithm.name}: population {cfg['population']}, {cfg['iterations']} iterations, "
        f"{seconds:.1f} s; raw solutions {found['raw_count']}, refined {found['refined_count']}"
    )
    if not found["refined_count"]:
        pos, rot = pose_errors(problem, result.X)
        best = int(np.argmin(result.f))
        text = (
            f"the pose looks unreachable for {robot.name} (closest: position error {pos[best]:.3g} m, "
            f"orientation error {rot[best]:.3g} rad); if it is reachable, try more iterations"
        )
        return _fail(console, output, EXIT_UNREACHABLE, f"[bold red]no solution found:[/bold red] {escape(text)}", f"no solution found: {text}")
    if output == "json":
        print(to_json(found, problem, algorithm, seconds))
        return 0
    if output == "csv":
        print(to_csv(found, problem.dim), end="")
        return 0
    title = f"{found['refined_count']} distinct solutions (refined, pose error < {problem.params.refine_tol:g})"
    if found["continuum"]:
        title = f"redundant arm: the solutions form a continuum; {found['refined_count']} distinct samples of it"
    console.print(solutions_table(found, problem.dim, title, console.width))
    return 0


def run_solve_ik(overrides: list[str], console: Console, output: str, poses: str | None, fixed: list[str] | None) -> int:
    """The default route: :func:`rlns.solve_ik` on the pose(s), printed."""
    from rlns.errors import ConfigError
    from rlns.cli.ik_solve import csv_text, json_text, solve

    try:
        robot, targets, results, seconds = solve(overrides, poses, fixed)
    except ConfigError as err:
        return _fail(console, output, EXIT_BAD_INPUT, f"[bold red]error:[/bold red] {escape(str(err))}", str(err))
    unreachable = sum(r.status == "unreachable" for r in results)
    if poses is None and unreachable:  # one pose: an error, like the paper's route
        text = f"the pose is unreachable for {robot.name}: {results[0].message}"
        return _fail(console, output, EXIT_UNREACHABLE, f"[bold red]no solution:[/bold red] {escape(text)}", text)
    if output == "json":
        print(json_text(robot, targets, results, seconds))
    elif output == "csv":
        print(csv_text(results), end="")
    else:
        _print_solved(console, robot, targets, results, seconds)
    if unreachable and output != "table":
        console.print(f"[bold red]{unreachable} of {len(results)} poses unreachable[/bold red]")
    return EXIT_UNREACHABLE if unreachable else 0


def _print_solved(console: Console, robot, targets, results, seconds: float) -> None:
    console.print(f"robot [bold]{robot.name}[/bold] ({robot.dof} joints), end frame {robot.spec['end_frame']}; "
                  f"solve_ik: {len(results)} pose(s) in {1e3 * seconds:.1f} ms")
    for i, (T, r) in enumerate(zip(targets, results)):
        where = f"pose {i}: " if len(results) > 1 else ""
        console.print(f"{where}target position {np.round(T[:3, 3], 6).tolist()} m, rotation {np.round(T[:3, :3], 6).tolist()}")
        if r.fixed:
            console.print(f"locked: {', '.join(f'{k} = {v:g}' for k, v in r.fixed.items())}")
        if r.status == "unreachable":
            console.print(f"[bold red]unreachable:[/bold red] {escape(r.message)}")
            continue
        found = {"refined": {"q": r.q.tolist(), "position_error": r.fk_error[:, 0].tolist(),
                             "orientation_error": r.fk_error[:, 1].tolist()}}
        title = f"{r.message} (pose error <= 1e-10; {r.nstarts} starts)"
        console.print(solutions_table(found, robot.dof, title, console.width))
        if r.singular.any():
            rows = ", ".join(str(j + 1) for j in np.flatnonzero(r.singular))
            console.print(f"singular: row {rows} stands for a continuum of solutions (one sample of it)")


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="rlns-ik",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Every distinct inverse kinematics solution of one target pose.",
        epilog=EPILOG,
    )
    p.add_argument("overrides", nargs="*", metavar="key=value", help="overrides of conf/ik.yaml (see below)")
    p.add_argument("--output", choices=("table", "json", "csv"), default="table", help="table (default), or json / csv on stdout for scripts")
    p.add_argument("--poses", metavar="FILE", help="a batch: .npy or .csv rows of 16 numbers (4x4) or 6 (x,y,z,roll,pitch,yaw)")
    p.add_argument("--fixed", metavar="NAME=VALUE", action="append", help="lock a joint (name or 0-based index; repeatable)")
    return p


EPILOG = """\
examples:
  rlns-ik robot=ur5 pose="[0.4,0.1,0.3,0,3.14159,0]"
  rlns-ik robot=panda --fixed panda_joint7=0.3 pose_seed=2 --output json
  rlns-ik robot=ur5 --poses poses.csv --output csv
  rlns-ik pose="[[1,0,0,0.5],[0,1,0,0.1],[0,0,1,0.2],[0,0,0,1]]" algorithm=pso

robots: puma560 (paper Table 10), ur5, panda (7 joints: lock one with --fixed), or
robot=urdf urdf=PATH end_frame=FRAME (any serial chain of revolute joints).

keys (rlns.solve_ik, the default): robot=NAME, pose=[x,y,z,roll,pitch,yaw] or a
4x4 (none: a random reachable pose from pose_seed=N), seed=N, end_frame=F,
urdf=PATH, joint_range=pi|model, a2=M (puma560).
--poses FILE: .npy or .csv, rows of 16 numbers (a 4x4 row by row) or 6
(x,y,z,roll,pitch,yaw); a csv may have one header line.
output: table, json (one object a pose), csv (one solution a row).

the paper's algorithms: algorithm=<name> (rlns-run --help lists them) with
population=1000, iterations=300, seed=0 and any problem.* / algorithm.* key
(conf/problem/puma560_ik.yaml): the final population is counted and refined.

exit status: 0 solutions printed; 1 unreachable pose; 2 bad input; 128 + N stopped by
signal N (130 Ctrl-C, 143 SIGTERM, 129 SIGHUP)."""


def main(argv: list[str] | None = None) -> None:
    args = parser().parse_intermixed_args(list(sys.argv[1:] if argv is None else argv))
    console = Console() if args.output == "table" else Console(stderr=True)
    from rlns.run.interrupts import exit_status, interrupted, stopping_on_signals

    try:
        with stopping_on_signals():  # SIGTERM, SIGHUP: as Ctrl-C
            status = run(args.overrides, console, args.output, args.poses, args.fixed)
    except KeyboardInterrupt as err:  # one search, nothing written: nothing to resume
        print(f"{interrupted(err)}: no solution printed; rerun the same command to search again", file=sys.stderr)
        status = exit_status(err)
    sys.exit(status)


if __name__ == "__main__":
    main()
