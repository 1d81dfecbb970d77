"""The league's table (``rlns-league``'s work once its arguments are parsed, by
:mod:`rlns.league.args`; its usage is there): the entries' cells beside the published and
rlns's shipped runs, ranked, written as Markdown, CSV and a figure (docs/cec2013.md).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from rich.console import Console

from rlns.league import data
from rlns.league.data import LEVELS, LeagueInputError, cells_from_runs, published_cells
from rlns.league.args import SCALES, parse
from rlns.league.fairness import OTHER_BUDGET, mark_off_budget
from rlns.report.platform import describe_platforms, platform_mixes, platform_table
from rlns.run.interrupts import exit_status, interrupted, stopping_on_signals
from rlns.run.platform import exec_portable, portable_requested
from rlns.run.results import write_atomic
from rlns.problems.cec2013 import FUNCTIONS

KIND_LABEL = {"yours": "**yours**", "rlns": "**rlns**", "published": "published"}


def experiment_name(scale: str) -> str:
    return "cec2013" if scale == "paper" else f"cec2013_{scale}"


def overrides(scale: str, seeds: int | None) -> list[str]:
    return [f"experiment_name={experiment_name(scale)}", *SCALES[scale], *([f"seeds={seeds}"] if seeds else [])]


def validated_cells(algorithms: list[str], extra: list[str]) -> dict[tuple[str, str], object]:
    """(problem name, algorithm) -> the validated config (rlns.config.validation.validate) of that cell,
    composed as ``rlns-run -m +experiment=cec2013 algorithm=<a> <extra>`` composes its job;
    every cell before any run starts, so that a bad one stops the league at once."""
    from hydra import compose, initialize_config_dir

    from rlns.config.validation import validate
    from rlns.conf import CONF_DIR

    out = {}
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        for algorithm in algorithms:
            for k in FUNCTIONS:
                v = validate(compose("config", overrides=["+experiment=cec2013", f"algorithm={algorithm}", f"problem.function={k}", *extra]))
                out[(v.problem.name, v.algorithm.name)] = v
    return out


def run_league(cells: dict[tuple[str, str], object], hashes: dict[tuple[str, str], str], workers: int, console: Console) -> dict[str, float]:
    """Every pending run of ``cells`` (validated_cells) as one campaign (rlns.run.campaign: one
    pool, no wait between cells) in the working directory (its runs go to
    ``results/<experiment_name>/`` there); the CPU seconds of the runs made, by algorithm
    (only those with runs made)."""
    from rlns.run.campaign import run_cells
    from rlns.errors import ConfigError
    from rlns.run.experiment import ExperimentLocked
    from rlns.run.results import ResultFileError

    console.rule(f"[bold]league[/bold]  {len(cells)} cells on {workers} worker{'s' if workers > 1 else ''}")
    try:
        usage = run_cells("league", iter(cells.values()), workers, console, Path.cwd())
    except ConfigError as err:
        raise LeagueInputError(str(err), status=2) from None
    except (ExperimentLocked, ResultFileError) as err:  # as rlns-run: another process writes a cell, or a bad file
        raise LeagueInputError(str(err), status=3) from None
    cpu: dict[str, float] = {}
    for (_, algorithm), digest in hashes.items():
        if digest in usage.cell_cpu:
            cpu[algorithm] = cpu.get(algorithm, 0.0) + usage.cell_cpu[digest]
    return cpu


def ranking(cells: pd.DataFrame, means: pd.DataFrame, functions=FUNCTIONS) -> pd.DataFrame:
    """Every entry by mean PR over its cells of ``functions`` x 5 levels (or its published
    mean, when ``functions`` are all 20), best first, ranked with ties sharing the better
    rank (``method="min"``: 1, 2, 2, 4). An entry missing some of ``functions`` gets no
    rank and is listed after the ranked ones, its ``missing`` functions named.
    ``mean_PR_se``: the standard error of the mean PR, the functions' run standard errors
    combined as independent (``sqrt(sum se_f**2) / functions``; NaN without runs)."""
    functions = list(functions)
    cells = cells[cells["function"].isin(functions)]
    table = cells.groupby(["entry", "kind", "source"], as_index=False, sort=False).agg(
        mean_PR=("PR", "mean"), functions=("function", "nunique"), runs_min=("runs", "min"), runs_max=("runs", "max")
    )
    se = cells.groupby(["entry", "function"], sort=False)["run_se"].first()  # one per function
    combined = (se.astype(float) ** 2).groupby(level="entry").agg(lambda v: np.sqrt(v.sum(skipna=False)) / len(v))
    table["mean_PR_se"] = table["entry"].map(combined)
    have = cells.groupby("entry")["function"].unique()
    table["missing"] = [span(set(functions) - set(have[e])) for e in table["entry"]]
    if len(functions) == len(FUNCTIONS) and len(means):
        table = pd.concat([table, means.assign(functions=len(functions), runs_min=50, runs_max=50, missing="")], ignore_index=True)
    complete = table["missing"] == ""
    table["order"] = np.where(complete, 0, 1)
    table = table.sort_values(["order", "mean_PR"], ascending=[True, False], kind="stable").drop(columns="order")
    rank = table["mean_PR"].where(table["missing"] == "").rank(ascending=False, method="min")
    table.insert(0, "rank", rank.astype("Int64"))
    return table.reset_index(drop=True)


def span(functions) -> str:
    """``F1-F3, F6, F8-F20``: the functions as runs of consecutive numbers."""
    parts, ks = [], sorted(functions)
    for i, k in enumerate(ks):
        if i and k == ks[i - 1] + 1:
            parts[-1][1] = k
        else:
            parts.append([k, k])
    return ", ".join(f"F{a}" if a == b else f"F{a}-F{b}" for a, b in parts)


def markdown(cells: pd.DataFrame, league: pd.DataFrame, title: str, common: tuple[list[int], pd.DataFrame] | None = None,
             tests: pd.DataFrame | None = None, notes: list[str] = (), platforms: list[str] = ()) -> str:  # fmt: skip
    """The tables: the ranking, the ranking on the common functions (``common``: those
    functions and their ranking, when an input entry lacks some), the run-by-run tests,
    the platforms of the entries with runs (``platforms``: rlns.report.platform.
    platform_table), then PR (SR) per function and level of each entry that is not published."""
    lines = [f"# {title}", "", *(f"{n}  " for n in notes), "",
             "## Ranking by mean peak ratio over the 20 functions x 5 accuracy levels", "",
             "s.e.: standard error over runs (entries with per-run data; the published matrices give means only). "
             "An entry lacking functions is listed unranked, its missing functions named.", ""]  # fmt: skip
    lines += _ranking_lines(league)
    lines += _settings_lines({e.removesuffix(OTHER_BUDGET) for e in league.loc[league["kind"] == "rlns", "entry"]})
    if common is not None:
        functions, table = common
        lines += ["", f"## Ranking on the common functions ({span(functions)}, x 5 levels)", "",
                  "Every entry with per-cell values, on the functions every entry of the input has "
                  "(the GECCO 2016-19 entries publish a mean over all 20 only and are left out).", ""]  # fmt: skip
        lines += _ranking_lines(table)
    if tests is not None:
        lines += _test_lines(tests, league)
    if platforms:
        lines += ["", "## Platforms of the runs", "",
                  "The machine code a run's libraries chose decides its last bits (docs/reproducibility.md): rows of "
                  "one platform digest are bit-reproducible there. unrecorded: rows written, or exported, before the "
                  "platform was kept (the shipped table of rlns's league).", "", *platforms]  # fmt: skip
    for entry, g in cells[cells["kind"] != "published"].groupby("entry", sort=False):
        runs = sorted(set(g["runs"].astype(int)))
        lines += ["", f"## {entry}: PR (SR) per function and accuracy level, {'/'.join(map(str, runs))} runs", "",
                  "s.e.: standard error over runs of a run's peak ratio averaged over the five levels.", "",
                  "| F | " + " | ".join(LEVELS) + " | runs | s.e. | mean evaluations |", "|---" * (len(LEVELS) + 4) + "|"]  # fmt: skip
        for k, gk in g.groupby("function"):
            cell = {r.accuracy: f"{r.PR:.3f} ({r.SR:.2f})" for r in gk.itertuples()}
            first = gk.iloc[0]
            evaluations = first.get("evaluations", np.nan)
            lines.append(f"| F{k} | " + " | ".join(cell.get(label, "") for label in LEVELS)
                         + f" | {int(first['runs'])} | {_se(first['run_se'])} | {'' if pd.isna(evaluations) else f'{evaluations:.0f}'} |")  # fmt: skip
    return "\n".join(lines) + "\n"


def _settings_lines(entries: set[str]) -> list[str]:
    """The settings of rlns's entries in the table and where each comes from
    (conf/league_settings.yaml, rlns.league.settings; evidence: docs/league_settings.md)."""
    from rlns.league.settings import load

    settings = load()
    settings = settings[settings["entry"].isin(entries)]
    if settings.empty:
        return []
    lines = ["", "## Settings of rlns's entries", "",
             "population: `suite_rule` = max(min, MaxFEs // 400); a number = the entry's own; `self_sized` = the "
             "method's own rules. basis: published (its authors' settings), documented_rule, protocol (the RLNS "
             "paper's, kept on purpose). Evidence per entry: docs/league_settings.md.", "",
             "| entry | population | basis | parameters | settings source |", "|---|---|---|---|---|"]  # fmt: skip
    for r in settings.itertuples():
        lines.append(f"| {r.entry} | {r.population} | {r.basis} | {r.parameters} | {r.settings_source} |")
    return lines


def _ranking_lines(table: pd.DataFrame) -> list[str]:
    lines = ["| rank | entry | kind | mean PR | s.e. | runs per function | missing | source |", "|---|---|---|---|---|---|---|---|"]
    for r in table.itertuples():
        runs = f"{r.runs_min}" if r.runs_min == r.runs_max else f"{r.runs_min}-{r.runs_max}"
        rank = "" if pd.isna(r.rank) else str(r.rank)
        lines.append(f"| {rank} | {r.entry} | {KIND_LABEL[r.kind]} | {r.mean_PR:.3f} | {_se(r.mean_PR_se)} | {runs} "
                     f"| {r.missing} | {r.source} |")  # fmt: skip
    return lines


def _test_lines(tests: pd.DataFrame, league: pd.DataFrame) -> list[str]:
    from rlns.league.stats import ALPHA, counts

    reference = tests.attrs["reference"]
    tested = set(tests["entry"]) | {reference}
    untested = [e for e in league["entry"] if e not in tested]
    lines = ["", f"## Run-by-run tests against {reference}", "",
             "Per function, the Wilcoxon rank-sum test (two-sided, scipy.stats.mannwhitneyu) of the runs' peak ratios "
             f"(each averaged over the five levels), Holm-corrected over the table's {len(tests)} comparisons, "
             f"significant at {ALPHA}. `+`: {reference} significantly better, `-`: significantly worse, `=`: no "
             "significant difference, blank: a function either lacks. p-values: cec2013_tests.csv.", "",
             "| entry | + | = | - | " + " | ".join(f"F{k}" for k in FUNCTIONS) + " |", "|---" * (len(FUNCTIONS) + 4) + "|"]  # fmt: skip
    outcome = tests.set_index(["entry", "function"])["outcome"]
    for r in counts(tests).itertuples():
        marks = [outcome.get((r.entry, k), "") for k in FUNCTIONS]
        lines.append(f"| {r.entry} | {r.plus} | {r.equal} | {r.minus} | " + " | ".join(marks) + " |")
    lines += ["", "Not tested (means only, no per-run data): " + (", ".join(untested) or "none") + "."]
    return lines


def _se(value: float) -> str:
    return "" if pd.isna(value) else f"{value:.3f}"


def build(runs: pd.DataFrame, cells: pd.DataFrame, means: pd.DataFrame, reference: str | None, title: str,
          notes: list[str], figure: bool, platforms: list[str] = ()) -> tuple[dict[str, bytes], list[str]]:  # fmt: skip
    """Every output file's bytes (the tables, the tests of ``runs`` against ``reference``,
    the figure) and the ranking's lines for the terminal (rlns.league.fairness)."""
    from rlns.league.fairness import terminal_lines
    from rlns.league.figure import heatmap_png
    from rlns.league.stats import compare, counts

    league = ranking(cells, means)
    inputs = cells[cells["kind"] == "yours"]
    shared = set(FUNCTIONS).intersection(*(set(g["function"]) for _, g in inputs.groupby("entry")))
    common = None
    if len(inputs) and len(shared) < len(FUNCTIONS):
        if not shared:
            raise LeagueInputError("the input entries have no function in common: run them on at least one same function")
        common = (sorted(shared), ranking(cells, means.iloc[:0], sorted(shared)))
    tests = compare(runs, reference) if reference else None
    text = markdown(cells, league, title, common, tests, notes, platforms)
    mean_rows = league.assign(function="mean", accuracy="all", PR=league["mean_PR"])[["entry", "kind", "function", "accuracy", "PR", "source"]]
    out = {"cec2013.md": text.encode(),
           "cec2013.csv": pd.concat([cells, mean_rows], ignore_index=True).to_csv(index=False).encode()}  # fmt: skip
    if tests is not None:
        out["cec2013_tests.csv"] = tests.to_csv(index=False).encode()
    if figure:
        out["cec2013.png"] = heatmap_png(cells, league.set_index("entry")["rank"], title)
    tallies = counts(tests) if tests is not None and len(tests) else None
    return out, terminal_lines(league, tests, tallies, set(cells.loc[cells["kind"] == "yours", "entry"]))


