"""The random probes of rlns.find_optima (rlns/find/probe.py): after polishing, descents
from uniform points check the answer; a minimum only they reach is reported and the run
is not saturated, so it does not claim success (issue 21's last miss: two wells 10-D,
seed 6, whose search held one of its two minima from 10 % of the search to its end)."""

from __future__ import annotations


import numpy as np

from rlns import find_optima
from rlns.find.probe import PROBES, probe, probe_rng
from rlns.objective import Objective
from rlns.problems.function import FunctionProblem
from scripted_search import FixedAnswer

BOX = [(-2.0, 2.0)] * 2
RADIUS = 0.05


def two_wells(X):
    """Minima (-1, 0) and (1, 0), value 0; the basins are the halves x0 < 0 and x0 > 0."""
    return (X[:, 0] ** 2 - 1) ** 2 + X[:, 1] ** 2


def _problem(fun=two_wells):
    return FunctionProblem(fun, BOX, vectorized=True)


def test_a_probe_reaches_the_basin_the_answer_missed():
    objective = Objective(_problem(), 20_000)
    X, f, run = probe(objective, np.array([[1.0, 0.0]]), RADIUS, probe_rng(0))
    assert run == PROBES  # the budget paid for every probe
    assert X.shape == (1, 2) and np.allclose(X[0], [-1.0, 0.0], atol=1e-5) and f[0] < 1e-9  # reported once, not per probe


def test_no_probe_minimum_is_new_when_the_answer_holds_both():
    X, f, run = probe(Objective(_problem(), 20_000), np.array([[1.0, 0.0], [-1.0, 0.0]]), RADIUS, probe_rng(0))
    assert run == PROBES and len(X) == len(f) == 0


def test_a_probe_within_the_radius_of_an_answer_is_not_new():
    near = np.array([[1.0, 0.0], [-1.0 + 0.9 * RADIUS, 0.0]])  # 0.045 from the minimum a probe converges to
    far = np.array([[1.0, 0.0], [-1.0 + 1.1 * RADIUS, 0.0]])
    assert len(probe(Objective(_problem(), 20_000), near, RADIUS, probe_rng(0))[0]) == 0
    assert len(probe(Objective(_problem(), 20_000), far, RADIUS, probe_rng(0))[0]) == 1


def test_probes_stop_when_the_budget_cannot_pay_for_one():
    per_call = 2 * 2 + 1
    objective = Objective(_problem(), 2 * per_call)  # one short of a value and two gradients
    X, _, run = probe(objective, np.array([[1.0, 0.0]]), RADIUS, probe_rng(0))
    assert run == 0 and len(X) == 0 and objective.remaining == 2 * per_call


def test_a_probe_from_a_non_finite_point_is_counted_and_not_descended():
    def nan_left(X):
        return np.where(X[:, 0] < 0, np.nan, two_wells(X))

    objective = Objective(_problem(nan_left), 20_000)
    X, _, run = probe(objective, np.array([[1.0, 0.0]]), RADIUS, probe_rng(0))
    assert run == PROBES and len(X) == 0


def test_the_probes_draw_from_their_own_stream():
    first = probe_rng(3).random(4)
    assert np.array_equal(first, probe_rng(3).random(4))
    spread_sample = np.random.default_rng(np.random.SeedSequence(3).spawn(1)[0]).random(4)
    assert not np.array_equal(first, spread_sample)  # not the spread sample's stream (child 0)


class OneWell(FixedAnswer):
    """A search that only ever answers the minimum (1, 0): what HillVallEA's archive held
    in the missed 10-D run, on a cheap 2-D function."""

    name = "one_well"
    POINTS = np.array([[1.0, 0.0]])


def test_a_minimum_only_the_probes_found_is_reported_and_the_run_claims_no_success():
    res = find_optima(two_wells, BOX, vectorized=True, algorithm=OneWell(), seed=0)
    assert res.probes == PROBES and res.probe_found == 1
    assert len(res.x) == 2 and np.allclose(np.sort(res.x[:, 0]), [-1.0, 1.0], atol=1e-5)
    assert not res.saturated and not res.success
    assert "; not saturated: 1 minimum was found only by the 8 random probes after the search" in res.message
    assert "first appeared in the last" not in res.message  # the search's own record saw nothing late
    assert res.message.endswith("so more may exist; raise max_evaluations (to about 80000)")
    assert res.nfev <= 40_000


def test_a_run_the_probes_confirm_still_reports_success():
    res = find_optima(two_wells, BOX, vectorized=True, seed=0)  # hillvallea finds both
    assert res.probes == PROBES and res.probe_found == 0
    assert res.success and res.saturated and len(res.x) == 2
