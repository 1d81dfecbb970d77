"""The reproduction's own planner (runners/reproduce_runs.py) runs the cells the
experiments' sweeps define and writes the files ``rlns-run -m`` writes, seed for seed;
cells shared by tables have one folder; a second reproduction resumes everything."""

from __future__ import annotations

import subprocess
import sys

import pandas as pd
import pytest
from hydra import compose, initialize_config_dir
from rich.console import Console

from rlns.run import executors
from rlns.report.analysis import CRITERIA
from rlns.config.validation import validate
from rlns.run.experiment import Cell
from rlns.cli.run import CONF_DIR
from runners import paper, reproduce_runs
from runners.paper import TableSpec, cell_hash, experiment_cells, scale_overrides
from tests.conftest import ROOT
from tests.test_sweeps import jobs

ROW = ["cfg_hash", "seed", "found", "found_paper", "found_cec2013", "evaluations", "config", "final_X", "final_f", "history_best"]


def _hash(job: list[str]) -> str:
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        return Cell.from_validated(validate(compose("config", overrides=job)), {}).hash


@pytest.mark.parametrize(
    "experiment, narrow",
    [("tables5_6", "problem=cec2015_f1"), ("tables7_8", "problem=cec2015_f1"), ("table9", "problem=cec2015_f2"),
     ("table11", "problem.pose_seed=range(2)")],
)
def test_the_planned_cells_are_the_cells_of_the_experiments_sweep(experiment, narrow):
    # the jobs `rlns-run -m +experiment=<e> <quick overrides> <narrow>` launches, composed as
    # Hydra composes them, against the planner's cells of the same problem / poses
    swept = {_hash(job) for job in jobs(experiment, [*scale_overrides("quick", experiment), narrow])}
    key, _, value = narrow.partition("=")
    wanted = {f"{key}={p}" for p in range(2)} if key == "problem.pose_seed" else {narrow}
    planned = {cell_hash(experiment, "quick", c)[0] for c in experiment_cells(experiment, "quick") if wanted & set(c)}
    assert planned == swept and len(planned) == {"tables5_6": 7, "tables7_8": 5, "table9": 3, "table11": 12}[experiment]


def test_cells_shared_by_tables_are_one_cell():
    for problem in ("cec2015_f1", "cec2015_f7"):
        ssa = cell_hash("tables5_6", "quick", [f"problem={problem}", "algorithm=ssa_rlns"])[0]
        eo = cell_hash("tables5_6", "quick", [f"problem={problem}", "algorithm=eo_rlns"])[0]
        assert cell_hash("tables7_8", "quick", [f"problem={problem}"])[0] == ssa  # the RL column
        assert cell_hash("table9", "quick", [f"problem={problem}", "algorithm.t_q2=0.8"])[0] == eo
    sizes = {e: len(experiment_cells(e, "quick")) for e in ("tables5_6", "tables7_8", "table9", "table11")}
    assert sizes == {"tables5_6": 70, "tables7_8": 50, "table9": 30, "table11": 36}


def _rows(folder) -> pd.DataFrame:
    files = sorted(folder.rglob("seed=*.parquet"))
    frame = pd.concat([pd.read_parquet(f, columns=ROW).assign(file=str(f.relative_to(folder))) for f in files])
    return frame.sort_values("file").reset_index(drop=True)


def test_the_planner_writes_the_files_rlns_run_writes_and_resumes(tmp_path, monkeypatch):
    problems = ["cec2015_f1", "cec2015_f2"]
    tiny = ["seeds=2", "budget.population=50", "budget.iterations=3"]
    monkeypatch.setitem(paper.SCALES, "tiny", {"cec": tiny, "ik": [], "poses": 1})
    columns = {f"EO-RLNS Tq2={t}": [f"algorithm.t_q2={t}"] for t in (0.2, 0.8)}
    monkeypatch.setattr(paper, "TABLES", [TableSpec(9, "table9", problems, columns, CRITERIA[:3])])
    console = Console(file=open(tmp_path / "log.txt", "w"))
    try:
        usage = reproduce_runs.run_experiment("table9", "tiny", 2, console, tmp_path / "planner")
        again = reproduce_runs.run_experiment("table9", "tiny", 2, console, tmp_path / "planner")
    finally:
        executors._close_pool()
    assert (usage.cells, usage.runs, usage.reused) == (4, 8, 0)
    assert (again.cells, again.runs, again.reused) == (4, 0, 8)  # resumed: nothing run twice
    cli = subprocess.run(
        [sys.executable, "-m", "rlns.cli.run", "-m", "+experiment=table9", "experiment_name=tiny", *tiny,
         f"problem={','.join(problems)}", "algorithm.t_q2=0.2,0.8", "runner.workers=1", "runner.progress=false",
         f"runner.results_dir={tmp_path / 'cli' / 'results'}"],
        capture_output=True, text=True, cwd=ROOT,
    )
    assert cli.returncode == 0, cli.stderr
    ours, theirs = _rows(tmp_path / "planner" / "results" / "tiny"), _rows(tmp_path / "cli" / "results" / "tiny")
    assert len(ours) == 8 and ours.file.tolist() == theirs.file.tolist()  # the same cells and seeds
    for column in ROW:
        assert ours[column].map(repr).tolist() == theirs[column].map(repr).tolist(), column  # to the bit