def _competition() -> Path:
    from rlns.problems.cec2013_data import data_folder

    return data_folder(None).parent / "competition"


def published(notes: list[str]) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """(per-cell rows, GECCO means, per-run rows) of the published entrants, read from the
    competition/ folder beside the CEC 2013 data; without the data configured, none (the
    league ranks the runs it has: their counts are in the rows) and a line in ``notes``."""
    from rlns.errors import ConfigError, DataError

    try:
        folder = _competition()
    except ConfigError:
        notes.append("published entrants left out: no CEC 2013 data configured (RLNS_CEC2013_DATA unset), and their "
                     "results are read from competition/ beside it; the runs are ranked from the counts in their rows")  # fmt: skip
        none = pd.DataFrame(columns=data.CELL_COLUMNS)
        return none, pd.DataFrame(columns=["entry", "kind", "mean_PR", "source"]), pd.DataFrame(columns=data.RUN_COLUMNS)
    try:
        return (*published_cells(folder), data.published_runs(folder))
    except DataError as err:
        raise LeagueInputError(str(err), status=2) from None


def _reference(name: str, runs: pd.DataFrame) -> str:
    """The entry ``--reference`` names: as given, or as marked (``name (other budget)``)."""
    with_runs = list(dict.fromkeys(runs["entry"]))
    for candidate in (name, name + OTHER_BUDGET):
        if candidate in with_runs:
            return candidate
    raise LeagueInputError(f"--reference: {name!r} has no per-run data; allowed: {', '.join(with_runs)}", status=2)


