"""The evaluation budget (``budget.evaluations``): the objective truncates the generation
that reaches it, every algorithm stops within it and uses it, and the config resolves it."""

from __future__ import annotations

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from rlns import catalogue
from rlns.config.validation import validate
from rlns.errors import ConfigError
from rlns.objective import Objective
from rlns.optimize import minimize
from rlns.catalogue import get_problem

ALGORITHMS = catalogue.names("algorithm")


def _algorithm(name: str):
    with initialize_config_dir(config_dir=str(catalogue.CONF_DIR), version_base="1.3"):
        cfg = compose("config", overrides=[f"algorithm={name}", "problem=himmelblau", "budget.population=60", "budget.evaluations=100000"])
    return validate(cfg).algorithm


def test_objective_truncates_the_call_that_reaches_the_budget():
    problem = get_problem("himmelblau")
    objective = Objective(problem, max_evaluations=25)
    X = problem.sample_uniform(10, np.random.default_rng(0))
    assert np.array_equal(objective(X), problem.evaluate(X)) and objective.remaining == 15
    objective(X)
    f = objective(X)  # 5 rows left: the rest are not evaluated and get +inf
    assert np.array_equal(f[:5], problem.evaluate(X[:5])) and np.all(f[5:] == np.inf)
    assert objective.evaluations == 25 and objective.exhausted and objective.remaining == 0
    assert np.all(objective(X) == np.inf) and objective.evaluations == 25


def test_objective_without_budget_never_exhausts():
    problem = get_problem("himmelblau")
    objective = Objective(problem)
    objective(problem.sample_uniform(7, np.random.default_rng(1)))
    assert objective.remaining is None and not objective.exhausted and objective.evaluations == 7


@pytest.mark.parametrize("name", ALGORITHMS)
def test_every_algorithm_stays_within_and_uses_its_budget(name):
    """A budget that is not a whole number of generations: the run ends exactly on it."""
    algorithm = _algorithm(name)
    budget = 60 + 7 * algorithm.evaluations_per_iteration(60) + 13
    res = minimize(algorithm, get_problem("himmelblau"), population=60, seed=3, max_evaluations=budget)
    if algorithm.finished(res.state):  # a method that ends its own run (HillVallEA's restarts)
        assert res.evaluations <= budget
    else:
        assert res.evaluations == budget
        assert res.iterations >= 8
    assert np.isfinite(res.f).any()


@pytest.mark.parametrize("name", ALGORITHMS)
def test_iterations_first_when_they_come_before_the_budget(name):
    algorithm = _algorithm(name)
    if algorithm.needs_evaluations:  # it divides the budget: refused without one, before any work
        with pytest.raises(ConfigError, match="budget.evaluations"):
            minimize(algorithm, get_problem("himmelblau"), population=60, seed=3, iterations=4)
        return
    plain = minimize(algorithm, get_problem("himmelblau"), population=60, seed=3, iterations=4)
    both = minimize(algorithm, get_problem("himmelblau"), population=60, seed=3, iterations=4, max_evaluations=10**6)
    assert both.iterations == plain.iterations == 4 and both.evaluations == plain.evaluations
    assert np.array_equal(both.state.X, plain.state.X), "an unreached budget changes nothing"


def test_budget_only_run_plans_its_schedule_from_the_budget():
    algorithm = _algorithm("eo")
    res = minimize(algorithm, get_problem("himmelblau"), population=60, seed=0, max_evaluations=60 + 10 * 60)
    assert res.iterations == algorithm.planned_iterations(60, 660) == 10 and res.evaluations == 660


def test_minimize_needs_a_termination():
    with pytest.raises(ConfigError, match="budget.iterations"):
        minimize(_algorithm("pso"), get_problem("himmelblau"), population=60, seed=0)
    with pytest.raises(ConfigError, match="budget.evaluations"):
        minimize(_algorithm("pso"), get_problem("himmelblau"), population=60, seed=0, max_evaluations=59)


def test_config_budget_rules():
    """budget.population=null gives the suite rule evaluations // 400 (at least the
    algorithm's minimum); the cell hash keeps its old form when no budget is set."""
    from rlns.run.experiment import Cell

    def v(*overrides):
        with initialize_config_dir(config_dir=str(catalogue.CONF_DIR), version_base="1.3"):
            return validate(compose("config", overrides=["algorithm=pso", "problem=himmelblau", *overrides]))

    ruled = v("budget.population=null", "budget.evaluations=200000", "budget.iterations=null")
    assert ruled.budget.population == 500 and ruled.budget.evaluations == 200000 and ruled.budget.iterations is None
    small = v("budget.population=null", "budget.evaluations=1000", "budget.iterations=null")
    assert small.budget.population == max(small.algorithm.min_population(), 2)
    assert Cell.from_validated(v(), {}).hash != Cell.from_validated(v("budget.evaluations=600000"), {}).hash
