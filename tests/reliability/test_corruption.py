"""A truncated or foreign parquet file in a results folder is detected by rlns-analyze and
by the resume logic, reported by path, never counted and never overwritten."""

from __future__ import annotations

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from tests.reliability.helpers import analyze, rlns_run, run_files


FAST = ["algorithm=random_search", "problem=himmelblau", "budget.population=40", "budget.iterations=3", "runner.workers=1"]


def truncate(path):
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def foreign(path):
    pq.write_table(pa.table({"x": [1, 2, 3]}), path)


@pytest.mark.parametrize("damage", [truncate, foreign], ids=["truncated", "foreign"])
def test_damaged_file_reported_not_counted_not_overwritten(tmp_path, damage):
    results = tmp_path / "results"
    assert rlns_run(results, *FAST, "seeds=3").returncode == 0
    victim = run_files(results)[1]
    damage(victim)
    damaged_bytes = victim.read_bytes()

    rerun = rlns_run(results, *FAST, "seeds=3")
    assert rerun.returncode == 3
    assert str(victim) in rerun.stderr and "not overwritten" in rerun.stderr
    assert victim.read_bytes() == damaged_bytes

    out = analyze(results / "default")
    assert out.returncode == 1
    assert str(victim) in out.stderr
    # the damaged run is not counted; the title may wrap (a longer folder under pytest -n), centred lines padded
    assert "(2 runs" in " ".join(out.stdout.split())
    assert victim.read_bytes() == damaged_bytes
