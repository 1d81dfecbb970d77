"""The paper's figures (rlns/report/paper_figures.py, which runners/figures.py writes) drawn from synthetic result files: counts
get integer ticks, fig. 7 a legend, fig. 4 its 1e-8 floor labelled. The functions return
the matplotlib figures, so what is asserted is what is drawn."""

from __future__ import annotations

import numpy as np
import pandas as pd

from rlns.report import paper_figures as figures
from rlns.report.analysis import load_runs
from rlns.run.results import run_dir, run_path, write_run

HASH = "0123456789"


def row(problem: str, seed: int, best: list[float]) -> dict:
    return {
        "experiment": "quick", "problem": problem, "algorithm": "ssa_rlns", "cfg_hash": HASH, "seed": seed,
        "population": 10, "iterations": len(best), "evaluations": 10, "nonfinite_evaluations": 0, "runtime_s": 0.1,
        "n_global": 2, "found": seed % 3, "found_paper": 0, "found_cec2013": 0, "accuracy": 0.1, "radius": 1.0,
        "metric_method": "paper", "instance": "{}", "config": "{}", "package_version": "t", "git_commit": "t",
        "started_at": "", "dim": 1, "final_X": [0.0], "final_f": [0.0], "history_best": best,
        "history_found": [0] * (len(best) - 1) + [seed % 3],
    }


def test_counts_have_integer_ticks():
    runs = pd.DataFrame({"problem": "cec2015_f1", "cfg_hash": HASH, "found": [0, 1, 2, 1]})
    ax = figures.boxplots(runs, {("SSA-RLNS", f"cec2015_f{i}"): HASH for i in range(1, 11)})["fig5_boxplots"].axes[0]
    ticks = [t for t in ax.get_yticks() if ax.get_ylim()[0] <= t <= ax.get_ylim()[1]]
    assert len(ticks) >= 2 and all(float(t).is_integer() for t in ticks), ticks


def test_convergence_labels_its_floor(tmp_path):
    f_star = figures.catalogue.get_problem("cec2015_f1").f_star
    for seed in range(2):  # the last values reach f*: drawn on the floor
        write_run(run_path(run_dir(tmp_path, "quick", "cec2015_f1", "ssa_rlns", HASH), seed), row("cec2015_f1", seed, [f_star + 10.0, f_star + 1.0, f_star]))
    runs, _ = load_runs(tmp_path / "quick", ["problem", "cfg_hash", "history_best", "history_found"])
    fig = figures.convergence(runs, {("SSA-RLNS", "cec2015_f1"): HASH})
    top = fig.axes[0]
    assert np.isclose(top.lines[0].get_ydata()[-1], figures.FLOOR)
    assert any(np.allclose(line.get_ydata(), figures.FLOOR) for line in top.lines[1:])  # the floor line
    assert any("floor 1e-08" in t.get_text() for t in top.texts) and "floor 1e-08" in top.get_ylabel()
    bottom = fig.axes[4]
    visible = [t for t in bottom.get_yticks() if bottom.get_ylim()[0] <= t <= bottom.get_ylim()[1]]
    assert visible == [0.0, 1.0], visible  # a mean count below 1 still gets the integer ticks 0 and 1


def test_snapshots_have_a_legend():
    fig = figures.snapshots(population=50)
    legend = fig.axes[0].get_legend()
    assert legend is not None
    assert [t.get_text() for t in legend.get_texts()] == ["population (50)", "global optima"]
