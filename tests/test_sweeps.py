"""A key given on the command line replaces the experiment's own sweep of that key
(conf/experiment/*.yaml hydra.sweeper.params) instead of being crossed with it (issue 24).

Jobs are counted the way Hydra's basic sweeper makes them (its ``split_arguments`` over the
experiment's params followed by the command line, as ``BasicSweeper.sweep`` concatenates
them), and once end to end by the job folders a multirun leaves under ``.sweeps/``.
"""

from __future__ import annotations

import subprocess
import sys

import pytest
from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.override_parser.overrides_parser import OverridesParser
from omegaconf import OmegaConf

from rlns import catalogue
from rlns.cli.overrides import prepare
from rlns.cli.run import override_keys

from tests.conftest import ROOT


def jobs(experiment: str, args: list[str]) -> list[list[str]]:
    """The jobs ``rlns-run -m +experiment=<experiment> <args>`` launches."""
    prepared = prepare([f"+experiment={experiment}", *args], catalogue.CONF_DIR, override_keys())
    params = OmegaConf.load(catalogue.CONF_DIR / "experiment" / f"{experiment}.yaml").hydra.sweeper.params
    overrides = OverridesParser.create().parse_overrides([f"{k}={v}" for k, v in params.items()] + prepared)
    (batch,) = BasicSweeper.split_arguments(overrides, None)
    return batch


@pytest.mark.parametrize(
    "experiment, args, expected",
    [
        ("cec2013", ["algorithm=ssa_rlns", "problem.function=1,2,3"], 3),
        ("cec2013", ["algorithm=ssa_rlns", "problem.function=1"], 1),
        ("cec2013", ["algorithm=ssa_rlns,cde", "problem.function=1,2,3"], 6),
        ("cec2013", ["algorithm=ssa_rlns"], 20),  # the experiment's own sweep still applies
        ("table11", ["problem.pose_seed=range(6)"], 36),  # runners/reproduce.py, SCALE=quick
        ("table11", ["algorithm=cde", "problem.pose_seed=range(6)"], 6),
    ],
)
def test_a_command_line_key_replaces_the_experiments_sweep_of_it(experiment, args, expected):
    batch = jobs(experiment, args)
    assert len(batch) == expected
    assert len({tuple(sorted(job)) for job in batch}) == expected  # every job a distinct run


def test_an_unswept_algorithm_key_still_reaches_validation_as_set_or_add():
    # (the ++ form lets an unknown key be named by validation, not by Hydra)
    assert prepare(["+experiment=cec2013", "algorithm.t_q2=0.5"], catalogue.CONF_DIR, override_keys())[1] == "++algorithm.t_q2=0.5"


def test_a_multirun_launches_one_job_per_distinct_run(tmp_path):
    out = subprocess.run(
        [
            sys.executable, "-m", "rlns.cli.run", "-m", "+experiment=table11", "algorithm=random_search",
            "problem.pose_seed=range(2)", "budget.population=20", "budget.iterations=2", "runner.workers=1",
            "runner.progress=false", f"runner.results_dir={tmp_path}",
        ],
        capture_output=True, text=True, cwd=ROOT,
    )
    assert out.returncode == 0, out.stderr
    assert sorted(p.name for p in (tmp_path / ".sweeps" / "paper").iterdir() if p.is_dir()) == ["0", "1"]  # was 60 jobs
    assert not [p.name for p in (tmp_path / "paper").iterdir() if not p.name.startswith("problem=")]  # run files only
    assert "reused" not in out.stdout + out.stderr
