"""The honest-success rules of rlns.find_optima (issue 21 section 2), on scripted runs.

Saturation (rlns/find/record.py): the search saturated when no reported minimum first
appeared in the last ``SATURATION_SHARE`` (0.4) of the evaluations it used. Here the
algorithm's answers are scripted snapshot by snapshot, so the boundary of the rule is
hit exactly: a minimum first held at 60 % of the search keeps it saturated, one first
held one checkpoint later does not. Unpolished starts (rlns/find/polish.py): a start
the polishing reserve cannot pay for is counted, and such a run never reports success.
"""

from __future__ import annotations

import types

import numpy as np
import pytest

from rlns import find_optima
from rlns.find.polish import polish_all
from rlns.find.record import SATURATION_SHARE, Discovery
from rlns.objective import Objective
from rlns.problems.function import FunctionProblem

USED = 1000  # evaluations of the scripted search
MINIMA = np.array([[0.0], [1.0], [2.0]])
VALUES = np.array([0.0, 0.0, 0.5])
RADIUS, TOLERANCE = 0.05, 1e-3


def scripted(answers: dict[int, list[tuple[float, float]]]) -> Discovery:
    """A search of ``USED`` evaluations whose answer at evaluation ``e`` holds the points
    ``answers[e]`` ((x, value) pairs; the last given answer holds until the next)."""
    problem = types.SimpleNamespace(evaluations=0)
    held: list[tuple[float, float]] = []
    discovery = Discovery(problem, lambda state: (np.array([[x] for x, _ in held]).reshape(-1, 1), np.array([v for _, v in held])), USED)
    for used in range(0, USED + 1, 10):
        problem.evaluations = used
        held = answers.get(used, held)
        discovery.observe(None)
    return discovery


def saturated(answers) -> bool:
    return scripted(answers).saturated(MINIMA, VALUES, RADIUS, TOLERANCE)


EARLY = {100: [(0.0, 0.0), (1.01, 0.0)]}  # two minima held from 10 % of the search


def test_the_share_is_the_measured_one():
    assert SATURATION_SHARE == 0.4  # docs/find_optima.md: the middle of the measured gap 0.5-0.7


def test_a_minimum_first_held_at_60_percent_keeps_the_search_saturated():
    assert saturated({**EARLY, 600: EARLY[100] + [(2.0, 0.5)]})  # 600 = (1 - 0.4) x 1000: on the boundary


def test_a_minimum_first_held_after_60_percent_means_not_saturated():
    assert not saturated({**EARLY, 620: EARLY[100] + [(2.0, 0.5)]})  # the next checkpoint


def test_a_minimum_held_at_55_percent_is_inside_the_share():
    assert saturated({**EARLY, 550: EARLY[100] + [(2.0, 0.5)]})  # a share of 0.5 would call this late


def test_a_minimum_held_at_65_percent_is_late():
    assert not saturated({**EARLY, 650: EARLY[100] + [(2.0, 0.5)]})  # a share of 0.3 would call it early


def test_the_latest_minimum_decides_not_the_earliest():
    assert not saturated({100: [(0.0, 0.0)], 200: [(0.0, 0.0), (2.0, 0.5)], 900: [(0.0, 0.0), (2.0, 0.5), (1.0, 0.0)]})


def test_a_point_too_far_or_too_poor_is_not_the_minimum_found():
    far = EARLY[100] + [(2.0 + 2 * RADIUS, 0.5)]  # near in value, outside the radius
    poor = EARLY[100] + [(2.0, 0.5 + 2 * TOLERANCE)]  # inside the radius, worse than the tolerance
    for early_miss in (far, poor):
        assert not saturated({**EARLY, 200: early_miss, 700: EARLY[100] + [(2.0, 0.5)]})


def test_a_minimum_no_snapshot_held_counts_as_found_at_the_end():
    assert not saturated(EARLY)  # the third minimum was reached by polishing only
    assert not scripted(EARLY).saturated(MINIMA[:0], VALUES[:0], RADIUS, TOLERANCE)  # nothing reported


def test_polish_all_counts_the_starts_it_could_not_pay_for():
    problem = FunctionProblem(lambda X: (X**2).sum(axis=1), [(-1, 1)] * 2, vectorized=True)
    starts = np.array([[0.5, 0.5], [-0.5, 0.5], [0.5, -0.5]])
    per_call = 2 * 2 + 1
    _, _, ok, untried = polish_all(Objective(problem, 2 * per_call - 1), starts, problem.evaluate(starts))
    assert untried == 3 and not ok.any()  # one short of two gradients: none tried
    _, _, _, untried = polish_all(Objective(problem, 10_000), starts, problem.evaluate(starts))
    assert untried == 0


def _rastrigin(X):
    return 10 * X.shape[1] + np.sum(X**2 - 10 * np.cos(2 * np.pi * X), axis=1)


@pytest.mark.parametrize("seed", [9])
def test_a_run_with_starts_left_unpolished_does_not_report_success(seed):
    """Rastrigin 2-D, keep="all" (121 minima), default budget: CDE holds its niches from
    early on, so the search saturates, but the reserve polishes only ~40 of its ~84 starts
    (seed 9: 37 of 121 found, which reported success before this rule)."""
    res = find_optima(_rastrigin, [(-5.12, 5.12)] * 2, vectorized=True, keep="all", seed=seed)
    assert res.unpolished > 0 and not res.success
    assert f"; {res.unpolished} of the starts left unpolished (the polishing reserve ran out)" in res.message
    assert res.message.endswith("so more minima may exist; raise max_evaluations (to about 80000)")
