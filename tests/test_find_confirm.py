"""Confirmation by independent replicates (rlns/find/replicates.py; issue 38 section 1):
success only when independent searches agree on the best value and on every minimum
reported. Each rule is tested on scripted answers, so that a one-token change of it fails
a test here whatever the floats' last bits."""

from __future__ import annotations

import numpy as np
import pytest

from rlns import find_optima
from rlns.find.replicates import (
    AGREE, SHARES, best_confirmed, reached, replicate_seed, schedule, set_confirmed, value_reached,
)
from rlns.algorithms.base import State
from scripted_search import FixedAnswer

R, TOL = 0.1, 0.01  # radius and value tolerance of the unit tests


def answer(*rows):
    """A replicate's answer from (x, y, value) rows."""
    rows = np.array(rows, dtype=float).reshape(-1, 3)
    return rows[:, :2], rows[:, 2]


def test_a_replicate_reaches_a_minimum_with_a_point_near_it_and_no_worse_than_its_value_plus_the_tolerance():
    X, f = np.array([[0.0, 0.0]]), np.array([1.0])
    assert reached(X, f, [answer((0.1, 0.0, 1.0))], R, TOL).tolist() == [1]  # at the radius: reached (<=)
    assert reached(X, f, [answer((0.1001, 0.0, 1.0))], R, TOL).tolist() == [0]  # just beyond
    assert reached(X, f, [answer((0.0, 0.0, 1.01))], R, TOL).tolist() == [1]  # at the tolerance
    assert reached(X, f, [answer((0.0, 0.0, 1.0101))], R, TOL).tolist() == [0]  # just worse
    assert reached(X, f, [answer((0.0, 0.0, 0.5))], R, TOL).tolist() == [1]  # better is reached too
    # each replicate counts once, however many of its points are near
    assert reached(X, f, [answer((0, 0, 1), (0.01, 0, 1)), answer(), answer((0, 0.02, 1))], R, TOL).tolist() == [2]


def test_the_best_value_counts_replicates_that_reach_it_anywhere():
    answers = [answer((0, 0, 0.0)), answer((5, 5, 0.005)), answer((9, 9, 0.02)), answer()]
    assert value_reached(0.0, answers, TOL) == 2  # the third is worse than 0 + TOL; the empty one reaches nothing
    assert value_reached(0.0, [answer((1, 1, TOL))], TOL) == 1  # at the tolerance: reached (<=)


@pytest.mark.parametrize("count, replicates, confirmed", [
    (2, 2, True), (1, 2, False), (1, 1, False),  # AGREE = 2: one search alone confirms nothing
    (4, 4, True), (3, 4, False), (2, 4, False), (3, 3, True), (2, 3, False),  # every replicate must reach it
])
def test_the_best_value_is_confirmed_when_every_replicate_reached_it_and_there_are_two(count, replicates, confirmed):
    assert AGREE == 2
    assert best_confirmed(count, replicates) is confirmed


def test_the_set_is_confirmed_only_when_every_replicate_reached_every_minimum():
    assert set_confirmed(np.array([3, 3, 3]), 3, 3)
    assert not set_confirmed(np.array([3, 2, 3]), 3, 3)  # one replicate missed a minimum: more may exist
    assert not set_confirmed(np.array([2, 2]), 1, 2)  # the best value reached once
    assert not set_confirmed(np.array([1]), 1, 1)  # one replicate confirms nothing
    assert not set_confirmed(np.array([], dtype=int), 2, 2)  # nothing reported


def test_the_schedule_is_two_small_replicates_then_doubling_and_shrinks_for_a_small_budget():
    assert SHARES == {"global": (1, 1, 2, 4), "all": (1, 1)}
    assert schedule(8000, 100, "global") == [1000, 1000, 2000, 4000]
    assert schedule(8003, 100, "global") == [1000, 1000, 2000, 4003]  # the remainder to the largest
    assert schedule(8000, 1000, "global") == [1000, 1000, 2000, 4000]  # 1 000 pays a population of 1 000
    assert schedule(8000, 1001, "global") == [2000, 2000, 4000]  # but none of 1 001
    assert schedule(8000, 2001, "global") == [4000, 4000]
    assert schedule(8000, 4001, "global") == [8000]  # one replicate: nothing can be confirmed
    assert schedule(8000, 100, "all") == [4000, 4000]


def test_replicate_seeds_are_distinct_and_replicate_0_is_the_seed():
    seeds = [replicate_seed(7, k) for k in range(4)]
    assert seeds[0] == 7 and len(set(seeds)) == 4
    rerun = int(np.random.SeedSequence([seeds[1], 1]).generate_state(1)[0])  # find_search's first re-run
    assert rerun not in seeds
    assert replicate_seed(8, 1) != seeds[1]


