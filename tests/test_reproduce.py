"""The reproduction's table builders on synthetic result rows: criteria, the paper's value
beside ours, the difference, and cells that have no runs."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from rlns.run import campaign
from runners import reproduce

from runners.paper import IK_COLUMNS, TABLES, cell_hash
from runners.reproduce import build_cec_table, build_ik_table, markdown, paper_values


def test_cec_table_puts_ours_beside_the_paper_and_subtracts():
    spec = next(s for s in TABLES if s.number == 5)
    h, _ = cell_hash(spec.experiment, "quick", ["problem=cec2015_f3", "algorithm=ssa_rlns"])
    found = np.array([32, 16, 8, 0])  # peak ratio (32 + 16 + 8) / (32 * 4) = 0.4375, success 1/4
    runs = pd.DataFrame(
        {"problem": "cec2015_f3", "cfg_hash": h, "n_global": 32, "found": found, "runtime_s": [1.0, 2.0, 3.0, 4.0],
         "evaluations": [201000, 201000, 200000, 198000]}
    )
    table, budget, used = build_cec_table(spec, runs, "quick", paper_values())
    assert budget["population"] == 200 and len(used) == 4
    cell = table[(table.function == "F3") & (table.column == "SSA-RLNS")].set_index("criterion")
    assert cell.loc["PeakRatio", "ours"] == 0.4375
    assert cell.loc["SuccessRate", "ours"] == 0.25
    assert cell.loc["ANOF", "ours"] == 14.0 and cell.loc["MeanRunTime", "ours"] == 2.5
    assert cell.loc["MeanEvaluations", "ours"] == 200000.0 and np.isnan(cell.loc["MeanEvaluations", "paper"])
    assert cell.loc["PeakRatio", "paper"] == 0.58  # Table 5, F3, SSA-RLNS
    assert np.isclose(cell.loc["PeakRatio", "diff"], 0.4375 - 0.58)
    # a cell without runs is reported as empty, not as zero
    other = table[(table.function == "F3") & (table.column == "CDE")]
    assert (other.runs == 0).all() and other.ours.isna().all()
    text = markdown(table, "Table 5", ["scale quick"])
    assert "0.4375 (0.5800; -0.1425)" in text


def test_ik_table_reports_raw_and_refined_counts_and_the_control_without_a_paper_value():
    hashes = {a: [cell_hash("table11", "quick", [f"algorithm={a}", f"problem.pose_seed={p}"])[0] for p in range(6)] for a in ("ssa_rlns", "random_search")}
    runs = pd.DataFrame(
        {
            "cfg_hash": hashes["ssa_rlns"] + hashes["random_search"],
            "ik_raw_count": [8, 8, 6, 8, 8, 4] + [0] * 6,
            "ik_refined_count": [8] * 6 + [0, 1, 0, 0, 0, 0],
        }
    )
    table, budget, _ = build_ik_table(runs, "quick", paper_values())
    assert budget["poses"] == 6
    get = table.set_index(["column", "criterion"])
    assert get.loc[("SSA-RLNS (raw)", "Ave"), "ours"] == 7.0
    assert get.loc[("SSA-RLNS (raw)", "Worst"), "ours"] == 4 and get.loc[("SSA-RLNS (refined)", "Median"), "ours"] == 8
    assert get.loc[("SSA-RLNS (raw)", "Ave"), "paper"] == 6.033
    assert get.loc[("Random search (control) (refined)", "Best"), "ours"] == 1
    assert np.isnan(get.loc[("Random search (control) (refined)", "Ave"), "paper"])


def test_every_column_of_every_table_selects_its_own_cell():
    # each column's overrides compose and validate in its experiment, and no two columns
    # of a table (nor two poses of Table 11) share a cell: a shared hash would count runs twice
    for spec in TABLES:
        hashes = {label: cell_hash(spec.experiment, "quick", [f"problem={spec.problems[0]}", *ov])[0] for label, ov in spec.columns.items()}
        assert len(set(hashes.values())) == len(spec.columns), (spec.number, hashes)
    ik = {(a, pose): cell_hash("table11", "quick", [f"algorithm={a}", f"problem.pose_seed={pose}"])[0] for a in IK_COLUMNS.values() for pose in (0, 1)}
    assert len(set(ik.values())) == len(ik)


def test_reproduction_refuses_a_dirty_tree_unless_allowed(monkeypatch):
    started = []
    monkeypatch.setattr(reproduce, "provenance", lambda: {"git_commit": "abc123-dirty", "package_version": "0"})
    monkeypatch.setattr(reproduce, "run_experiment", lambda *a: started.append(a[0]) or (_ for _ in ()).throw(SystemExit(7)))
    assert reproduce.main(["--scale", "quick", "--tables", "9"]) == 2
    assert started == []  # refused before any run
    with pytest.raises(SystemExit):
        reproduce.main(["--scale", "quick", "--tables", "9", "--allow-dirty"])
    assert started == ["table9"]


def test_an_interrupted_reproduction_says_how_to_resume(monkeypatch, capsys):
    def interrupted(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(reproduce, "provenance", lambda: {"git_commit": "abc123", "package_version": "0"})
    monkeypatch.setattr(reproduce, "run_experiment", interrupted)
    assert reproduce.main(["--scale", "quick", "--tables", "9"]) == 130  # as rlns-run, no traceback
    assert "rerun the same command to resume" in capsys.readouterr().out


def test_a_portable_reproduction_restarts_with_the_pins_and_never_runs_without_them(monkeypatch, capsys):
    # RLNS_PORTABLE=1: restarted with the pins (the exec recorded here); a process without
    # them (the restart faked) stops with one error before any run (in-process: --workers 1)
    from rlns.run.platform import PORTABLE_ENV, PORTABLE_FLAG

    restarts = []
    monkeypatch.setattr(reproduce, "exec_portable", restarts.append)
    monkeypatch.setattr(reproduce, "provenance", lambda: {"git_commit": "abc123", "package_version": "0"})
    monkeypatch.setattr(campaign, "timed_run", lambda *a: pytest.fail("a run started without the pins"))
    monkeypatch.setenv(PORTABLE_FLAG, "1")
    monkeypatch.delenv(next(iter(PORTABLE_ENV)), raising=False)
    argv = ["--scale", "quick", "--tables", "9", "--workers", "1"]
    assert reproduce.main(argv) == 2
    assert restarts == [["-m", "runners.reproduce", *argv]]
    assert "runner.portable: runner.portable=true needs a process started with" in capsys.readouterr().out
