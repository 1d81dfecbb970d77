"""The runs behind the paper's tables, planned and carried out in this process (used by
:mod:`runners.reproduce`) instead of one ``rlns-run -m`` per experiment: an
:mod:`rlns.run.campaign` per experiment.

Same runs, less around them (issue 24: ``make reproduce-tables SCALE=quick`` spent about
as much CPU composing configs and waiting between cells as running them):

- each cell a table reads (:func:`runners.paper.experiment_cells`) is composed once, as
  ``rlns-run -m +experiment=<experiment> <scale overrides>`` composes its job
  (:func:`runners.paper.validated_cell`, shared with the tables and figures, which look the
  cells up by hash); Hydra's multirun composed every job twice, then the tables once more;
- cells shared by several tables (the RL column of Tables 7-8 and T_q2 = 0.8 of Table 9 are
  cells of Tables 5-6) have one folder: the later experiment finds their runs done;
- every pending run of an experiment goes to one process pool, submitted as soon as its
  cell is planned (:func:`rlns.run.campaign.run_cells`; the pool kept for the next experiment).

Each run is :func:`rlns.run.experiment.execute_run` on the :class:`rlns.run.experiment.Cell` that
``rlns-run`` would build, under the same cell lock and resume rule, so the files are the ones
``rlns-run`` writes, seed for seed (tests/test_reproduce_runs.py compares them).
"""

from __future__ import annotations

from pathlib import Path

from rich.console import Console

from rlns.run.campaign import Usage, run_cells
from runners.paper import experiment_cells, validated_cell

def run_experiment(experiment: str, scale: str, workers: int, console: Console, base: Path) -> Usage:
    """Run every pending run of the cells ``experiment``'s tables read at ``scale`` on
    ``workers`` processes; a relative ``runner.results_dir`` is taken from ``base`` (the
    checkout: rlns-run ran there). Returns what it cost."""
    configs = (validated_cell(experiment, scale, tuple(overrides)) for overrides in experiment_cells(experiment, scale))
    return run_cells(experiment, configs, workers, console, base)
