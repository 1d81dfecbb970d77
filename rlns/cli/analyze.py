"""``rlns-analyze RESULTS_FOLDER``: the table of SuccessRate, PeakRatio, ANOF and mean run
time per problem and algorithm (layout of the paper's Tables 5-6), printed and written
beside the folder as ``<folder>.summary.md`` and ``<folder>.summary.csv`` (atomically; not
inside it, which stays a plain parquet dataset).

Columns are named by algorithm and, for variants, the parameters that differ
(``EO-RLNS t_q2=0.2``); over a folder of several experiments, by experiment too. Every
table states the data instance of its rows. Invalid files (truncated, foreign) are listed
by path and never counted, and a cell whose rows come from different data instances is
reported apart per instance, naming its files: the exit status is then 1. Every table states
the platforms of its rows (rlns.run.platform), and a cell pooling rows of several is named.
A cell pooling rows of several versions of its algorithm's code (rlns's own algorithms
across commits) is named in a note, with each version's seeds; CEC 2013 rows get PR and SR
at all five accuracy levels.

Beside the tables, figures (rlns.report.figures; ``--no-figures`` skips them): the peak
ratio per problem and accuracy level, one bar per algorithm, and the convergence (best
value and optima found against evaluations, median and quartiles over seeds), each as
``<folder>.peak_ratio.png``/``.svg`` and ``<folder>.convergence.png``/``.svg``; where the
folder holds rows of the paper's Tables 5-6 cells (its hybrids and rivals on CEC 2015), the
paper's figure kinds too (rlns.report.paper_figures: ``<folder>.fig4_convergence``,
``.fig5_boxplots``, ``.fig6_boxplots``, ``.fig7_snapshots``, each PNG and SVG).

``--export ioh`` also writes the runs in the IOHprofiler format under ``<folder>.ioh/``
(rlns.report.ioh), for IOHanalyzer.

``rlns-analyze compact RESULTS_FOLDER`` merges the per-run files of each problem into one
``compacted.parquet`` per problem folder, without losing a row (reruns and analysis read
both kinds of file).
"""

from __future__ import annotations

import argparse
import sys
from contextlib import ExitStack
from pathlib import Path

from rich.console import Console
from rich.markup import escape


def summary_paths(folder: Path) -> tuple[Path, Path]:
    """``<folder>.summary.md`` and ``.csv``, beside the folder."""
    folder = folder.resolve()
    return folder.with_name(f"{folder.name}.summary.md"), folder.with_name(f"{folder.name}.summary.csv")


