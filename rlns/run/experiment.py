"""Plan and execute the runs of one experiment cell (an algorithm on a problem, many seeds).

The runner knows nothing of algorithm internals: it rebuilds the algorithm and the
problem from their configs inside each worker, calls :func:`rlns.optimize.minimize`,
computes the metrics and writes one parquet row per run (:mod:`rlns.run.results`).

Reproducibility: a run depends only on its config and its seed (one
``numpy.random.Generator`` seeded with it), never on the worker that runs it, so any
number of workers gives the same numbers. Resumption: runs whose file exists and is valid
are skipped; an invalid file stops the experiment with its path (never overwritten).
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import fcntl
import functools
import json
import os
import subprocess
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from rlns import catalogue, version

from rlns.run import code_identity

from rlns.run import executors
from rlns import metrics as M
from rlns.errors import DataFallbackWarning
from rlns.optimize import minimize
from rlns.run.platform import platform_columns
from rlns.run.results import (
    ResultFileError,
    check_file,
    compacted_seeds,
    config_hash,
    read_results,
    run_dir,
    run_path,
    write_run,
)
from rlns.run.warmup import warm_up

LOCK_HOLDER_POLLS = 50  # a refused runner waits up to 50 x 20 ms for the holder's pid line
LOCK_HOLDER_POLL_S = 0.02


class ExperimentLocked(RuntimeError):
    pass


@dataclasses.dataclass(frozen=True)
class Cell:
    """Everything needed to run any seed of one (algorithm, problem, budget, metrics) cell."""

    experiment: str
    results_dir: str
    algorithm_cfg: dict
    problem_cfg: dict
    population: int
    iterations: int | None
    accuracy: float
    radius: float | None
    method: str
    record_history: bool
    provenance: dict
    evaluations: int | None = None  # the evaluation budget (rlns.objective), None = none
    instance: dict | None = None  # the resolved data instance, Problem.identity()
    code: dict | None = None  # the algorithm's source digest (rlns.run.code_identity)
    problem_code: dict | None = None  # the problem's source digest (rlns.run.code_identity)

    @classmethod
    def from_validated(cls, v, provenance: dict) -> Cell:
        """The cell of a validated run config (:func:`rlns.config.validation.validate`), with the
        instance its problem resolved to (official data by digest, or a generated seed)."""
        return cls(
            experiment=v.experiment,
            results_dir=v.runner.results_dir,
            algorithm_cfg=v.algorithm_cfg,
            problem_cfg=v.problem_cfg,
            population=v.budget.population,
            iterations=v.budget.iterations,
            accuracy=v.metrics.accuracy,
            radius=v.metrics.radius,
            method=v.metrics.method,
            record_history=v.runner.record_history,
            provenance=provenance,
            evaluations=v.budget.evaluations,
            instance=v.problem.identity(),
            code=code_identity.algorithm_code(v.algorithm),
            problem_code=code_identity.problem_code(v.problem),
        )

    @functools.cached_property
    def hash(self) -> str:
        """Short digest of everything but the seed that determines a run's output. The
        resolved instance is part of it (a rerun after the data changed, or after official
        data was configured in place of the generated fallback, never reuses rows); the
        evaluation budget only when set, so that cells without one keep their hash; the
        code of a user's algorithm or problem class (never rlns's own:
        rlns.run.code_identity.cell_part)."""
        budget = [self.population, self.iterations] + ([self.evaluations] if self.evaluations is not None else [])
        parts = {
            "algorithm": self.algorithm_cfg,
            "problem": hashed_problem(self.problem_cfg),
            "budget": budget,
            "metrics": [self.accuracy, self.radius, self.method],
        }
        if self.instance is not None:
            parts["instance"] = self.instance
        for key, code in (("code", self.code), ("problem_code", self.problem_code)):
            part = code_identity.cell_part(code) if code is not None else None
            if part is not None:
                parts[key] = part
        return config_hash(parts)


# Problems configured before they named their factories were built by a registry from
# ``_target_: rlns.problems.get`` plus a ``name``; their cells keep that form in the hash
# (frozen here), so results written then are still found and resumed. Other problems
# (new suites) hash their config as it is.
_V1_NAMES = {
    "rlns.problems.cec2015.make": lambda cfg: f"cec2015_f{cfg.pop('paper_id')}",
    "rlns.problems.toy.make_himmelblau": lambda cfg: "himmelblau",
    "rlns.problems.toy.make_faulty_sphere": lambda cfg: "faulty_sphere",
    "rlns.problems.ik.make": lambda cfg: "ik",
}


def hashed_problem(problem_cfg: dict) -> dict:
    """The form of a (resolved) problem config that enters the cell hash."""
    cfg = dict(problem_cfg)
    v1_name = _V1_NAMES.get(cfg["_target_"])
    if v1_name is not None:
        cfg["name"] = v1_name(cfg)
        cfg["_target_"] = "rlns.problems.get"
    return cfg


def provenance() -> dict:
    """Package version and the git commit of the code that runs (with a dirty flag)."""
    root = Path(version.__file__).resolve().parents[1]

    def git(*args: str) -> str | None:
        try:
            out = subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, timeout=10)
        except (OSError, subprocess.SubprocessError):
            return None
        return out.stdout.strip() if out.returncode == 0 else None

    commit = git("rev-parse", "HEAD") or "unknown"
    status = git("status", "--porcelain", "--untracked-files=no")
    if commit != "unknown" and status:
        commit += "-dirty"
    return {"package_version": version.__version__, "git_commit": commit}


@functools.lru_cache(maxsize=8)
def _build(algorithm_json: str, problem_json: str):
    with warnings.catch_warnings():  # the planner has reported a data fallback once already
        warnings.simplefilter("ignore", DataFallbackWarning)
        return catalogue.build({"algorithm": json.loads(algorithm_json), "problem": json.loads(problem_json)})


def cell_folder(cell: Cell, problem_name: str, algorithm_name: str) -> Path:
    return run_dir(cell.results_dir, cell.experiment, problem_name, algorithm_name, cell.hash)


def execute_run(cell: Cell, seed: int, path: str) -> dict[str, Any]:
    """Run one seed and write its file; returns a short summary for the progress display."""
    algorithm, problem = _build(json.dumps(cell.algorithm_cfg, sort_keys=True), json.dumps(cell.problem_cfg, sort_keys=True))
    has_optima = problem.f_star is not None and len(problem.global_optima) > 0

    def observe(state):
        return {"found": M.count_found(state.X, state.f, problem, cell.accuracy, cell.radius)} if has_optima else {}

    warm_up(algorithm)  # compile before minimize's clock starts (rlns/run/warmup.py)
    started = dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds")
    res = minimize(
        algorithm,
        problem,
        population=cell.population,
        iterations=cell.iterations,
        max_evaluations=cell.evaluations,
        seed=seed,
        observe=observe if cell.record_history else None,
    )
    if problem.identity() != cell.instance:  # the worker resolved other data than the planner
        raise RuntimeError(f"{problem.name}: instance {problem.identity()} differs from the cell's {cell.instance}")
    code = code_identity.algorithm_code(algorithm)
    problem_code = code_identity.problem_code(problem)
    for name, now, planned in ((algorithm.name, code, cell.code), (problem.name, problem_code, cell.problem_code)):
        if planned is not None and code_identity.cell_part(now) != code_identity.cell_part(planned):
            raise RuntimeError(f"{name}: its code changed since the run was planned ({now['digest'][:12]}); rerun")
    X_out, f_out = res.X, res.f
    if has_optima:
        found_paper = M.count_found(X_out, f_out, problem, cell.accuracy, cell.radius, "paper")
        found_cec = M.count_found(X_out, f_out, problem, cell.accuracy, cell.radius, "cec2013")
        radius = cell.radius if cell.radius is not None else problem.niche_radius
    else:
        found_paper = found_cec = None
        radius = cell.radius
    found = found_paper if cell.method == "paper" else found_cec
    row = {
        "experiment": cell.experiment,
        "problem": problem.name,
        "algorithm": algorithm.name,
        "cfg_hash": cell.hash,
        "seed": seed,
        "population": cell.population,
        "iterations": res.iterations,
        "evaluations": res.evaluations,
        "nonfinite_evaluations": res.nonfinite,
        "runtime_s": res.runtime_s,
        "n_global": len(problem.global_optima),
        "found": found,
        "found_paper": found_paper,
        "found_cec2013": found_cec,
        "accuracy": cell.accuracy,
        "radius": radius,
        "metric_method": cell.method,
        "instance": json.dumps(problem.instance, sort_keys=True, default=str),
        "config": json.dumps(
            {
                "algorithm": cell.algorithm_cfg,
                "problem": cell.problem_cfg,
                "budget": {"population": cell.population, "iterations": cell.iterations, "evaluations": cell.evaluations},
                "metrics": {"accuracy": cell.accuracy, "radius": cell.radius, "method": cell.method},
                "seed": seed,
            },
            sort_keys=True,
        ),
        **cell.provenance,
        **platform_columns(),  # the worker's own (a Ray worker may be another machine)
        "started_at": started,
        "dim": problem.dim,
        "final_X": np.asarray(res.final_X, dtype=float).ravel().tolist(),
        "final_f": np.asarray(res.final_f, dtype=float).tolist(),
        "history_best": res.history["best"].tolist(),
        "history_found": res.history["found"].astype(int).tolist() if "found" in res.history else [],
    }
    row["algorithm_code"] = json.dumps({k: code[k] for k in ("digest", "modules")}, sort_keys=True)
    row["problem_code"] = json.dumps({k: problem_code[k] for k in ("digest", "modules")}, sort_keys=True)
    row["algorithm_label"] = getattr(algorithm, "label", None) or algorithm.name
    extra = getattr(problem, "result_columns", None)
    if extra is not None:
        row.update(extra(X_out, f_out))
    written = write_run(Path(path), row)
    return {"seed": seed, "found": found, "runtime_s": res.runtime_s, "evaluations": res.evaluations, "written": written}


class CellLock:
    """An exclusive, non-blocking lock on one cell folder (``.lock`` with the holder's pid)."""

    def __init__(self, folder: Path):
        self.path = folder / ".lock"

    def __enter__(self):
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.fh = open(self.path, "a+")
        try:
            fcntl.flock(self.fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = self._holder()
            self.fh.close()
            raise ExperimentLocked(
                f"{self.path.parent} is being written by {holder}; wait for it to finish "
                "(runs it completes are skipped when you rerun)"
            ) from None
        self.fh.seek(0)
        self.fh.truncate()
        self.fh.write(f"pid {os.getpid()} since {dt.datetime.now().isoformat(timespec='seconds')}")
        self.fh.flush()
        return self

    def _holder(self) -> str:
        """The holder's line; it writes it just after taking the lock, so wait for it briefly."""
        for _ in range(LOCK_HOLDER_POLLS):
            self.fh.seek(0)
            holder = self.fh.read().strip()
            if holder:
                return holder
            time.sleep(LOCK_HOLDER_POLL_S)
        return "another process"

    def __exit__(self, *exc):
        self.fh.seek(0)
        self.fh.truncate()  # no stale holder line for the next process to read
        self.fh.close()


def pending_seeds(folder: Path, seeds: list[int]) -> list[int]:
    """Seeds without a valid file (per-run or compacted); raises ResultFileError listing
    every invalid file."""
    bad = []
    todo = []
    try:
        compacted = compacted_seeds(folder.parent.parent, folder.parent.name.split("=", 1)[1], folder.name.split("=", 1)[1])
    except ResultFileError as err:
        bad.append(str(err))
        compacted = set()
    for seed in seeds:
        path = run_path(folder, seed)
        if seed in compacted:
            continue
        if not path.exists():
            todo.append(seed)
            continue
        try:
            check_file(path)
        except ResultFileError as err:
            bad.append(str(err))
    if bad:
        raise ResultFileError(
            folder,
            "invalid run files found; they are not overwritten. Inspect and delete them, then rerun:\n  "
            + "\n  ".join(bad),
        )
    return todo


def remove_stale_temporaries(folder: Path) -> None:
    for tmp in folder.glob(".tmp-*.parquet"):
        tmp.unlink(missing_ok=True)


def run_cell(cell: Cell, problem_name: str, algorithm_name: str, seeds: list[int], runner, progress=None) -> Path:
    """Run every pending seed of a cell (resuming) with the executor ``runner.backend``."""
    folder = cell_folder(cell, problem_name, algorithm_name)
    with CellLock(folder):
        remove_stale_temporaries(folder)
        todo = pending_seeds(folder, seeds)
        if progress is not None:
            progress.start(len(seeds), len(seeds) - len(todo), cell.evaluations, counted=runner.backend != "ray")
        jobs = [(seed, str(run_path(folder, seed))) for seed in todo]
        on_done = progress.advance if progress is not None else (lambda out: None)
        executors.execute(execute_run, cell, jobs, runner, on_done)
    return folder


def load_cell_rows(folder: Path, columns: list[str]) -> list[dict]:
    """The rows of one cell, from its per-run files and its problem's compacted file."""
    algorithm, cfg = folder.parent.name.split("=", 1)[1], folder.name.split("=", 1)[1]
    table, bad = read_results(folder.parent.parent, ["algorithm", "cfg_hash", *columns])
    if bad:
        raise ResultFileError(bad[0].path, str(bad[0]))
    return [
        {c: r[c] for c in columns} for r in table.to_pylist() if r["algorithm"] == algorithm and r["cfg_hash"] == cfg
    ]
