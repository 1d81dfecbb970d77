"""What the tables say, through the real commands: a sweep is tabulated by the parameters
that differ (and summary.csv has them as columns), several experiments are kept apart, IK
cells show their solution counts, and rows of different data instances are never pooled:
each table states its instance and a mixed cell is named with its files."""

from __future__ import annotations

import csv
import json
import os
import subprocess

import pyarrow as pa
import pyarrow.parquet as pq

from tests.reliability import helpers
from tests.reliability.helpers import rlns_run, run_files

FAST = ["budget.population=50", "budget.iterations=3", "seeds=2", "runner.workers=1"]


def analyze(folder) -> subprocess.CompletedProcess:
    env = {**os.environ, "COLUMNS": "400"}  # a wide terminal: labels are not wrapped
    return helpers.analyze(folder, env=env)


def summary_rows(folder) -> list[dict]:
    with open(folder.resolve().with_name(f"{folder.name}.summary.csv")) as fh:
        return list(csv.DictReader(fh))


def test_a_sweep_is_tabulated_by_what_differs(tmp_path):
    results = tmp_path / "results"
    out = rlns_run(results, "-m", "algorithm=eo_rlns", "problem=himmelblau", "algorithm.t_q2=0.2,0.8", *FAST, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    out = analyze(results / "default")
    assert out.returncode == 0, out.stderr
    assert "EO-RLNS t_q2=0.2" in out.stdout and "EO-RLNS t_q2=0.8" in out.stdout
    rows = summary_rows(results / "default")
    assert sorted(r["algorithm.t_q2"] for r in rows) == ["0.2", "0.8"]
    assert sorted(r["label"] for r in rows) == ["EO-RLNS t_q2=0.2", "EO-RLNS t_q2=0.8"]
    assert not any(r["cfg_hash"] in out.stdout.split("Criteria")[1].split("\n")[0] for r in rows)


def test_several_experiments_are_grouped_not_deduplicated(tmp_path):
    results = tmp_path / "results"
    for name in ("first", "second"):  # the same cell (same cfg hash) in two experiments
        out = rlns_run(results, "algorithm=pso", "problem=himmelblau", f"experiment_name={name}", *FAST, cwd=tmp_path)
        assert out.returncode == 0, out.stderr
    out = analyze(results)
    assert out.returncode == 0, out.stderr
    assert "first: PSO" in out.stdout and "second: PSO" in out.stdout
    rows = summary_rows(results)
    assert sorted((r["experiment"], r["runs"]) for r in rows) == [("first", "2"), ("second", "2")]
    assert len({r["cfg_hash"] for r in rows}) == 1


def test_ik_cells_show_raw_and_refined_counts(tmp_path):
    results = tmp_path / "results"
    cell = ["algorithm=random_search", "problem=puma560_ik", "problem.pose_seed=0", "budget.population=200", "budget.iterations=3", "seeds=2", "runner.workers=1"]
    out = rlns_run(results, *cell, cwd=tmp_path, env={**os.environ, "COLUMNS": "200"})
    assert out.returncode == 0, out.stderr
    rows = [pq.read_table(p).to_pylist()[0] for p in run_files(results)]
    raw, refined = [r["ik_raw_count"] for r in rows], [r["ik_refined_count"] for r in rows]
    assert "raw" in out.stdout and "refined" in out.stdout and " - " not in out.stdout
    for r in rows:  # each seed's line shows its two counts
        assert any(line.split("│")[1:4] and [c.strip() for c in line.split("│")[1:4]] == [str(r["seed"]), str(r["ik_raw_count"]), str(r["ik_refined_count"])] for line in out.stdout.splitlines()), out.stdout
    out = analyze(results / "default")
    assert out.returncode == 0, out.stderr
    assert "RawSolutions" in out.stdout and "RefinedSolutions" in out.stdout and "PeakRatio" not in out.stdout
    (row,) = summary_rows(results / "default")
    assert float(row["RawSolutions"]) == sum(raw) / 2 and float(row["RefinedSolutions"]) == sum(refined) / 2


CEC = ["algorithm=pso", "problem=cec2015_f2", "budget.population=50", "budget.iterations=5", "seeds=2", "runner.workers=1"]


def test_fallback_rows_are_reported_as_their_own_instance(tmp_path, cec_data_dir):
    results = tmp_path / "results"
    without = {k: v for k, v in os.environ.items() if k != "RLNS_CEC2015_DATA"}
    assert rlns_run(results, *CEC, cwd=tmp_path, env=without).returncode == 0  # generated fallback
    assert rlns_run(results, *CEC, cwd=tmp_path).returncode == 0  # official data: a cell of its own
    out = analyze(results / "default")
    assert out.returncode == 0, out.stderr
    assert "PSO [generated instance_seed=0]" in out.stdout and "PSO [official]" in out.stdout
    md = results.joinpath("default.summary.md").read_text()
    assert "instance: " in md and "official (cec2015_f2)" in md and "generated instance_seed=0 (cec2015_f2)" in md
    rows = summary_rows(results / "default")
    assert sorted(r["instance"].split(" ")[0] for r in rows) == ["generated", "official"]


def test_one_cell_with_rows_of_two_instances_is_not_pooled(tmp_path, cec_data_dir):
    """Files written before the instance was part of the cell hash: one cell folder holds
    fallback rows (seeds 0-1) and official rows (seeds 2-3), as the old runner left them."""
    results = tmp_path / "results"
    without = {k: v for k, v in os.environ.items() if k != "RLNS_CEC2015_DATA"}
    assert rlns_run(results, *CEC, cwd=tmp_path, env=without).returncode == 0
    (generated_cell,) = {p.parent for p in run_files(results)}
    assert rlns_run(results, *CEC, "seed_start=2", cwd=tmp_path).returncode == 0
    for path in [p for p in run_files(results) if p.parent != generated_cell]:
        table = pq.read_table(path)
        i = table.schema.get_field_index("cfg_hash")
        table = table.set_column(i, "cfg_hash", pa.array([generated_cell.name.split("=")[1]]))
        pq.write_table(table, generated_cell / path.name)
        path.unlink()
    out = analyze(results / "default")
    assert out.returncode == 1, out.stdout + out.stderr
    message = " ".join(out.stderr.split())
    assert "2 data instances" in message and "never pooled" in message
    assert f"generated instance_seed=0: {generated_cell / 'seed=00000.parquet'}" in message
    assert "official sha256:" in message and str(generated_cell / "seed=00003.parquet") in message
    rows = summary_rows(results / "default")
    assert sorted((r["instance"].split(" ")[0], r["runs"]) for r in rows) == [("generated", "2"), ("official", "2")]
    assert "PSO [generated instance_seed=0]" in out.stdout and "PSO [official]" in out.stdout
    json.loads(pq.read_table(generated_cell / "seed=00000.parquet").to_pylist()[0]["instance"])  # files untouched