def compact(argv: list[str]) -> int:
    from rlns.run.experiment import CellLock, ExperimentLocked
    from rlns.run.results import ResultFileError, compact_problem

    parser = argparse.ArgumentParser(prog="rlns-analyze compact", description="merge per-run files, one file per problem")
    parser.add_argument("folder", type=Path, help="an experiment folder, e.g. results/default")
    args = parser.parse_args(argv)
    console = Console(stderr=True)
    problems = sorted(p for p in args.folder.glob("problem=*") if p.is_dir())
    if not problems:
        console.print("[bold red]error:[/bold red]", escape(f"{args.folder}: no problem=* folders"), soft_wrap=True)
        return 2
    for problem in problems:
        try:
            with ExitStack() as locks:  # no runner may write this problem's cells meanwhile
                for cell in sorted(problem.glob("algorithm=*/cfg=*")):
                    locks.enter_context(CellLock(cell))
                merged, rows = compact_problem(problem)
        except (ResultFileError, ExperimentLocked) as err:
            console.print("[bold red]error:[/bold red]", escape(str(err)), soft_wrap=True)
            return 1
        console.print(f"{problem}: merged {merged} run files; {rows} runs in {problem.name}/compacted.parquet")
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["compact"]:
        return compact(argv[1:])
    parser = argparse.ArgumentParser(prog="rlns-analyze", description=__doc__.split("\n\n")[0],
                                     epilog="rlns-analyze compact RESULTS_FOLDER: merge the per-run files of each problem "
                                     "into one compacted.parquet per problem folder, without losing a row "
                                     "(rlns-analyze compact --help)")  # fmt: skip
    parser.add_argument("folder", type=Path, help="an experiment folder, e.g. results/default")
    parser.add_argument("--no-write", action="store_true", help="print only; do not write summary files or figures")
    parser.add_argument("--no-figures", action="store_true", help="write the tables only, no figures")
    parser.add_argument("--export", choices=["ioh"], help="also write the runs for IOHanalyzer (IOHprofiler format) in <folder>.ioh/")
    args = parser.parse_args(argv)
    # imported once the arguments are read, so that --help and a usage error answer at once (no pandas, pyarrow)
    from rlns.report.analysis import CELL, code_versions, describe_instances, instance_conflicts, load_runs, paper_layout, summarize_cells
    from rlns.report.platform import describe_platforms, platform_mixes
    from rlns.report.tables import frame_table, to_markdown
    from rlns.run.results import write_atomic

    console, err = Console(), Console(stderr=True)
    if not args.folder.is_dir():
        err.print("[bold red]error:[/bold red]", escape(f"{args.folder}: no such results folder"), soft_wrap=True)
        return 2
    runs, bad = load_runs(args.folder)
    for problem in bad:
        err.print("[bold red]invalid run file, not counted:[/bold red]", escape(str(problem)), soft_wrap=True)
    if runs.empty:
        err.print("[bold red]error:[/bold red]", escape(f"{args.folder}: no valid run files"), soft_wrap=True)
        return 1 if bad else 2
    conflicts = instance_conflicts(runs, args.folder)
    for message in conflicts:
        err.print("[bold red]rows of different data instances in one cell:[/bold red]", escape(message), soft_wrap=True)
    for message in platform_mixes(runs, CELL):  # pooled, but said (docs/reproducibility.md)
        err.print("[bold yellow]note:[/bold yellow]", escape(message), soft_wrap=True)
    for line in code_versions(runs):  # pooled, as the rule of rlns.run.code_identity says: named
        err.print("[bold yellow]note:[/bold yellow]", escape(line), soft_wrap=True)
    summary = summarize_cells(runs)
    table = paper_layout(summary)
    header = (
        f"Results of {args.folder} ({len(runs)} runs; population "
        f"{', '.join(map(str, sorted(summary.population.unique())))}, iterations "
        f"{', '.join(map(str, sorted(summary.iterations.unique())))}; commits {'; '.join(sorted(set(runs.git_commit)))})"
    )
    instances = f"instance: {describe_instances(summary)}\n\n{describe_platforms(runs)}"
    console.print(frame_table(table, header))
    console.print(instances, soft_wrap=True)
    if not args.no_write:
        md, csv = summary_paths(args.folder)
        write_atomic(md, to_markdown(table, f"# {header}\n\n{instances}"))
        write_atomic(csv, summary.to_csv(index=False))
        console.print(f"wrote {md} and {csv}")
        if not args.no_figures:
            for path in _figures(args.folder, summary):
                console.print(f"wrote {path}", soft_wrap=True, highlight=False)
    if args.export == "ioh":
        out, written, left_out = _export_ioh(args.folder, summary)
        console.print(f"wrote {len(written)} IOHprofiler files under {out}", soft_wrap=True, highlight=False)
        if left_out:
            err.print("[bold yellow]note:[/bold yellow]", f"{left_out} runs without a history or a finite final value left out of the export")
    return 1 if bad or conflicts else 0


def _figures(folder: Path, summary) -> list[Path]:
    """Draw the figures of ``folder``'s runs beside it, each row under its table label."""
    from rlns.report.analysis import CELL, LEVELS, load_runs
    from rlns.report.figures import figure_files
    from rlns.report.paper_figures import paper_figure_files
    from rlns.run.results import write_atomic

    columns = [*CELL, "seed", "n_global", "found", "evaluations", *(f"cec2013_found_{lv}" for lv in LEVELS), "history_best", "history_found",
               "config", "population"]  # fmt: skip
    runs, _ = load_runs(folder, columns)
    stem = folder.resolve()
    written = []
    files = {**figure_files(runs, _row_labels(runs, summary), stem.name), **paper_figure_files(runs, stem.name)}
    for name, content in files.items():
        write_atomic(stem.with_name(name), content)
        written.append(stem.with_name(name))
    return written


def _row_labels(runs, summary):
    """Each row's table label (the summary's, by cell)."""
    import pandas as pd

    from rlns.report.analysis import CELL

    labels = summary.set_index(CELL)["label"]
    labels = labels[~labels.index.duplicated()]
    return pd.Series(runs.set_index(CELL).index.map(labels.to_dict()), index=runs.index)


def _export_ioh(folder: Path, summary) -> tuple[Path, list[Path], int]:
    """The runs of ``folder`` in the IOHprofiler format under ``<folder>.ioh/``."""
    from rlns.report.analysis import CELL, load_runs
    from rlns.report.ioh import COLUMNS, export_ioh

    runs, _ = load_runs(folder, list(dict.fromkeys([*CELL, *COLUMNS])))
    out = folder.resolve().with_name(f"{folder.resolve().name}.ioh")
    written, left_out = export_ioh(runs, _row_labels(runs, summary), out)
    return out, written, left_out


if __name__ == "__main__":
    sys.exit(main())
