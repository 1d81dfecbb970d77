"""``rlns-run``: the Hydra app that runs one experiment cell (or a multirun sweep of them).

Every value is validated before any run starts; bad input exits with status 2 and a
message naming the field. Runs are resumed: seeds whose result file exists are skipped,
also when they were made on another platform (rlns.run.platform): the cell then pools
rows of several platforms, which the run's output says (docs/reproducibility.md).
``runner.portable=true`` (or ``RLNS_PORTABLE=1``) restarts the process with the portable
pins set before numpy is imported.

The module imports only what ``--help`` and a refused override need (numpy, scipy, the
algorithms are imported when a run is composed), so that both answer at once.
"""

from __future__ import annotations

import sys
import warnings

from rich.console import Console
from rich.markup import escape

from rlns.conf import CONF_DIR as _CONF_PATH
from rlns.conf import CONF_PACKAGE
from rlns.errors import ConfigError, DataError, DataFallbackWarning


class _Bar:
    """Adapter between run_cell's progress calls and a rich progress bar: the evaluations
    of the cell's runs, within runs (rlns.run.progress.Watch), or its runs without an
    evaluation budget; ``log``: no bar, a line every 30 s instead (no terminal, or
    ``runner.progress=false``)."""

    def __init__(self, progress, label: str, log: bool):
        self.progress, self.label, self.log, self.task, self.watch = progress, label, log, None, None

    def start(self, total: int, done: int, per_run: int | None = None, counted: bool = True) -> None:
        from rlns.run.progress import Watch

        if done:  # shown with or without the bar: a rerun says what it did not redo
            self.progress.console.print(f"{escape(self.label)}: reused {done} finished run{'s' if done > 1 else ''} of {total}", soft_wrap=True)
        if per_run is None or done == total or not counted:  # Ray's tasks count nothing here: runs
            self.task = self.progress.add_task(self.label, total=total, completed=done)
            return
        self.task = self.progress.add_task(f"{self.label} (evaluations)", total=(total - done) * per_run)
        self.watch = Watch(self.progress, self.task, total - done, per_run, self.label, self.progress.console, self.log)
        self.watch.__enter__()

    def advance(self, out: dict) -> None:
        if self.watch is None:
            self.progress.advance(self.task)
        else:
            self.watch.done(out)

    def close(self) -> None:
        if self.watch is not None:
            self.watch.__exit__()
            if not self.log:
                self.progress.update(self.task, completed=self.watch.made())


def run(cfg) -> None:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    from rlns.config.validation import validate
    from rlns.report.tables import cell_summary, cell_table, minima_lines
    from rlns.run.experiment import Cell, ExperimentLocked, cell_folder, load_cell_rows, pending_seeds, provenance, run_cell
    from rlns.run.interrupts import exit_status, interrupted
    from rlns.run.platform import check_portable, platform_columns, portable_requested
    from rlns.run.results import ResultFileError

    console = Console(stderr=True)  # made here: a module-level console would not pickle (submitit)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", DataFallbackWarning)
            v = validate(cfg)
    except (ConfigError, DataError) as err:
        console.print("[bold red]error:[/bold red]", escape(str(err)), soft_wrap=True)
        sys.exit(2)
    for text in dict.fromkeys(str(w.message) for w in caught if issubclass(w.category, DataFallbackWarning)):
        console.print("[bold yellow]warning:[/bold yellow]", escape(text), soft_wrap=True)  # once a run, one line
    for w in caught:
        if not issubclass(w.category, DataFallbackWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if v.runner.portable or portable_requested([]):
        try:
            check_portable()
        except RuntimeError as err:
            console.print("[bold red]error:[/bold red]", escape(f"runner.portable: {err}"), soft_wrap=True)
            sys.exit(2)
    cell = Cell.from_validated(v, provenance())
    label = f"{v.algorithm.name} on {v.problem.name}"
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(), TimeRemainingColumn())
    try:
        log = not (v.runner.progress and console.is_terminal)  # then a line every 30 s (rlns.run.progress)
        with Progress(*columns, console=console, disable=log) as progress:
            bar = _Bar(progress, label, log)
            try:
                folder = run_cell(cell, v.problem.name, v.algorithm.name, v.seeds, v.runner, bar)
            finally:
                bar.close()
    except (ExperimentLocked, ResultFileError) as err:
        console.print("[bold red]error:[/bold red]", escape(str(err)), soft_wrap=True)
        sys.exit(3)
    except KeyboardInterrupt as err:  # Ctrl-C, SIGTERM, SIGHUP: one line, no traceback (workers are stopped by then)
        saved = len(v.seeds) - len(pending_seeds(cell_folder(cell, v.problem.name, v.algorithm.name), v.seeds))
        print(f"{interrupted(err)}: {saved} of {len(v.seeds)} runs saved; rerun the same command to resume", file=sys.stderr)
        sys.exit(exit_status(err))
    except Exception:  # say so at once: a multirun would report it only after its last job
        console.print(f"[bold red]{escape(label)} failed:[/bold red]", soft_wrap=True)
        console.print_exception()
        raise
    columns = ["seed", "found", "n_global", "runtime_s", "evaluations", "nonfinite_evaluations", "ik_raw_count", "ik_refined_count", "platform"]
    rows = [r for r in load_cell_rows(folder, columns) if r["seed"] in set(v.seeds)]
    out = Console()
    out.print(cell_table(rows, label))
    out.print(cell_summary(rows), soft_wrap=True, highlight=False)
    if rows and not rows[0]["n_global"]:  # no known optima (problem=function): what the runs found
        located = load_cell_rows(folder, ["seed", "final_X", "final_f", "dim"])
        for line in minima_lines([r for r in located if r["seed"] in set(v.seeds)], v.problem.lower, v.problem.upper):
            out.print(line, soft_wrap=True, highlight=False, markup=False)
    out.print(f"results: {folder}", soft_wrap=True, highlight=False)
    here = platform_columns()["platform"]
    other = sorted({str(r["platform"] or "unrecorded") for r in rows} - {here})
    if other:  # resumed from rows of another platform: reused, and said
        console.print(
            f"[bold yellow]note:[/bold yellow] {sum((r['platform'] or 'unrecorded') != here for r in rows)} of these "
            f"{len(rows)} runs were made on another platform ({', '.join(other)}; this one {here}): the cell is "
            "statistically, not bit-for-bit, one experiment (docs/reproducibility.md)",
            soft_wrap=True,
        )


