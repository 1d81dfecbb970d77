"""rlns-analyze compact merges per-run files into one file per problem without losing a
row; analysis and resumption read compacted and per-run files alike."""

from __future__ import annotations

import pyarrow.parquet as pq

from rlns.cli import analyze
from rlns.report.analysis import load_runs
from tests.reliability.helpers import rlns_run, run_files

FAST = ["algorithm=random_search", "budget.population=30", "budget.iterations=3", "runner.workers=1"]


def test_compact_keeps_every_row_and_resume_skips_compacted(tmp_path):
    for problem in ["himmelblau", "faulty_sphere"]:
        assert rlns_run(tmp_path, *FAST, f"problem={problem}", "seeds=3").returncode == 0
    before, _ = load_runs(tmp_path / "default")
    assert analyze.main(["compact", str(tmp_path / "default")]) == 0
    files = run_files(tmp_path)
    assert [f.name for f in files] == ["compacted.parquet"] * 2
    assert sum(pq.read_metadata(f).num_rows for f in files) == 6
    after, bad = load_runs(tmp_path / "default")
    assert not bad
    key = ["problem", "seed"]
    assert before.sort_values(key).reset_index(drop=True).equals(after.sort_values(key).reset_index(drop=True))

    # a rerun with more seeds adds only the new ones; compacting again merges them
    assert rlns_run(tmp_path, *FAST, "problem=himmelblau", "seeds=4").returncode == 0
    singles = [f for f in run_files(tmp_path) if f.name != "compacted.parquet"]
    assert [f.name for f in singles] == ["seed=00003.parquet"]
    assert analyze.main(["compact", str(tmp_path / "default")]) == 0
    runs, _ = load_runs(tmp_path / "default")
    assert len(runs) == 7 and not runs.duplicated(["problem", "algorithm", "cfg_hash", "seed"]).any()


def test_duplicates_from_interrupted_compaction_counted_once(tmp_path):
    assert rlns_run(tmp_path, *FAST, "problem=himmelblau", "seeds=2").returncode == 0
    single = run_files(tmp_path)[0]
    saved = single.read_bytes()
    assert analyze.main(["compact", str(tmp_path / "default")]) == 0
    single.write_bytes(saved)  # as if compaction died before deleting the per-run files
    runs, bad = load_runs(tmp_path / "default")
    assert not bad and len(runs) == 2
