"""``make reproduce-tables``: run the experiments behind the paper's Tables 5-9 and 11
(:mod:`runners.reproduce_runs`: the runs ``rlns-run -m`` would make, in one process pool;
resumably: a killed reproduction continues where it stopped), then write ``table5.md`` ...
``table11.md`` and CSVs with our value, the paper's value and the difference, and the
figures. Scales and cost: docs/reproduce-tables.md.

    python -m runners.reproduce --scale paper    # population 1000, 500 iterations (300 IK), 30 seeds
    python -m runners.reproduce --scale quick    # minutes: 4 seeds, population 200, 100 iterations

The runs go to the dataset folder ``results/<scale>/``. Paper scale writes
``results/tables/`` and ``results/figures/``; another scale ``results/<scale>_tables/`` and
``results/<scale>_figures/`` (beside the dataset, never inside it). Each experiment is a
config under ``conf/experiment/``; the cells of each table are listed in
:mod:`runners.paper`.

Provenance: every row records the git commit of the code that ran it. A reproduction
refuses to start runs from a tree with uncommitted changes to tracked files (its rows
would name ``<commit>-dirty``, a state nobody can check out) unless ``--allow-dirty``.
"""

from __future__ import annotations

import argparse
import hashlib
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
from rich.console import Console
from rich.markup import escape

from rlns.report.analysis import cell_criteria, instance_conflicts, instance_identity, instance_label, load_runs
from rlns.run.campaign import Usage
from rlns.errors import ConfigError
from rlns.run.experiment import provenance
from rlns.run.platform import exec_portable, portable_requested
from rlns.report.platform import COLUMNS as PLATFORM_COLUMNS
from rlns.run.exit_codes import EXIT_INTERRUPTED
from rlns.report.platform import describe_platforms, platform_mixes
from rlns.cli.analyze import write_atomic
from runners.figures import make_figures
from runners import reproduce_runs
from runners.paper import IK_COLUMNS, SCALES, TABLES, TableSpec, cell_hash, scale_overrides

ROOT = Path(__file__).resolve().parents[1]
PAPER = Path(__file__).resolve().parent / "reference" / "paper_tables.csv"


def run_experiment(experiment: str, scale: str, workers: int, console: Console) -> Usage:
    console.rule(f"[bold]{experiment}[/bold]  scale {scale}: {' '.join(scale_overrides(scale, experiment)[1:])}")
    return reproduce_runs.run_experiment(experiment, scale, workers, console, ROOT)


def paper_values() -> pd.DataFrame:
    return pd.read_csv(PAPER)


def build_cec_table(spec: TableSpec, runs: pd.DataFrame, scale: str, paper: pd.DataFrame) -> tuple[pd.DataFrame, dict, pd.DataFrame]:
    rows, budget, used = [], {}, []
    for problem in spec.problems:
        function = "F" + problem.rsplit("f", 1)[1]
        for label, overrides in spec.columns.items():
            h, budget = cell_hash(spec.experiment, scale, [f"problem={problem}", *overrides])
            g = runs[(runs.problem == problem) & (runs.cfg_hash == h)]
            used.append(g)
            ours = cell_criteria(g) if len(g) else {}
            for criterion in spec.criteria:
                ref = paper[(paper.table == spec.number) & (paper.function == function) & (paper.criterion == criterion) & (paper.column == label)]
                p = float(ref.value.iloc[0]) if len(ref) else np.nan
                o = ours.get(criterion, np.nan)
                rows.append({"function": function, "criterion": criterion, "column": label, "runs": len(g), "ours": o, "paper": p, "diff": o - p})
    return pd.DataFrame(rows), budget, pd.concat(used)


def build_ik_table(runs: pd.DataFrame, scale: str, paper: pd.DataFrame) -> tuple[pd.DataFrame, dict, pd.DataFrame]:
    rows, budget, used = [], {}, []
    stats = {"Ave": np.mean, "Std": lambda a: np.std(a, ddof=1) if len(a) > 1 else np.nan, "Median": np.median, "Worst": np.min, "Best": np.max}
    for label, algorithm in IK_COLUMNS.items():
        hashes = []
        for pose in range(SCALES[scale]["poses"]):
            h, budget = cell_hash("table11", scale, [f"algorithm={algorithm}", f"problem.pose_seed={pose}"])
            hashes.append(h)
        g = runs[runs.cfg_hash.isin(hashes)]
        used.append(g)
        for criterion, fn in stats.items():
            ref = paper[(paper.table == 11) & (paper.criterion == criterion) & (paper.column == label)]
            p = float(ref.value.iloc[0]) if len(ref) else np.nan
            for count in ("raw", "refined"):
                values = g[f"ik_{count}_count"].to_numpy(float)
                o = float(fn(values)) if len(values) else np.nan
                rows.append({"function": "PUMA560-IK", "criterion": criterion, "column": f"{label} ({count})", "runs": len(g), "ours": o, "paper": p, "diff": o - p})
    budget["poses"] = SCALES[scale]["poses"]
    return pd.DataFrame(rows), budget, pd.concat(used)


