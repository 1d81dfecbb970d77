"""rlns.find_optima, issue 21 section 1: no silent wrong result.

A callback that stops the run keeps the answer; which minima are global does not depend
on an offset or a positive scale of ``fun``; every message is true (one test per branch).
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from rlns import find_optima
from scripted_search import FixedAnswer


def himmelblau(x):
    return (x[0] ** 2 + x[1] - 11) ** 2 + (x[0] + x[1] ** 2 - 7) ** 2


def camel(x):
    a, b = x
    return (4 - 2.1 * a**2 + a**4 / 3) * a**2 + a * b + (-4 + 4 * b**2) * b**2


def rastrigin(x):
    return 10 * len(x) + float(np.sum(x**2 - 10 * np.cos(2 * np.pi * x)))


HIMMELBLAU = [(-6, 6), (-6, 6)]


@pytest.mark.parametrize("after", [1, 5, 20, 100])
def test_a_callback_stop_keeps_the_best_points_seen_and_polishes_them(after):
    best_seen = []

    def callback(info):
        best_seen.append(info.fun)
        return info.nit >= after

    res = find_optima(himmelblau, HIMMELBLAU, seed=0, callback=callback)
    assert res.nit == after and len(res.x) >= 1
    assert res.fun[0] <= min(best_seen)  # the best value seen is never lost
    assert res.fun[0] <= 1e-10  # then polished to Himmelblau's minimum value 0
    assert "stopped by the callback after iteration" in res.message
    assert "no finite value" not in res.message


@functools.cache
def _baseline(fun, bounds, algorithm, budget):
    return find_optima(fun, bounds, seed=1, max_evaluations=budget, algorithm=algorithm)


def _global_set(res):
    return np.round(res.x, 1)  # keep="global": the points within the threshold of the best found


@pytest.mark.parametrize(
    "fun, bounds, algorithm, known",
    [
        (himmelblau, ((-6, 6), (-6, 6)), None, 4),
        (camel, ((-3, 3), (-2, 2)), None, 2),
        (rastrigin, ((-5.12, 5.12),) * 2, "cde", 1),
    ],
)
@pytest.mark.parametrize("offset, scale", [(1e6, 1), (-1e6, 1), (1e-6, 1), (-1e-6, 1), (0, 1e-6), (0, 1e6)])
def test_which_minima_are_global_does_not_depend_on_offset_or_scale(fun, bounds, algorithm, known, offset, scale):
    budget = 8000
    base = _baseline(fun, bounds, algorithm, budget)
    moved = find_optima(lambda x: scale * fun(x) + offset, bounds, seed=1, max_evaluations=budget, algorithm=algorithm)
    assert len(base.x) == known  # the baseline finds them all
    reference = _global_set(base)
    got = _global_set(moved)
    assert got.shape == reference.shape
    # the same points (to 0.1), matched in any order
    assert sorted(map(tuple, got.tolist())) == sorted(map(tuple, reference.tolist()))
    spread = moved.fun.max() - moved.fun.min()
    assert spread <= 1e-3 * scale  # the global ones share the best value


def test_no_finite_value_message_only_when_none_was_finite():
    res = find_optima(lambda x: np.nan, HIMMELBLAU, seed=0, max_evaluations=2000, algorithm="cde", population=50)
    assert not res.success and len(res.x) == 0
    assert res.nonfinite == res.nfev == 1800  # the polishing reserve (200) had nothing to polish
    assert res.message == "no finite value found in 1800 evaluations (all 1800 non-finite)"


def test_message_one_global_minimum_is_singular():
    res = find_optima(lambda x: float(np.sum((x - 1) ** 2)), HIMMELBLAU, seed=0, max_evaluations=4000)
    assert res.success and len(res.x) == 1
    assert res.message.startswith("1 global minimum found in ")


def test_message_counts_global_and_local_minima_with_keep_all():
    res = find_optima(camel, [(-3, 3), (-2, 2)], keep="all", max_evaluations=20_000, seed=0)
    assert res.success and res.message.startswith("6 distinct minima (2 global) found in ")


def test_message_when_finite_values_were_found_but_no_minimum_confirmed():
    # keep="all" with a polishing reserve (9) too small for one gradient (2 x 5): nothing is confirmed
    res = find_optima(camel, [(-3, 3), (-2, 2)], keep="all", max_evaluations=99, population=20, seed=0, algorithm="cde")
    assert not res.success and len(res.x) == 0
    assert "no finite value" not in res.message
    assert res.message.startswith("no minimum confirmed: ")


def test_the_issue_double_wells_5d_does_not_claim_success_with_half_the_minima():
    """32 global minima at +-1; the default budget finds about 25 of them (issue 21: success=True)."""
    res = find_optima(lambda x: sum((xi**2 - 1) ** 2 for xi in x), [(-2, 2)] * 5, seed=0)
    assert len(res.x) < 32  # measured: 25 at seed 0 (16-18 at the former 10 000 x d)
    assert not res.saturated and not res.success
    assert "; not saturated: a minimum first appeared in the last 40% of the search's " in res.message
    assert res.message.endswith("so more may exist; raise max_evaluations (to about 200000)")


def test_an_algorithm_that_ends_early_runs_again_on_the_budget_left():
    """-sin(5 pi x)^6 on [0, 1]: HillVallEA ends its first run before the first
    replicate's budget is spent; the re-runs inside a replicate pool their answers (all
    five minima, saturated), so more runs than replicates."""
    res = find_optima(lambda x: -np.sin(5 * np.pi * x[0]) ** 6, [(0, 1)], seed=0)
    assert res.runs > res.replicates >= 2
    np.testing.assert_allclose(np.sort(res.x[:, 0]), [0.1, 0.3, 0.5, 0.7, 0.9], atol=1e-6)
    assert res.success and res.saturated


def test_an_algorithm_the_rules_were_not_measured_with_reports_saturation_but_never_success():
    """The success rules were measured with hillvallea (keep="global"): another algorithm's
    saturated record is reported as ``saturated``, never as ``success`` (docs/find_optima.md,
    "Other algorithms": rs_cmsa_esii's record saturated with 2-3 of the 4 minima of narrow +
    wide basins in 6 of 10 seeds). A scripted search that holds the two wide basins of that
    case from its first iteration (so the outcome does not depend on any float's last bit)
    saturates, the probes miss the two narrow ones, and no success is claimed."""
    from runners.benchmarks.find_optima_target import NARROW_WIDE, _narrow_wide

    from rlns.algorithms.hillvallea import HillVallEA

    class TwoWide(FixedAnswer):
        name = "two_wide"
        POINTS = NARROW_WIDE[0][:2]

    # seed 1: the 8 probes start in the wide basins (seed 0's reach the 0.1-wide one)
    res = find_optima(_narrow_wide, [(-5, 5)] * 2, vectorized=True, seed=1, algorithm=TwoWide())
    assert len(res.x) == 2 and res.saturated and res.probe_found == 0 and not res.success
    assert res.message.endswith("; success not claimed: the rules behind it were measured for hillvallea "
                                "(keep='global'), not for two_wide, whose search can miss minima it never "
                                'samples (docs/find_optima.md, "Other algorithms")')
    sphere = lambda x: float(np.sum((x - 1) ** 2))  # noqa: E731  one minimum: every search saturates on it
    assert find_optima(sphere, HIMMELBLAU, seed=0, max_evaluations=4000).success  # the default
    assert find_optima(sphere, HIMMELBLAU, seed=0, max_evaluations=4000, algorithm=HillVallEA).success  # its class
    esii = find_optima(sphere, HIMMELBLAU, seed=0, max_evaluations=4000, algorithm="rs_cmsa_esii")
    assert esii.saturated and not esii.success and "not for rs_cmsa_esii," in esii.message

    class Mine(HillVallEA):  # same name, another module: not the code the rules were measured with
        pass

    mine = find_optima(sphere, HIMMELBLAU, seed=0, max_evaluations=4000, algorithm=Mine)
    assert mine.saturated and not mine.success and f"not for {__name__}." in mine.message
