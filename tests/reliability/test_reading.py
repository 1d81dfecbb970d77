"""An experiment folder is a plain parquet dataset: the documented one-liners (docs/results.md)
read what rlns-run wrote, in a fresh interpreter, with the same rows rlns reads; files of
the previous layout (partition columns as plain strings) stay readable by rlns."""

from __future__ import annotations

import json
import subprocess
import sys

import pyarrow as pa
import pyarrow.parquet as pq

from tests.conftest import require_extra
from tests.reliability.helpers import analyze, rlns_run, run_files

SMALL = ["problem=himmelblau", "budget.population=20", "budget.iterations=3", "seeds=2", "runner.workers=1"]
ONE_LINERS = {
    "pandas": 'import pandas as pd; runs = pd.read_parquet("{folder}")',
    "pyarrow": 'import pyarrow.parquet as pq; runs = pq.read_table("{folder}").to_pandas()',
    "duckdb": "import duckdb; runs = duckdb.sql(\"SELECT * FROM read_parquet('{folder}/**/*.parquet', union_by_name=true)\").df()",
    "rlns": 'import rlns; runs = rlns.load_results("{folder}")',
}


def read_in_subprocess(line: str, folder) -> list[dict]:
    code = line.format(folder=folder) + (
        "; import json; print(json.dumps(sorted([[str(r['problem']), str(r['algorithm']), r['cfg_hash'], int(r['seed'])]"
        " for r in runs.to_dict('records')])))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def test_one_liners_read_the_experiment_folder(tmp_path):
    require_extra("duckdb", "test")
    results = tmp_path / "results"
    for algorithm in ("pso", "random_search"):
        out = rlns_run(results, f"algorithm={algorithm}", *SMALL, cwd=tmp_path)
        assert out.returncode == 0, out.stderr
    assert analyze(results / "default").returncode == 0
    expected = sorted(
        [str(r["problem"]), str(r["algorithm"]), r["cfg_hash"], r["seed"]]
        for r in (pq.read_table(p).to_pylist()[0] for p in run_files(results / "default"))
    )
    assert len(expected) == 4 and {e[1] for e in expected} == {"pso", "random_search"}
    for name, line in ONE_LINERS.items():
        assert read_in_subprocess(line, results / "default") == expected, name
    # summaries and figures sit beside the dataset, never inside it
    figures = [f"default.{kind}.{ext}" for kind in ("convergence", "peak_ratio") for ext in ("png", "svg")]
    assert sorted(p.name for p in results.iterdir()) == sorted(["default", "default.summary.csv", "default.summary.md", *figures])


def test_files_of_the_previous_layout_stay_readable(tmp_path):
    results = tmp_path / "results"
    assert rlns_run(results, "algorithm=pso", *SMALL, cwd=tmp_path).returncode == 0
    for path in run_files(results):  # as written before: problem and algorithm plain strings
        table = pq.read_table(path)
        for name in ("problem", "algorithm"):
            table = table.set_column(table.schema.get_field_index(name), name, table[name].cast(pa.string()))
        pq.write_table(table.replace_schema_metadata(table.schema.metadata), path)
        assert pq.read_schema(path).field("problem").type == pa.string()
    rows = read_in_subprocess(ONE_LINERS["rlns"], results / "default")
    assert [r[3] for r in rows] == [0, 1] and {r[0] for r in rows} == {"himmelblau"}
    # rerun the same command: the old files are reused as they are, and analysed
    before = {p: p.read_bytes() for p in run_files(results)}
    out = rlns_run(results, "algorithm=pso", *SMALL, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert {p: p.read_bytes() for p in run_files(results)} == before
    out = analyze(results / "default")
    assert out.returncode == 0 and "PSO" in out.stdout, out.stderr
