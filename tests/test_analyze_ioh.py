"""``rlns-analyze RESULTS --export ioh`` (rlns/report/ioh.py, issue 40 "Interop"): real runs
exported, the files laid out as the ``ioh`` package's own Analyzer logger lays them out (that
layout checked against ioh itself where it is installed), and read back by that layout to
the rows' values."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rlns.cli import analyze as analyze_cli
from rlns.report.analysis import load_runs
from rlns.report.ioh import trajectory
from tests.test_league import _run_cells


def read_dat(path):
    """The runs of an IOHprofiler .dat file: a header line opens each run."""
    runs = []
    for line in path.read_text().splitlines():
        if line == "evaluations raw_y":
            runs.append([])
        else:
            e, y = line.split()
            runs[-1].append((int(e), float(y)))
    return runs


# The keys of the meta-file ioh 0.4.2's Analyzer logger writes, by level (checked against ioh
# itself below, where it is installed: the test extra).
META_KEYS = ["version", "suite", "function_id", "function_name", "maximization", "algorithm", "attributes", "scenarios"]
SCENARIO_KEYS, RUN_KEYS, BEST_KEYS = ["dimension", "path", "runs"], ["instance", "evals", "best"], ["evals", "y", "x"]


def test_the_layout_is_the_one_iohs_own_logger_writes(tmp_path):
    ioh = pytest.importorskip("ioh")
    ioh.wrap_problem(lambda x: float(np.sum(np.square(x))), "ref_problem", ioh.ProblemClass.REAL, 2, lb=-5, ub=5)
    problem = ioh.get_problem("ref_problem", 1, 2)
    logger = ioh.logger.Analyzer(root=str(tmp_path), folder_name="ref", algorithm_name="rs", algorithm_info="")
    problem.attach_logger(logger)
    rng = np.random.default_rng(0)
    for _ in range(2):
        for _ in range(20):
            problem(rng.uniform(-5, 5, 2))
        problem.reset()
    logger.close()
    (meta_path,) = (tmp_path / "ref").glob("IOHprofiler_f*.json")
    meta = json.loads(meta_path.read_text())
    fid = meta["function_id"]
    assert meta_path.name == f"IOHprofiler_f{fid}_ref_problem.json" and list(meta) == META_KEYS
    assert meta["attributes"] == ["evaluations", "raw_y"] and meta["maximization"] is False
    (scenario,) = meta["scenarios"]
    assert list(scenario) == SCENARIO_KEYS and scenario["path"] == f"data_f{fid}_ref_problem/IOHprofiler_f{fid}_DIM2.dat"
    assert [list(run) for run in scenario["runs"]] == [RUN_KEYS] * 2 and list(scenario["runs"][0]["best"]) == BEST_KEYS
    runs = read_dat(meta_path.parent / scenario["path"])
    assert len(runs) == 2 and all(run[0][0] == 1 and run[-1][0] == 20 for run in runs)  # the first and last evaluations


def test_trajectory_puts_iteration_i_of_L_at_evaluations_i_plus_1_over_L():
    assert trajectory(100, [5.0, 5.0, 3.0, 3.0, 1.0], None) == [(20, 5.0), (60, 3.0), (100, 1.0)]
    assert trajectory(10, [5.0, 4.0, 4.0, 4.0], None) == [(2, 5.0), (5, 4.0), (10, 4.0)]  # the last line at the total
    assert trajectory(30, [], [np.inf, 2.5, 7.0]) == [(30, 2.5)]  # no history: the best finite final value
    assert trajectory(30, [], [np.inf]) == []
    assert trajectory(30, [np.inf, np.nan], [4.0]) == [(30, 4.0)]  # no finite history: as without one


def test_export_ioh_is_laid_out_as_iohs_logger_and_reads_back_to_the_rows(cec2013_data_dir, tmp_path, capsys):
    results = tmp_path / "results"
    _run_cells(results, "mine", ["random_search", "cde"], [1, 6], "runner.record_history=true")
    assert analyze_cli.main([str(results / "mine"), "--no-write", "--export", "ioh"]) == 0
    assert sorted(p.name for p in results.iterdir()) == ["mine", "mine.ioh"]  # --no-write: no tables, no figures
    out = results / "mine.ioh"
    assert f"wrote 8 IOHprofiler files under {out}" in " ".join(capsys.readouterr().out.split())
    assert sorted(p.name for p in out.iterdir()) == ["CDE", "random_search"]
    rows, _ = load_runs(results / "mine", ["problem", "algorithm", "seed", "dim", "evaluations", "history_best"])
    for folder, algorithm in (("CDE", "cde"), ("random_search", "random_search")):
        metas = sorted((out / folder).glob("IOHprofiler_f*.json"))
        assert [m.name for m in metas] == ["IOHprofiler_f1_cec2013_f1.json", "IOHprofiler_f6_cec2013_f6.json"]
        for meta_path, (fid, dim) in zip(metas, ((1, 1), (6, 2))):  # F1 is 1-D, F6 2-D
            meta = json.loads(meta_path.read_text())
            # the keys ioh's own logger writes, at every level
            assert list(meta) == META_KEYS and meta["attributes"] == ["evaluations", "raw_y"]
            (scenario,) = meta["scenarios"]
            assert list(scenario) == SCENARIO_KEYS
            assert all(list(run) == RUN_KEYS and list(run["best"]) == BEST_KEYS for run in scenario["runs"])
            assert (meta["function_id"], meta["function_name"], meta["suite"], meta["maximization"]) == (fid, f"cec2013_f{fid}", "cec2013", False)
            mine = rows[(rows.algorithm == algorithm) & (rows.problem == f"cec2013_f{fid}")].sort_values("seed")
            assert scenario["dimension"] == int(mine["dim"].iloc[0]) == dim
            assert scenario["path"] == f"data_f{fid}_cec2013_f{fid}/IOHprofiler_f{fid}_DIM{dim}.dat"  # ioh's naming
            runs = read_dat(meta_path.parent / scenario["path"])
            assert len(runs) == len(scenario["runs"]) == len(mine) == 3
            for lines, run, (_, row) in zip(runs, scenario["runs"], mine.iterrows()):
                e, y = np.array(lines).T
                assert np.all(np.diff(e) > 0) and np.all(np.diff(y) <= 0)  # raw best value, minimised
                assert e[-1] == run["evals"] == row["evaluations"]
                assert y[-1] == pytest.approx(min(row["history_best"]), rel=1e-9) == run["best"]["y"]
                assert len(lines) >= 2  # the runs improve after their first iteration
    assert {p.suffix for p in out.rglob("*") if p.is_file()} == {".json", ".dat"}
    assert not list(out.rglob(".tmp-*"))  # written through temporary files and renames