def markdown(table: pd.DataFrame, title: str, header: list[str]) -> str:
    cells = table.assign(text=[
        "" if np.isnan(o) else f"{o:.4f} ({'-' if np.isnan(p) else f'{p:.4f}'}; {'-' if np.isnan(d) else f'{d:+.4f}'})"
        for o, p, d in zip(table.ours, table.paper, table["diff"])
    ])
    wide = cells.pivot_table(index=["function", "criterion"], columns="column", values="text", aggfunc="first", sort=False)
    wide = wide[list(dict.fromkeys(cells.column))]
    lines = [f"# {title}", "", *[f"- {h}" for h in header], "", "Each cell: ours (paper; ours - paper).", ""]
    lines.append("| Function | Criteria | " + " | ".join(wide.columns) + " |")
    lines.append("|---|---|" + "---|" * len(wide.columns))
    last = None
    for (function, criterion), row in wide.iterrows():
        lines.append(f"| {'' if function == last else function} | {criterion} | " + " | ".join(str(v) if isinstance(v, str) else "" for v in row) + " |")
        last = function
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="reproduce-tables", description=__doc__.split("\n\n")[0])
    parser.add_argument("--scale", choices=sorted(SCALES), default="paper")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--skip-runs", action="store_true", help="only rebuild tables and figures from existing results")
    parser.add_argument("--tables", default="5,6,7,8,9,11", help="comma-separated table numbers")
    parser.add_argument(
        "--allow-dirty", action="store_true", help="run from a tree with uncommitted changes (rows name <commit>-dirty)"
    )
    args = parser.parse_args(argv)
    if not args.skip_runs and portable_requested([]):  # RLNS_PORTABLE=1: restarted with the pins, as rlns-run is
        exec_portable(["-m", "runners.reproduce", *(sys.argv[1:] if argv is None else argv)])
    console = Console()
    commit = provenance()["git_commit"]
    if not args.skip_runs and commit.endswith("-dirty") and not args.allow_dirty:
        console.print(
            f"[bold red]error:[/bold red] the working tree has uncommitted changes ({commit}); commit them "
            "so that every row names a commit that can be checked out, or pass --allow-dirty"
        )
        return 2
    wanted = {int(t) for t in args.tables.split(",")}
    experiments = list(dict.fromkeys([s.experiment for s in TABLES if s.number in wanted] + (["table11"] if 11 in wanted else [])))
    walls = {}
    t_start = time.perf_counter()
    if not args.skip_runs:
        try:
            for experiment in experiments:
                walls[experiment] = run_experiment(experiment, args.scale, args.workers, console)
        except KeyboardInterrupt:  # the workers are stopped by then; finished runs are in their files
            console.print("interrupted: every finished run is saved; rerun the same command to resume")
            return EXIT_INTERRUPTED
        except ConfigError as err:  # runner.portable without the pins: before any run
            console.print("[bold red]error:[/bold red]", escape(str(err)), soft_wrap=True)
            return 2
    total = time.perf_counter() - t_start
    results = ROOT / "results" / args.scale
    out = ROOT / "results" / ("tables" if args.scale == "paper" else f"{args.scale}_tables")
    out.mkdir(parents=True, exist_ok=True)
    columns = ["experiment", "problem", "algorithm", "cfg_hash", "seed", "n_global", "found", "runtime_s", "evaluations", "instance", "git_commit", *PLATFORM_COLUMNS]
    runs, bad = load_runs(results, columns + (["ik_raw_count", "ik_refined_count"] if 11 in wanted else []))
    for err in bad:
        console.print(f"[red]invalid run file, not counted:[/red] {err}")
    paper = paper_values()
    refused = []
    for spec in [s for s in TABLES if s.number in wanted] + (["ik"] if 11 in wanted else []):
        if spec == "ik":
            number, (table, budget, used) = 11, build_ik_table(runs, args.scale, paper)
            title = "Table 11: PUMA560 inverse-kinematics solutions found per pose"
        else:
            number, (table, budget, used) = spec.number, build_cec_table(spec, runs, args.scale, paper)
            title = f"Table {number}: {', '.join(spec.columns)} on {spec.problems[0]}-{spec.problems[-1]}"
        conflicts = instance_conflicts(used, results)
        for message in conflicts:  # never pool rows of different data instances
            console.print(f"[red]table {number} not written: rows of different data instances in one cell:[/red] {escape(message)}")
        if conflicts:
            refused.append(number)
            continue
        identities = sorted(set(used.instance.map(instance_identity)))
        digest = hashlib.sha256("\n".join(identities).encode()).hexdigest()[:12]
        header = [
            f"scale {args.scale}: " + ", ".join(f"{k} {v}" for k, v in budget.items()),
            f"instance: {', '.join(sorted({instance_label(i) for i in identities})) or 'none'} (digest of their identities {digest})",
            f"commits: {', '.join(sorted(used.git_commit.unique())) or 'none'}",
            describe_platforms(used),
            *platform_mixes(used, ["experiment", "problem", "algorithm", "cfg_hash"]),
            f"runs counted: {int(table.groupby(['function', 'column']).runs.first().sum())}",
        ]
        if table.column.str.startswith("CNMM").any():
            header.append("CNMM is a reconstruction (docs/algorithms/cnmm.md): the original paper was not available to port from")
        write_atomic(out / f"table{number}.md", markdown(table, title, header))
        write_atomic(out / f"table{number}.csv", table.to_csv(index=False))
        console.print(f"wrote {out / f'table{number}.md'}")
    make_figures(results, ROOT / "results" / ("figures" if args.scale == "paper" else f"{args.scale}_figures"), args.scale, console)
    if walls:
        console.print(
            f"[bold]runs: wall {total / 60:.1f} min, CPU {sum(u.cpu for u in walls.values()) / 60:.1f} min[/bold]: "
            + ", ".join(f"{k} {u.wall:.0f} s wall / {u.cpu:.0f} s CPU" for k, u in walls.items()),
            soft_wrap=True,
        )
    slow = runs.groupby(["problem", "algorithm", "cfg_hash"]).runtime_s.sum().sort_values(ascending=False).head(5) if len(runs) else []
    for (problem, algorithm, _), seconds in getattr(slow, "items", lambda: [])():
        console.print(f"slowest cell: {algorithm} on {problem}: {seconds:.0f} s of run time")
    return 1 if bad or refused else 0


if __name__ == "__main__":
    sys.exit(main())
