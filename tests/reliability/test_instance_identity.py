"""The resolved data instance is part of a cell's identity (issue: silent reuse of
generated-fallback rows after the official data was configured)."""

from __future__ import annotations

import json
import os

import pyarrow.parquet as pq

from tests.reliability.helpers import rlns_run, rows_by_seed, run_files

CELL = ["algorithm=pso", "problem=cec2015_f2", "seeds=2", "budget.population=100", "budget.iterations=30", "runner.workers=1"]


def _run(results, env):
    return rlns_run(results, *CELL, env=env)


def test_configuring_the_data_after_a_fallback_run_gives_official_rows(tmp_path, cec_data_dir):
    without = {k: v for k, v in os.environ.items() if k != "RLNS_CEC2015_DATA"}
    first = _run(tmp_path, without)
    assert first.returncode == 0, first.stderr
    assert "FALLING BACK" in first.stderr
    fallback = {json.loads(r["instance"])["kind"] for r in rows_by_seed(tmp_path).values()}
    assert fallback == {"generated"}

    second = _run(tmp_path, {**without, "RLNS_CEC2015_DATA": str(cec_data_dir)})
    assert second.returncode == 0, second.stderr
    files = run_files(tmp_path)
    assert len(files) == 4, "the official cell is new: two more runs, the fallback rows kept"
    kinds = {}
    for path in files:
        kind = json.loads(pq.read_table(path).to_pylist()[0]["instance"])["kind"]
        kinds.setdefault(path.parent.name, []).append(kind)
    assert sorted(kinds.values()) == [["generated", "generated"], ["official", "official"]], kinds


def test_a_rerun_on_the_same_instance_reuses_its_rows(tmp_path, cec_data_dir):
    env = {**os.environ, "RLNS_CEC2015_DATA": str(cec_data_dir)}
    assert _run(tmp_path, env).returncode == 0
    before = {p: p.stat().st_mtime_ns for p in run_files(tmp_path)}
    assert _run(tmp_path, env).returncode == 0
    assert {p: p.stat().st_mtime_ns for p in run_files(tmp_path)} == before
