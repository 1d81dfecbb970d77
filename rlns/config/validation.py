"""Structured run configuration (Hydra/OmegaConf schema) and its validation.

The schema ``RunConfig`` (:mod:`rlns.config.settings`) is registered in Hydra's ConfigStore as ``run_schema``; its
dataclasses hold every default of the run's own settings (``conf/config.yaml`` and
``conf/runner/*.yaml`` hold only what differs). The groups ``algorithm`` and ``problem``
come from ``conf/algorithm/*.yaml`` and ``conf/problem/*.yaml``, each merged over the
defaults of its ``_target_`` (:mod:`rlns.catalogue`, registered here). OmegaConf rejects
wrong types and unknown keys; :func:`validate` then checks ranges and builds the problem
and the algorithm once (:func:`rlns.catalogue.build`), so that every bad value is
reported, naming its field, before any run starts.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig, OmegaConf

from rlns import catalogue
from rlns.errors import ConfigError
from rlns.params import build_params
from rlns.config.settings import Budget, Metrics, Runner, RunConfig  # the schema, importable alone (rlns-run's checks)


# budget.population=null: one population rule for every function of a suite (docs/cec2013.md),
# unless the algorithm's settings source gives its own (Algorithm.own_population,
# docs/league_settings.md); a problem may have its own (a user function: rlns.find.optima's, evaluations // 200).
EVALUATIONS_PER_INDIVIDUAL = 400


def _own_budget(problem) -> tuple[int | None, int]:
    """A problem's own evaluation budget and population rule (evaluations per individual):
    a suite's MaxFEs and the suite rule; a user function (problem=function) find_optima's,
    10 000 evaluations per coordinate and evaluations // 200 (rlns.find.optima)."""
    from rlns.problems.function import FunctionProblem

    if problem.max_evaluations is None and isinstance(problem, FunctionProblem):
        from rlns.config.function_budget import POPULATION_RULE, SEARCH_EVALUATIONS_PER_DIM

        return SEARCH_EVALUATIONS_PER_DIM * problem.dim, POPULATION_RULE
    return problem.max_evaluations, EVALUATIONS_PER_INDIVIDUAL


def resolve_budget(budget: Budget, algorithm, problem) -> Budget:
    """The budget a run uses: nulls replaced by the problem's own evaluation budget and the
    population rule, then checked (:func:`rlns.optimize.check_budget`)."""
    from rlns.optimize import check_budget

    evaluations = budget.evaluations
    own_evaluations, per_individual = _own_budget(problem)
    if budget.iterations is None and evaluations is None:
        evaluations = own_evaluations
        if evaluations is None:
            raise ConfigError(
                "budget.evaluations",
                f"{problem.name} has no evaluation budget of its own: set budget.iterations or budget.evaluations",
            )
    population = budget.population
    if population is None:
        if evaluations is None:
            raise ConfigError("budget.population", "null (the population rule) needs an evaluation budget")
        population = algorithm.own_population(evaluations)
        if population is None:
            population = max(algorithm.min_population(), evaluations // per_individual)
    check_budget(algorithm, population, budget.iterations, evaluations)
    return Budget(population=population, iterations=budget.iterations, evaluations=evaluations)


ConfigStore.instance().store(name="run_schema", node=RunConfig)
catalogue.register()


@dataclasses.dataclass
class Validated:
    """Everything a run needs, checked: plain dataclasses plus the built objects."""

    experiment: str
    seeds: list[int]
    budget: Budget
    runner: Runner
    metrics: Metrics
    algorithm_cfg: dict
    problem_cfg: dict
    algorithm: Any
    problem: Any


def validate(cfg: DictConfig | dict) -> Validated:
    """Check every field of a composed run config and build its problem and algorithm."""
    raw = OmegaConf.to_container(cfg, resolve=True) if isinstance(cfg, DictConfig) else dict(cfg)
    groups = {
        "budget": build_params(Budget, raw.get("budget") or {}, prefix="budget"),
        "runner": build_params(Runner, raw.get("runner") or {}, prefix="runner"),
        "metrics": build_params(Metrics, raw.get("metrics") or {}, prefix="metrics"),
        "algorithm": raw.get("algorithm"),
        "problem": raw.get("problem"),
    }
    scalars = {f.name for f in dataclasses.fields(RunConfig)} - set(groups)
    top = build_params(RunConfig, {**{k: v for k, v in raw.items() if k in scalars}, **groups}, prefix="")
    budget, runner, metrics = top.budget, top.runner, top.metrics
    if runner.backend == "ray":
        try:
            import ray  # noqa: F401
        except ImportError:
            raise ConfigError("runner.backend", "ray needs Ray, which is not installed: pip install -e '.[ray]'") from None
    name = top.experiment_name
    if not name or "/" in name or name.startswith("."):
        raise ConfigError("experiment_name", f"must be a plain folder name (got {name!r})")

    algorithm_cfg = catalogue.resolve(raw.get("algorithm"), "algorithm")
    algorithm = catalogue.instantiate(algorithm_cfg, "algorithm")
    if budget.population is not None and budget.population < algorithm.min_population():
        raise ConfigError(
            "budget.population",
            f"{algorithm.name} needs at least {algorithm.min_population()} individuals (got {budget.population})",
        )
    problem_cfg = catalogue.resolve(raw.get("problem"), "problem")
    problem = catalogue.instantiate(problem_cfg, "problem")
    budget = resolve_budget(budget, algorithm, problem)
    return Validated(
        experiment=name,
        seeds=list(range(top.seed_start, top.seed_start + top.seeds)),
        budget=budget,
        runner=runner,
        metrics=metrics,
        algorithm_cfg=algorithm_cfg,
        problem_cfg=problem_cfg,
        algorithm=algorithm,
        problem=problem,
    )