def inputs_and_shipped(folders: list[Path], versions: str = "latest", notes: list[str] | None = None) -> pd.DataFrame:
    """The per-run frame of the folders' entries (one code version each, ``versions``,
    what was done appended to ``notes``) and rlns's shipped league runs. A folder's entry
    named like one of rlns's is shown as ``name (yours)``."""
    yours = data.folder_runs(folders, versions=versions, notes=notes) if folders else pd.DataFrame(columns=data.RUN_COLUMNS)
    rlns_runs = data.shipped_runs()
    yours = yours.replace({"entry": {e: f"{e} (yours)" for e in set(yours["entry"]) & set(rlns_runs["entry"])}})
    return pd.concat([df for df in (yours, rlns_runs) if len(df)], ignore_index=True) if len(yours) + len(rlns_runs) else yours


def export_runs(argv: list[str]) -> int:
    """``rlns-league export-runs FOLDER... --output FILE``: the folders' CEC 2013 runs as
    the compact per-run table rlns ships (``rlns/data/league_runs.csv.gz``)."""
    ap = argparse.ArgumentParser(prog="rlns-league export-runs", description="The folders' CEC 2013 runs as the compact "
                                 "per-run table rlns ships (entry, function, seed, five counts, optima, evaluations, commit).")  # fmt: skip
    ap.add_argument("folders", nargs="+", type=Path, help="results folder(s) with CEC 2013 rows")
    ap.add_argument("--output", type=Path, default=Path(data.SHIPPED_RUNS), help="gzip CSV (default: ./league_runs.csv.gz; "
                    "the package's: rlns/data/league_runs.csv.gz of a checkout)")  # fmt: skip
    ap.add_argument("--update", action="store_true", help="keep the entries of the existing --output table that the "
                    "folders do not hold (an entry the folders hold is replaced whole)")  # fmt: skip
    args = ap.parse_args(argv)
    notes: list[str] = []
    try:
        runs = data.folder_runs(args.folders, notes=notes)
        if args.update:
            runs = data.updated_runs(args.output, runs)
    except LeagueInputError as err:
        print(err, file=sys.stderr)
        return err.status
    for line in notes:
        print(f"note: {line}")
    write_atomic(args.output, data.runs_table_bytes(runs))
    print(f"wrote {args.output}: {data.describe(runs)}")
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["export-runs"]:
        return export_runs(argv[1:])
    args = parse(argv)
    if args.scale is not None and not args.tables_only and portable_requested([]):
        exec_portable(["-m", "rlns.league", *argv])  # RLNS_PORTABLE=1: restarted with the pins, as rlns-run is
    console = Console()
    try:
        with stopping_on_signals():  # SIGTERM, SIGHUP: as Ctrl-C
            files, out, cpu_made, ranking_lines = _tables(args, console)
    except LeagueInputError as err:
        console.print(str(err), markup=False, highlight=False, soft_wrap=True)
        return err.status
    except KeyboardInterrupt as err:  # the workers are stopped by then; finished runs are in their files
        console.print(f"{interrupted(err)}: every finished run is saved; rerun the same command to resume", soft_wrap=True)
        return exit_status(err)
    for name, content in files.items():
        write_atomic(out / name, content)
    for algorithm, seconds in cpu_made.items():
        console.print(f"{algorithm}: {seconds / 60:.1f} min CPU of its runs made")
    for line in ranking_lines:
        console.print(line, markup=False, highlight=False, soft_wrap=True)
    console.print(f"wrote {', '.join(str(out / n) for n in files)}", markup=False, highlight=False, soft_wrap=True)
    return 0


