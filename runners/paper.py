"""The paper's experiments as data: which cells make each table, at which scale.

Read by the reproduction (:mod:`runners.reproduce`, which runs them and writes the tables)
and by the figures (:mod:`runners.figures`); neither imports the other for it.

- ``SCALES``: ``paper`` (population 1000, 500 iterations, 300 for IK, 30 seeds) and
  ``quick`` (a few minutes), as overrides of ``conf/experiment/*.yaml``;
- ``TABLES``: Tables 5-9, each a list of columns, a column being the overrides that select
  its cell in its experiment; ``IK_COLUMNS``: Table 11's;
- :func:`cell_hash`: the hash of the cell a column selects (rlns.run.experiment.Cell.hash), by
  which its rows are found in the results.
"""

from __future__ import annotations

import dataclasses
import functools

from hydra import compose, initialize_config_dir

from rlns.report.analysis import CRITERIA
from rlns.catalogue import display_name
from rlns.config.validation import validate
from rlns.run.experiment import Cell
from rlns.conf import CONF_DIR

CEC = [f"cec2015_f{i}" for i in range(1, 11)]
POSES = 30
SCALES = {
    "paper": {"cec": [], "ik": [], "poses": POSES},
    "quick": {
        "cec": ["seeds=4", "budget.population=200", "budget.iterations=100"],
        "ik": ["budget.population=300", "budget.iterations=100"],
        "poses": 6,
    },
}
# Tables 5-6 columns, in the paper's order: the three hybrids, then the four rivals
HYBRIDS_AND_RIVALS = {display_name(a): a for a in ("ssa_rlns", "pso_rlns", "eo_rlns", "cde", "clpso", "cnmm", "wsa_ic")}


@dataclasses.dataclass(frozen=True)
class TableSpec:
    number: int
    experiment: str
    problems: list[str]
    columns: dict[str, list[str]]  # paper column label -> overrides selecting its cell
    criteria: list[str]


TABLES = [
    TableSpec(5, "tables5_6", CEC[:5], {k: [f"algorithm={v}"] for k, v in HYBRIDS_AND_RIVALS.items()}, CRITERIA),
    TableSpec(6, "tables5_6", CEC[5:], {k: [f"algorithm={v}"] for k, v in HYBRIDS_AND_RIVALS.items()}, CRITERIA),
    *[
        TableSpec(
            n, "tables7_8", problems,
            {"SSA-RLNS RL": [], **{f"SSA-RLNS Sub={s}": [f"algorithm.sub_n={s}"] for s in (5, 10, 20, 30)}},
            CRITERIA[:3],
        )
        for n, problems in ((7, CEC[:5]), (8, CEC[5:]))
    ],
    TableSpec(9, "table9", CEC, {f"EO-RLNS Tq2={t}": [f"algorithm.t_q2={t}"] for t in (0.2, 0.5, 0.8)}, CRITERIA[:3]),
]
# the paper's Table 11 columns, then a control the paper does not have: uniform random
# search with the same budget shows how much of a refined count the refinement supplies
IK_COLUMNS = {
    **{display_name(a): a for a in ("ssa_rlns", "cnmm", "wsa_ic", "cde", "clpso")},
    "Random search (control)": "random_search",
}


def scale_overrides(scale: str, experiment: str) -> list[str]:
    s = SCALES[scale]
    extra = s["ik"] if experiment == "table11" else s["cec"]
    return [f"experiment_name={scale}", *extra]


def experiment_cells(experiment: str, scale: str) -> list[list[str]]:
    """The overrides selecting each cell that a table of ``experiment`` reads, in table order
    (the cells of the experiment's own sweep in conf/experiment/, tests/test_reproduce_runs.py)."""
    if experiment == "table11":
        return [[f"algorithm={a}", f"problem.pose_seed={p}"] for a in IK_COLUMNS.values() for p in range(SCALES[scale]["poses"])]
    return [[f"problem={p}", *ov] for s in TABLES if s.experiment == experiment for p in s.problems for ov in s.columns.values()]


@functools.lru_cache(maxsize=None)
def validated_cell(experiment: str, scale: str, overrides: tuple[str, ...]):
    """The validated config (rlns.config.validation.validate) of the cell ``overrides`` select in
    ``experiment`` at ``scale``: composed as ``rlns-run -m +experiment=<experiment> <scale
    overrides>`` composes that job, once per process (the runs, tables and figures share it)."""
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose("config", overrides=[f"+experiment={experiment}", *scale_overrides(scale, experiment), *overrides])
    return validate(cfg)


def cell_hash(experiment: str, scale: str, overrides: list[str]) -> tuple[str, dict]:
    """The hash of the cell ``overrides`` select in ``experiment`` at ``scale``, and its budget."""
    v = validated_cell(experiment, scale, tuple(overrides))
    budget = {"population": v.budget.population, "iterations": v.budget.iterations, "seeds": len(v.seeds)}
    if v.budget.evaluations is not None:
        budget["evaluations"] = v.budget.evaluations
    return Cell.from_validated(v, {}).hash, budget
