"""Relay (issue 23's moonshot): a share of the budget for the first member, then
RS-CMSA-ESII seeded with its answer; and the objective's Share that divides the budget."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from rlns.algorithms.base import Task
from rlns.algorithms.relay import Relay
from rlns.algorithms.rs_cmsa_esii import RSCMSAESII
from rlns.catalogue import get_problem
from rlns.errors import ConfigError
from rlns.objective import Objective, Share
from rlns.optimize import minimize
from test_rs_cmsa import Basins


def test_a_share_counts_into_the_run_and_ends_at_its_own_budget():
    problem = get_problem("himmelblau")
    run = Objective(problem, max_evaluations=100)
    run(problem.sample_uniform(10, np.random.default_rng(0)))
    part = Share(run, 25)
    X = problem.sample_uniform(20, np.random.default_rng(1))
    assert np.array_equal(part(X), problem.evaluate(X)) and part.remaining == 5 and not part.exhausted
    f = part(X)  # 5 rows left in the share: the rest are not evaluated
    assert np.array_equal(f[:5], problem.evaluate(X[:5])) and np.all(f[5:] == np.inf)
    assert part.evaluations == 25 and part.exhausted and run.evaluations == 35 and not run.exhausted


def test_a_share_ends_with_the_run_when_the_run_is_spent_first():
    problem = get_problem("himmelblau")
    run = Objective(problem, max_evaluations=30)
    part = Share(run, 1000)
    f = part(problem.sample_uniform(40, np.random.default_rng(2)))
    assert np.isfinite(f[:30]).all() and np.all(f[30:] == np.inf)
    assert part.exhausted and run.exhausted and run.evaluations == part.evaluations == 30


def test_known_minima_seed_the_archive_global_ones_only_with_the_default_distance():
    problem = Basins([[-3.0, -3.0], [3.0, 3.0]])
    task = Task(problem, 1, 1, np.random.default_rng(0), Objective(problem, 5000), 5000)
    known = (np.array([[-3.0, -3.0], [3.0, 3.0], [0.0, 0.0]]), np.array([0.0, 2e-6, 18.0]))
    state = RSCMSAESII().init(task, known=known)
    np.testing.assert_array_equal(state.archive.X, known[0][:2])  # the point at 18 is not global
    np.testing.assert_array_equal(state.archive.delta, [state.default_delta] * 2)
    assert state.best == 0.0


def drive(algorithm, problem, budget, seed=0):
    """``minimize``'s loop, recording the run's evaluations when the second member starts."""
    run = Objective(problem, budget)
    task = Task(problem, 1, 1, np.random.default_rng(seed), run, budget)
    state, handover = algorithm.init(task), None
    while not run.exhausted:
        state = algorithm.step(task, state)
        if handover is None and state.second is not None:
            handover = run.evaluations - len(state.second.f) + len(state.second.archive.f)  # before ESII's first generation
    return state, run, handover


def test_the_first_member_spends_its_share_and_no_more():
    """30 basins in 4-D keep HillVallEA restarting: it stops at its share (measured: 3918 of
    4000, its next sample would not fit), and RS-CMSA-ESII spends the rest."""
    problem = Basins(np.random.default_rng(0).uniform(-3, 3, (30, 4)))
    state, run, handover = drive(Relay(share=0.4), problem, 10_000)
    assert 3000 < handover <= 4000 and run.evaluations == 10_000


def test_the_relays_answer_holds_every_basin():
    problem = Basins([[-3.0, -3.0], [3.0, 3.0], [-3.0, 3.0]])
    relay = Relay(share=0.4)
    state, run, _ = drive(relay, problem, 10_000)
    X, f = relay.solutions(state)
    d = np.linalg.norm(X[:, None, :] - problem.centres[None], axis=2).min(axis=0)
    assert np.all(d < 1e-3) and np.all(f < 1e-5)


def test_the_second_member_starts_from_the_first_members_answer():
    """With a first member that has found every basin, RS-CMSA-ESII's archive holds them
    from its first generation (a relay that dropped them would start empty)."""
    problem = Basins([[-3.0, -3.0], [3.0, 3.0]])
    relay = Relay(share=0.5)
    run = Objective(problem, 20_000)
    task = Task(problem, 1, 1, np.random.default_rng(1), run, 20_000)
    state = relay.init(task)
    while state.second is None:
        first_answer = relay.first.solutions(state.first)
        state = relay.step(task, state)
    assert len(first_answer[1]) == 2
    np.testing.assert_array_equal(state.second.archive.X, first_answer[0])


@pytest.mark.parametrize("first", ["hillvallea", "ssa_rlns_hv"])
def test_same_seed_same_answer(first):
    problem = get_problem("himmelblau")
    a, b = (minimize(Relay(first=first, share=0.3), problem, population=60, seed=4, max_evaluations=8000) for _ in range(2))
    np.testing.assert_array_equal(a.X, b.X)
    assert a.evaluations == b.evaluations == 8000


@pytest.mark.parametrize("values, field", [({"share": 0.0}, "algorithm.share"), ({"share": 1.0}, "algorithm.share"), ({"first": "cma"}, "algorithm.first")])
def test_bad_parameters_name_the_field(values, field):
    with pytest.raises(ConfigError, match=field):
        Relay(**values)


def test_a_run_without_an_evaluation_budget_exits_2_and_writes_nothing(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "rlns.cli.run", "algorithm=relay", "problem=himmelblau", "budget.iterations=10",
         "budget.evaluations=null", "budget.population=10", "seeds=1", "runner.workers=1", f"runner.results_dir={tmp_path / 'r'}"],
        capture_output=True, text=True,
    )
    assert out.returncode == 2, out.stderr
    assert "budget.evaluations" in out.stderr and not (tmp_path / "r").exists()
