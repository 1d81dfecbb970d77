"""A campaign: the runs of many cells carried out in this process on one pool, instead of
one ``rlns-run -m`` job per cell (``make reproduce-tables``, ``make league``).

Same runs, less around them. ``rlns-run -m`` waits for each cell's last seed before Hydra
composes the next job (every job twice: once to check the sweep, once to run it), so at
every cell both cores wait for the planner and one core for the other's last run. Here
each cell is planned as ``rlns-run`` plans it -- its validated config made into a
:class:`rlns.run.experiment.Cell`, the cell folder locked, its pending seeds read -- and every
pending run goes to one process pool (:func:`rlns.run.executors.run_tasks`, the pool kept for
the next campaign) as soon as its cell is planned: the workers never wait for a cell's last
seed or for the planner. Each run is :func:`rlns.run.experiment.execute_run`, so the files are
the ones ``rlns-run`` writes, seed for seed (tests/test_reproduce_runs.py,
tests/test_league.py compare them).
"""

from __future__ import annotations

import contextlib
import dataclasses
import time
import warnings
from collections.abc import Iterator
from pathlib import Path

from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from rlns.run import executors
from rlns.errors import ConfigError, DataFallbackWarning
from rlns.run.experiment import Cell, CellLock, cell_folder, execute_run, pending_seeds, provenance, remove_stale_temporaries
from rlns.run.platform import check_portable, portable_requested
from rlns.run.results import run_path


@dataclasses.dataclass
class Usage:
    """What one campaign cost: wall seconds, CPU seconds of the planner and of the runs
    (``cell_cpu``: the CPU seconds of the runs made, by cell hash)."""

    wall: float = 0.0
    planner_cpu: float = 0.0
    runs_cpu: float = 0.0
    runs: int = 0
    reused: int = 0
    cells: int = 0
    cell_cpu: dict[str, float] = dataclasses.field(default_factory=dict)

    @property
    def cpu(self) -> float:
        return self.planner_cpu + self.runs_cpu


def timed_run(cell: Cell, seed: int, path: str) -> dict:
    """:func:`rlns.run.experiment.execute_run`, with the worker's process CPU time it took and
    the cell's hash."""
    start = time.process_time()
    out = execute_run(cell, seed, path)
    return {**out, "cpu_s": time.process_time() - start, "cell": cell.hash}


def plan(configs: Iterator, base: Path, locks: contextlib.ExitStack, usage: Usage, console: Console):
    """Yield ``(cell, seed, path)`` for every pending run of the validated configs ``configs``
    yields (:func:`rlns.config.validation.validate`; a relative ``runner.results_dir`` taken from
    ``base``), one cell at a time, each cell locked (held in ``locks``) before its pending
    seeds are read, as ``rlns-run`` does. A data-fallback warning of a config's validation
    is printed once, as ``rlns-run`` prints it; a portable run (``runner.portable``,
    ``RLNS_PORTABLE=1``) needs this process started with the pins (ConfigError otherwise:
    rlns.run.platform.check_portable)."""
    commit = provenance()
    while True:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", DataFallbackWarning)
            v = next(configs, None)
        for text in dict.fromkeys(str(w.message) for w in caught if issubclass(w.category, DataFallbackWarning)):
            console.print("[bold yellow]warning:[/bold yellow]", escape(text), soft_wrap=True)
        if v is None:
            return
        if v.runner.portable or portable_requested([]):
            try:
                check_portable()
            except RuntimeError as err:
                raise ConfigError("runner.portable", str(err)) from None
        results_dir = Path(v.runner.results_dir)
        results_dir = str(results_dir if results_dir.is_absolute() else base / results_dir)
        cell = dataclasses.replace(Cell.from_validated(v, commit), results_dir=results_dir)
        folder = cell_folder(cell, v.problem.name, v.algorithm.name)
        locks.enter_context(CellLock(folder))
        remove_stale_temporaries(folder)
        todo = pending_seeds(folder, v.seeds)
        usage.cells += 1
        usage.reused += len(v.seeds) - len(todo)
        for seed in todo:
            yield cell, seed, str(run_path(folder, seed))


def run_cells(label: str, configs: Iterator, workers: int, console: Console, base: Path) -> Usage:
    """Run every pending run of the cells of ``configs`` (validated configs, made as they are
    needed) on ``workers`` processes, a relative ``runner.results_dir`` taken from ``base``;
    print and return what it cost, under ``label``."""
    usage = Usage()
    wall0, cpu0 = time.perf_counter(), time.process_time()
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with contextlib.ExitStack() as locks, Progress(*columns, console=console, transient=False) as progress:
        task = progress.add_task(f"{label} runs", total=None)  # the total is known once planned

        def done(out: dict) -> None:
            usage.runs += 1
            usage.runs_cpu += out["cpu_s"]
            usage.cell_cpu[out["cell"]] = usage.cell_cpu.get(out["cell"], 0.0) + out["cpu_s"]
            progress.advance(task)

        tasks = plan(configs, base, locks, usage, console)
        if workers == 1:
            for cell, seed, path in tasks:
                done(timed_run(cell, seed, path))
        else:
            executors.run_tasks(timed_run, tasks, workers, done)
        progress.update(task, total=usage.runs)
    usage.wall = time.perf_counter() - wall0
    usage.planner_cpu = time.process_time() - cpu0 - (usage.runs_cpu if workers == 1 else 0.0)
    console.print(
        f"{label}: {usage.cells} cells, {usage.runs} runs made, {usage.reused} reused; "
        f"{usage.wall:.0f} s wall, {usage.cpu:.0f} s CPU (runs {usage.runs_cpu:.0f} s, planner {usage.planner_cpu:.0f} s)",
        soft_wrap=True,
        highlight=False,
    )
    return usage