def _tables(args: argparse.Namespace, console: Console) -> tuple[dict[str, bytes], Path, dict[str, float], list[str]]:
    """Every check and computation before anything is written: (files, folder, CPU seconds of
    the runs made by algorithm, the ranking's terminal lines)."""
    folders = [*args.folders, *args.results]
    modes = [m for m, on in (("folders", bool(folders)), ("--shipped", args.shipped), ("--scale", args.scale is not None)) if on]
    if len(modes) != 1:
        raise LeagueInputError(f"give exactly one of: results folder(s), --shipped, --scale (got {' and '.join(modes) or 'none'})", status=2)
    said: list[str] = []  # what the league could not do or chose, on the terminal and in cec2013.md
    published_cells_, gecco, published_runs = published(said)
    cpu_made: dict[str, float] = {}
    if args.scale is None:
        runs = inputs_and_shipped(folders, args.versions, said)
        title = "CEC 2013 niching suite: " + (f"{', '.join(map(str, folders))} beside" if folders else "rlns's league beside")
        title += " rlns's league and the published entrants" if folders else " the published entrants"
        out = args.output or Path("results") / ("league" if folders else "tables")
    else:
        runs, cpu_made = _scale_runs(args, console)
        title = f"CEC 2013 niching suite: rlns ({args.scale} scale) beside the published entrants"
        out = args.output or Path("results") / ("tables" if args.scale == "paper" else f"{args.scale}_tables")
    runs, off = mark_off_budget(runs)
    for entry, used in off.items():
        said.append(f"{entry}: {used}; " + ("tested run by run all the same (--other-budgets)" if args.other_budgets
                    else "left out of the run-by-run tests (--other-budgets tests it)"))  # fmt: skip
    all_runs = pd.concat([df for df in (runs, published_runs) if len(df)], ignore_index=True)
    tested = all_runs if args.other_budgets else all_runs[~all_runs["entry"].isin(off)]
    yours = list(dict.fromkeys(runs.loc[runs["kind"] == "yours", "entry"]))
    fair = [e for e in yours if e in set(tested["entry"])]
    reference = _reference(args.reference, all_runs) if args.reference else (fair or yours or [None])[0]
    if reference in off and not args.other_budgets:
        said.append(f"no run-by-run tests: the reference {reference} ran at another budget (--other-budgets tests it)")
        reference = None
    ours = cells_from_runs(runs)
    cells = pd.concat([df for df in (ours, published_cells_) if len(df)], ignore_index=True)
    measured = runs[runs["kind"] != "published"] if len(runs) else runs
    mixes = platform_mixes(measured, ["entry", "function"]) if len(measured) else []
    for message in [*said, *mixes]:
        console.print(f"note: {message}", markup=False, highlight=False, soft_wrap=True)
    notes = [f"Entries with per-run data: {data.describe(runs)}." if len(runs) else "",
             f"{describe_platforms(measured)}." if len(measured) else "", *mixes, *(f"{n}." for n in said),
             f"Published with per-run counts (tested run by run against a reference): {', '.join(dict.fromkeys(published_runs['entry']))}; "
             "the 2013 and 2015 entrants and GECCO 2016-19 publish means only." if len(published_runs) else ""]  # fmt: skip
    platforms = platform_table(measured) if len(measured) else []
    files, lines = build(tested, cells, gecco, reference, title, [n for n in notes if n], not args.no_figure, platforms)
    return files, out, cpu_made, lines


