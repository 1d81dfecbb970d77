"""Same config and seed give bit-identical results across worker counts (per algorithm:
tests/test_config.py); metrics properties
(hypothesis): order invariance, never more than the number of optima, monotone in accuracy."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from rlns import metrics
from rlns.problems.toy import Himmelblau
from tests.reliability.helpers import rlns_run, rows_by_seed

PROBLEM = Himmelblau()


def test_same_seed_same_bits_any_worker_count(tmp_path):
    common = ["algorithm=eo", "problem=himmelblau", "budget.population=80", "budget.iterations=20", "seeds=4"]
    assert rlns_run(tmp_path / "w1", *common, "runner.workers=1").returncode == 0
    assert rlns_run(tmp_path / "w2", *common, "runner.workers=2").returncode == 0
    a, b = rows_by_seed(tmp_path / "w1"), rows_by_seed(tmp_path / "w2")
    assert sorted(a) == sorted(b) == [0, 1, 2, 3]
    for seed in a:
        assert a[seed]["final_X"] == b[seed]["final_X"] and a[seed]["final_f"] == b[seed]["final_f"]


# populations: points near the optima (so that some count) and anywhere in the box
coords = st.floats(-6, 6, allow_nan=False)
near = st.integers(0, 3).flatmap(
    lambda j: arrays(float, 2, elements=st.floats(-0.3, 0.3)).map(lambda d: PROBLEM.global_optima[j] + d)
)
points = st.lists(st.one_of(near, arrays(float, 2, elements=coords)), min_size=1, max_size=40).map(np.array)


@settings(max_examples=150, deadline=None)
@given(X=points, perm_seed=st.integers(0, 2**32 - 1), method=st.sampled_from(metrics.METHODS))
def test_count_invariant_to_order_and_bounded(X, perm_seed, method):
    f = PROBLEM.evaluate(X)
    count = metrics.count_found(X, f, PROBLEM, accuracy=0.5, method=method)
    perm = np.random.default_rng(perm_seed).permutation(len(X))
    assert metrics.count_found(X[perm], f[perm], PROBLEM, accuracy=0.5, method=method) == count
    assert 0 <= count <= len(PROBLEM.global_optima)


@settings(max_examples=150, deadline=None)
@given(X=points, acc=st.lists(st.floats(1e-3, 10.0), min_size=2, max_size=4))
def test_paper_count_monotone_in_accuracy(X, acc):
    f = PROBLEM.evaluate(X)
    counts = [metrics.count_found(X, f, PROBLEM, accuracy=a) for a in sorted(acc)]
    assert counts == sorted(counts)
