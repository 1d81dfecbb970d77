"""End-to-end: rlns-run writes one parquet row per run, resumes, and rlns-analyze tabulates."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from hydra import compose, initialize_config_dir

import rlns.config.validation  # noqa: F401  (registers run_schema, as rlns-run does before it composes)
from rlns.cli import analyze
from rlns.cli.run import CONF_DIR, run

SMALL = ["algorithm=random_search", "problem=himmelblau", "budget.population=60", "budget.iterations=15", "runner.progress=false"]


def compose_cfg(tmp_path, *overrides):
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        return compose("config", overrides=[*SMALL, f"runner.results_dir={tmp_path}", *overrides])


def run_files(tmp_path):
    return sorted(tmp_path.rglob("seed=*.parquet"))


def test_rows_hold_provenance_population_and_history(tmp_path):
    run(compose_cfg(tmp_path, "seeds=2", "runner.workers=1"))
    files = run_files(tmp_path)
    assert [f.name for f in files] == ["seed=00000.parquet", "seed=00001.parquet"]
    assert files[0].parent.parent.name == "algorithm=random_search"
    assert files[0].parent.parent.parent.name == "problem=himmelblau"
    row = pq.read_table(files[0]).to_pylist()[0]
    assert row["seed"] == 0 and row["package_version"] and row["git_commit"]
    assert json.loads(row["instance"])["name"] == "himmelblau"
    assert json.loads(row["config"])["budget"] == {"population": 60, "iterations": 15, "evaluations": None}
    assert row["evaluations"] == 60 * 16  # initial population + one batch per iteration
    X = np.array(row["final_X"]).reshape(-1, row["dim"])
    assert X.shape == (60, 2) and len(row["final_f"]) == 60
    assert len(row["history_best"]) == 15 and len(row["history_found"]) == 15
    assert np.all(np.diff(row["history_best"]) <= 0)  # greedy selection never worsens the best
    assert row["history_found"][-1] == row["found"] == row["found_paper"]


def test_rerun_resumes_without_redoing(tmp_path):
    run(compose_cfg(tmp_path, "seeds=2", "runner.workers=1"))
    first = {f: f.stat().st_mtime_ns for f in run_files(tmp_path)}
    run(compose_cfg(tmp_path, "seeds=3", "runner.workers=1"))
    files = run_files(tmp_path)
    assert len(files) == 3
    assert all(f.stat().st_mtime_ns == m for f, m in first.items())


def test_worker_count_does_not_change_numbers(tmp_path):
    run(compose_cfg(tmp_path / "one", "seeds=3", "runner.workers=1"))
    run(compose_cfg(tmp_path / "two", "seeds=3", "runner.workers=2"))
    one, two = run_files(tmp_path / "one"), run_files(tmp_path / "two")
    assert [f.name for f in one] == [f.name for f in two]
    for a, b in zip(one, two):
        ra, rb = pq.read_table(a).to_pylist()[0], pq.read_table(b).to_pylist()[0]
        assert ra["final_X"] == rb["final_X"] and ra["final_f"] == rb["final_f"]


def test_variants_do_not_collide(tmp_path):
    run(compose_cfg(tmp_path, "seeds=1", "runner.workers=1"))
    run(compose_cfg(tmp_path, "seeds=1", "runner.workers=1", "budget.iterations=5"))
    assert len({f.parent for f in run_files(tmp_path)}) == 2


def test_analyze_writes_table(tmp_path, capsys):
    run(compose_cfg(tmp_path, "seeds=2", "runner.workers=1"))
    assert analyze.main([str(tmp_path / "default")]) == 0
    md = (tmp_path / "default.summary.md").read_text()
    assert "PeakRatio" in md and "random_search" in md
    assert "SuccessRate" in (tmp_path / "default.summary.csv").read_text()
    assert not list((tmp_path / "default").glob("summary.*"))  # the folder stays a dataset


@pytest.mark.parametrize(
    ("override", "field"),
    [("budget.population=0", "budget.population"), ("seeds=-1", "seeds"), ("metrics.accuracy=nan", "metrics.accuracy")],
)
def test_bad_values_exit_before_work(tmp_path, override, field, capsys):
    with pytest.raises(SystemExit) as exc:
        run(compose_cfg(tmp_path, override))
    assert exc.value.code == 2
    assert field in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def test_cli_unknown_algorithm_lists_choices(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "rlns.cli.run", "algorithm=nope", f"runner.results_dir={tmp_path}"],
        capture_output=True, text=True,
    )
    assert out.returncode != 0
    assert "Available options in 'algorithm'" in out.stderr and "random_search" in out.stderr
    assert not any(tmp_path.iterdir())


def test_rows_written_before_a_column_was_added_stay_readable_resumable_and_countable(tmp_path, monkeypatch):
    from rlns.run import experiment
    from rlns.run import results
    from rlns.run.experiment import load_cell_rows
    from rlns.run.results import compact_problem, read_results

    run(compose_cfg(tmp_path, "seeds=2", "runner.workers=1"))  # two rows of today's schema
    old = {f: f.stat().st_mtime_ns for f in run_files(tmp_path)}
    # a later version adds a metric column: its rows carry it, the old ones do not
    monkeypatch.setattr(results, "ADDED_COLUMNS", [*results.ADDED_COLUMNS, ("spread", results._FLOAT)])
    monkeypatch.setattr(results, "ROW_SCHEMA", pa.schema([*results.ROW_SCHEMA, ("spread", results._FLOAT)]))
    monkeypatch.setattr(experiment, "write_run", lambda path, row: results.write_run(path, {**row, "spread": 0.25}))
    run(compose_cfg(tmp_path, "seeds=3", "runner.workers=1"))  # resumes over the old rows
    files = run_files(tmp_path)
    assert len(files) == 3 and all(f.stat().st_mtime_ns == m for f, m in old.items())
    assert "spread" not in pq.read_schema(files[0]).names and "spread" in pq.read_schema(files[2]).names
    table, bad = read_results(tmp_path / "default", ["seed", "spread", "found"])
    assert not bad
    assert sorted((r["seed"], r["spread"]) for r in table.to_pylist()) == [(0, None), (1, None), (2, 0.25)]
    assert len(load_cell_rows(files[0].parent, ["seed", "found"])) == 3  # counted
    assert compact_problem(files[0].parent.parent.parent) == (3, 3)  # compacted, nothing lost
    table, bad = read_results(tmp_path / "default", ["seed", "spread"])
    assert not bad and sorted(r["spread"] is None for r in table.to_pylist()) == [False, True, True]