def _scale_runs(args: argparse.Namespace, console: Console) -> tuple[pd.DataFrame, dict[str, float]]:
    """rlns's league at ``--scale``: run it (unless ``--tables-only``) from the working
    directory, then its runs of the current config (cell hashes) under results/."""
    from rlns.catalogue import algorithm_names
    from rlns.run.experiment import Cell

    algorithms = [a for a in args.algorithms.split(",") if a]
    known = algorithm_names()  # rlns's own and the installed plug-ins (rlns.plugins)
    unknown = sorted(set(algorithms) - set(known))
    if unknown or not algorithms:
        raise LeagueInputError(f"--algorithms: unknown {unknown or 'none given'}; allowed: {', '.join(known)}", status=2)
    if args.workers < 1:
        raise LeagueInputError(f"--workers: {args.workers}; allowed: a whole number >= 1", status=2)
    extra = overrides(args.scale, args.seeds)
    try:
        cells = validated_cells(algorithms, extra)
    except ValueError as err:
        raise LeagueInputError(str(err).splitlines()[0], status=2) from None
    hashes = {key: Cell.from_validated(v, {}).hash for key, v in cells.items()}
    cpu_made = {} if args.tables_only else run_league(cells, hashes, args.workers, console)
    folder = Path("results") / experiment_name(args.scale)
    if not folder.is_dir():
        raise LeagueInputError(f"{folder}: no runs of the {args.scale} league here (run it without --tables-only)")
    runs = data.folder_runs([folder], cells=hashes)
    return runs.assign(kind="rlns"), cpu_made


if __name__ == "__main__":
    sys.exit(main())
