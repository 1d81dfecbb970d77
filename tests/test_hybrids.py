"""SSA-RLNS, PSO-RLNS, EO-RLNS (paper Algorithms 2-4): contracts, configs, end to end."""

from __future__ import annotations

import numpy as np
import pytest

from rlns import metrics
from rlns.catalogue import get_algorithm as get
from rlns.errors import ConfigError
from rlns.optimize import minimize
from rlns.catalogue import get_problem

HYBRIDS = ("ssa_rlns", "pso_rlns", "eo_rlns")


@pytest.mark.parametrize("name", HYBRIDS)
def test_run_respects_bounds_and_counts_evaluations(name):
    problem = get_problem("himmelblau")
    algorithm = get(name)
    result = minimize(algorithm, problem, population=60, iterations=15, seed=0)
    assert np.all((result.X >= problem.lower) & (result.X <= problem.upper))
    assert result.evaluations == 60 + 15 * algorithm.evaluations_per_iteration(60)
    assert np.all(np.diff(result.history["best"]) <= 0)  # greedy selection never loses the best
    assert result.state.learner.Q.any()  # eq. (1) updates happened


@pytest.mark.parametrize("name", HYBRIDS)
def test_fixed_sub_n_mode_uses_that_size_and_learns_nothing(name):
    problem = get_problem("himmelblau")
    algorithm = get(name, sub_n=10)
    result = minimize(algorithm, problem, population=30, iterations=5, seed=0)
    assert result.state.learner is None and np.isfinite(result.f).all()
    nb = algorithm.rlns.neighbourhood(result.X, None, problem, np.random.default_rng(0))
    assert set(nb.sizes) == {10}


@pytest.mark.parametrize("name", HYBRIDS)
def test_t_q2_override_reaches_eq5(name):
    # Sub_n = 40: eq. (5) draws `better` among the best 2, so it is the subpopulation's best
    # w.p. T_q2 + (1 - T_q2) / 2: always at T_q2 = 1, about half the time at T_q2 = 0
    problem = get_problem("himmelblau")
    X = problem.sample_uniform(400, np.random.default_rng(1))
    f = problem.evaluate(X)
    share = {}
    for t_q2 in (1.0, 0.0):
        operator = get(name, sub_n=40, t_q2=t_q2).rlns
        rng = np.random.default_rng(2)
        nb = operator.neighbourhood(X, None, problem, rng)
        rows = np.arange(len(X))
        better, _ = operator.guides(nb, f, rows, rng)
        best = nb.index[rows, np.argmin(f[nb.index], axis=1)]
        share[t_q2] = np.mean(better == best)
    assert share[1.0] == 1.0
    assert 0.4 < share[0.0] < 0.6  # binomial(400, 0.5): 0.4-0.6 is +-4 standard deviations


@pytest.mark.parametrize("name", HYBRIDS)
def test_population_must_exceed_the_largest_subpopulation(name):
    with pytest.raises(ConfigError, match="budget.population"):
        minimize(get(name), get_problem("himmelblau"), population=40, iterations=1, seed=0)
    minimize(get(name), get_problem("himmelblau"), population=41, iterations=1, seed=0)


def test_eo_rlns_needs_four_members_for_its_pool():
    with pytest.raises(ConfigError, match="algorithm.sub_n"):
        get("eo_rlns", sub_n=3)
    with pytest.raises(ConfigError, match="algorithm.actions"):
        get("eo_rlns", actions=[3, 10])


def test_bad_operator_values_name_their_field():
    with pytest.raises(ConfigError, match="algorithm.q_update"):
        get("ssa_rlns", q_update="watkins")
    with pytest.raises(ConfigError, match="algorithm.sub_n"):
        get("pso_rlns", sub_n=1)
    with pytest.raises(ConfigError, match="algorithm.state_bounds"):
        get("eo_rlns", state_bounds=[10, 5])


def test_ssa_rlns_finds_all_f4_optima_where_ssa_does_not(cec_data_dir):
    # reduced budget (paper: 1000 x 500). Measured at 1000 x 60 over seeds 0-7: SSA-RLNS
    # found all 25 in 7 of 8 seeds (24 in the other); plain SSA 3-15 at 1000 x 100-150.
    problem = get_problem("cec2015_f4", data_dir=str(cec_data_dir))
    runs = {name: minimize(get(name), problem, population=1000, iterations=60, seed=0) for name in ("ssa_rlns", "ssa")}
    found = {name: metrics.count_found(run.X, run.f, problem) for name, run in runs.items()}
    assert found["ssa_rlns"] == 25
    assert found["ssa"] < 25

