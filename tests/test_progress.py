"""Progress within runs (rlns/run/progress.py, issue 40 item 5): the evaluations of the runs
still going reach the runner, summed over the pool's workers, and without a terminal the
runner prints them as a line at each interval (30 s; shortened here)."""

from __future__ import annotations

import re

import pytest
from hydra import compose, initialize_config_dir

import rlns.config.validation  # noqa: F401  (registers run_schema, which compose needs)
from rlns.run import progress
from rlns.cli.run import CONF_DIR, run


@pytest.mark.parametrize("workers", [1, 2])
def test_the_runner_reports_evaluations_within_runs_summed_over_its_workers(cec2013_data_dir, tmp_path, monkeypatch, capsys, workers):
    monkeypatch.setattr(progress, "LOG_EVERY", 0.05)  # capsys is no terminal: log lines, not the bar
    monkeypatch.setattr(progress, "REFRESH", 0.02)  # a warm machine runs the cell in about a second
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=[
            "+experiment=cec2013", "algorithm=cde", "problem.function=6", "seeds=2", "budget.evaluations=60000",
            f"runner.workers={workers}", f"runner.results_dir={tmp_path}"])  # fmt: skip
    run(cfg)
    lines = re.findall(r"cde on cec2013_f6: (\d)/2 runs, (\d+)% of 120,000 evaluations, [\d:]+ elapsed", capsys.readouterr().err)
    assert lines, "no progress line"
    within = [int(pct) for runs, pct in lines if runs == "0"]
    assert any(0 < pct < 100 for pct in within), lines  # evaluations counted before any run ended
    percents = [int(pct) for _, pct in lines]
    assert percents == sorted(percents)  # never backwards