class PerRun(FixedAnswer):
    """Answers ``ANSWERS[k]`` in its k-th run (every replicate is one run: a fixed answer
    never ends early), each point repeated to fill the population."""

    name = "per_run"
    ANSWERS: list = []

    def __init__(self, **params):
        super().__init__(**params)
        self.calls = 0

    def init(self, task):
        self.POINTS = np.asarray(self.ANSWERS[min(self.calls, len(self.ANSWERS) - 1)], dtype=float)
        self.calls += 1
        return super().init(task)


def bowls(X):
    """Four bowls of width 0.5 at (+-3, +-3), values 0, 0, 0, -1 (the last one lowest)."""
    centres = np.array([[-3.0, -3.0], [3.0, 3.0], [-3.0, 3.0], [3.0, -3.0]])
    depth = np.array([0.0, 0.0, 0.0, -1.0])
    return np.min(np.sum((X[:, None, :] - centres[None]) ** 2, axis=2) / 0.25 + depth, axis=1)


BOX = [(-5, 5)] * 2
WIDE_TWO = [[-3.0, -3.0], [3.0, 3.0]]


def zero_bowls(centres):
    """Bowls like those of :func:`bowls` at ``centres`` only, all of value 0."""
    return lambda X: np.min(np.sum((X[:, None, :] - np.array(centres)[None]) ** 2, axis=2) / 0.25, axis=1)


two_bowls, three_bowls = zero_bowls(WIDE_TWO), zero_bowls(WIDE_TWO + [[-3.0, 3.0]])


def run(answers, fun=bowls, **kwargs):
    algo = PerRun()
    algo.ANSWERS = answers
    return find_optima(fun, BOX, vectorized=True, seed=1, algorithm=algo, **kwargs)


def test_replicates_that_agree_confirm_the_set():
    res = run([WIDE_TWO] * 4, fun=two_bowls)
    assert res.confirmed and res.is_global.all() and res.reached.tolist() == [res.replicates] * 2
    assert res.replicates == len(SHARES["global"]) and res.best_reached == res.replicates


def test_a_best_value_only_one_replicate_reached_is_unconfirmed_and_nothing_is_marked_global():
    # replicate 2 holds the lowest bowl (-1): the others never saw it
    res = run([WIDE_TWO, WIDE_TWO, [[3.0, -3.0]], WIDE_TWO], max_evaluations=20_000)
    assert res.fun[0] == pytest.approx(-1.0) and not res.confirmed and not res.is_global.any()
    assert res.reached[0] == 1 and res.best_reached == 1
    assert "unconfirmed: the best value was reached by 1 of the 4 independent searches (all must reach it)" in res.message


def test_a_minimum_only_one_replicate_reached_leaves_the_set_unconfirmed():
    res = run([WIDE_TWO, WIDE_TWO, [[-3.0, 3.0]] + WIDE_TWO, WIDE_TWO], fun=three_bowls, max_evaluations=20_000)
    assert len(res.x) == 3 and res.is_global.all()  # the best value (0) is confirmed
    assert not res.confirmed and sorted(res.reached.tolist()) == [1, 4, 4]
    assert "unconfirmed: 1 of the 3 minima reported was missed by some of the 4 independent searches" in res.message


def test_success_needs_confirmation_with_the_default_algorithm():
    """Rastrigin 5-D (issue 38): one search held 0.995 and claimed it as global; now the
    independent replicates disagree on the best value and the run says so."""
    rastrigin = lambda x: 10 * len(x) + sum(xi**2 - 10 * np.cos(2 * np.pi * xi) for xi in x)  # noqa: E731
    for seed in range(3):
        res = find_optima(rastrigin, [(-5.12, 5.12)] * 5, seed=seed)
        assert not res.success or (res.fun[0] < 1e-6 and np.allclose(res.x[0], 0, atol=1e-4))
        assert res.success or "unconfirmed" in res.message or "not saturated" in res.message
        assert res.is_global.any() == best_confirmed(res.best_reached, res.replicates)


class Idle(FixedAnswer):
    """Ends its run at once without evaluating anything (HillVallEA when what is left
    cannot pay its first sample: Vincent 2-D, seed 0, 2 000 evaluations)."""

    name = "idle"
    POINTS = np.array([[-3.0, -3.0]])

    def init(self, task):
        X = np.repeat(self.POINTS, task.population, axis=0)
        return State(X=X, f=np.full(len(X), np.inf))

    def finished(self, state) -> bool:
        return True


def test_a_search_that_evaluates_nothing_is_not_run_again_for_ever():
    res = find_optima(bowls, BOX, vectorized=True, seed=0, algorithm=Idle(), max_evaluations=4000)
    assert res.runs == res.replicates == len(SHARES["global"])  # one run each, then on
    assert not res.success
