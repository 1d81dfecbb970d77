"""The run's own settings: the schema ``RunConfig`` and its sections ``Budget``, ``Runner``,
``Metrics``, each field with its default, check and doc (``param(default, check, doc)``).

Apart from :mod:`rlns.config.validation` (which registers the schema with Hydra, builds and validates)
so that ``rlns-run`` checks a command line's types and prints its help without importing
numpy or an algorithm.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from rlns.metric_methods import METHODS as METRIC_METHODS  # how optima are counted (rlns.metrics)
from rlns.params import in_range, one_of, param, positive



@dataclasses.dataclass
class Budget:
    population: int | None = param(
        1000, positive, "individuals in the population (paper: 1000); null = the algorithm's own (Algorithm.own_population), "
        "else evaluations // 400 (the CEC 2013 rule)"
    )
    iterations: int | None = param(
        500, positive, "iterations (generations) per run (paper: 500; 300 for IK); null = until the evaluations are used"
    )
    evaluations: int | None = param(
        None,
        positive,
        "evaluation budget per run (the step reaching it is truncated); null = none, or the problem's own "
        "(CEC 2013 MaxFEs) when iterations is null too",
    )


@dataclasses.dataclass
class Runner:
    backend: str = param("local", one_of("local", "ray"), "where runs execute: local processes or a Ray cluster")
    workers: int = param(2, positive, "local backend: worker processes running seeds in parallel (1 = in-process)")
    address: str | None = param(None, None, "ray backend: cluster address (host:port, 'auto'); null = a new local Ray")
    max_retries: int = param(3, in_range(0), "ray backend: retries of a run whose worker died (unused by local)")
    results_dir: str = param("results", None, "folder holding one sub-folder per experiment")
    progress: bool = param(True, None, "show a rich progress bar")
    record_history: bool = param(True, None, "store per-iteration best value and optima found")
    portable: bool = param(
        False, None, "bit-identical runs across x86-64 machines of the same package versions: numpy, OpenBLAS, "
        "numba and libm pinned to the x86-64-v2 level (slower; docs/reproducibility.md); also RLNS_PORTABLE=1"
    )


@dataclasses.dataclass
class Metrics:
    accuracy: float = param(0.1, in_range(0.0, lo_open=True), "accuracy level on f_star (paper Table 3: 0.1)")
    radius: float | None = param(None, in_range(0.0, lo_open=True), "niche radius; null = the problem's default")
    method: str = param("paper", one_of(*METRIC_METHODS), "how optima are counted (docs/metrics.md)")


@dataclasses.dataclass
class RunConfig:
    experiment_name: str = param("default", None, "results go to <results_dir>/<experiment_name>/")
    seeds: int = param(10, positive, "number of seeds (runs) per algorithm and problem")
    seed_start: int = param(0, in_range(0), "first seed; runs use seed_start .. seed_start + seeds - 1")
    budget: Budget = dataclasses.field(default_factory=Budget)
    runner: Runner = dataclasses.field(default_factory=Runner)
    metrics: Metrics = dataclasses.field(default_factory=Metrics)
    algorithm: Any = None
    problem: Any = None