CONF_DIR = str(_CONF_PATH)  # a folder, for Hydra's compose API (tests, reproduce)


def _app() -> None:
    """The Hydra app (made on call: importing rlns.config.validation registers the schema, Hydra and
    OmegaConf; the chosen entries' modules are imported as the config is composed)."""
    import hydra

    import rlns.config.validation  # noqa: F401  (the schema in Hydra's ConfigStore)

    hydra.main(version_base="1.3", config_path=CONF_PACKAGE, config_name="config")(run)()


def override_keys() -> dict:
    """The keys ``rlns-run`` accepts (rlns.cli.overrides.prepare): the schema's sections and values;
    ``algorithm`` and ``problem`` are checked against the chosen option at validation."""
    import dataclasses

    from rlns.cli.overrides import OPEN
    from rlns.config.settings import RunConfig

    keys = {}
    for f in dataclasses.fields(RunConfig):
        if f.name in ("algorithm", "problem"):
            keys[f.name] = OPEN
        elif f.default_factory is not dataclasses.MISSING:
            keys[f.name] = [g.name for g in dataclasses.fields(f.default_factory())]
        else:
            keys[f.name] = None
    return keys


def override_types() -> dict:
    """The typed (number, bool) settings of the schema, ``budget.population`` -> ``int | None``,
    checked by rlns.cli.overrides.prepare before Hydra composes them."""
    import dataclasses
    import typing

    from rlns.config.settings import RunConfig

    def numeric(annotation) -> bool:
        return bool({int, float, bool} & {annotation, *typing.get_args(annotation)})

    types = {}
    for f in dataclasses.fields(RunConfig):
        if f.default_factory is not dataclasses.MISSING:
            section = f.default_factory()
            types.update(
                {f"{f.name}.{k}": t for k, t in typing.get_type_hints(type(section)).items() if numeric(t)}
            )
        elif numeric(typing.get_type_hints(RunConfig)[f.name]):
            types[f.name] = typing.get_type_hints(RunConfig)[f.name]
    return types


def user_function_budget(args: list[str]) -> list[str]:
    """``problem=function`` without any ``budget.*``: find_optima's default budget (10 000
    evaluations per coordinate, population evaluations // 200), not the paper's 1000 x 500."""
    chosen = [a.split("=", 1)[1] for a in args if a.lstrip("+").startswith("problem=")]
    if chosen == ["function"] and not any(a.lstrip("+").startswith("budget.") for a in args):
        return [*args, "budget.population=null", "budget.iterations=null"]
    return args


def main() -> None:
    if {"--help", "-h"} & set(sys.argv[1:]):
        from rlns.cli.help import run_help

        print(run_help(_CONF_PATH, sys.argv[1:]), end="")
        return
    from rlns.cli.overrides import prepare
    from rlns.run.platform import exec_portable, portable_requested

    if portable_requested(sys.argv[1:]):
        exec_portable(["-m", "rlns.cli.run", *sys.argv[1:]])  # returns when the pins are set
    try:
        from rlns import catalogue, plugins

        sys.argv[1:] = user_function_budget(prepare(plugins.adopt_searchpath(sys.argv[1:]), _CONF_PATH, override_keys(), override_types()))
        catalogue.register()  # again: the config folders of hydra.searchpath
    except ConfigError as err:
        Console(stderr=True).print("[bold red]error:[/bold red]", escape(str(err)), soft_wrap=True)
        sys.exit(2)
    from rlns.run.interrupts import exit_status, interrupted, stopping_on_signals

    try:
        with stopping_on_signals():  # SIGTERM, SIGHUP: as Ctrl-C
            _app()
    except KeyboardInterrupt as err:  # before any run started (composing the config)
        print(f"{interrupted(err)} before any run started", file=sys.stderr)
        sys.exit(exit_status(err))


if __name__ == "__main__":
    main()
