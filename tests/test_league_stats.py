"""rlns/league/stats.py: the cases its mutation check (issue 41) found untested: two samples
of one value, an adjusted p-value at ``alpha`` exactly, an outcome no comparison gave, and
the columns of the table."""

from __future__ import annotations

import pandas as pd
import pytest

from rlns.league import stats as league_stats
from tests.test_league import _level_runs


def test_two_samples_of_one_value_give_the_middle_u_and_p_one():
    runs = pd.concat([_level_runs("ref", 1, [5] * 4), _level_runs("other", 1, [5] * 3)])
    row = league_stats.compare(runs, "ref").iloc[0]
    assert (row["U"], row["p"], row["outcome"]) == (6.0, 1.0, "=")  # 4 x 3 / 2


def test_significant_means_below_alpha_and_not_at_it():
    # one comparison, complete separation of 4 + 4 runs: p = p_holm = 2 / 70
    runs = pd.concat([_level_runs("ref", 1, [25, 24, 23, 22]), _level_runs("other", 1, [10, 9, 8, 7])])
    p = league_stats.compare(runs, "ref").loc[0, "p_holm"]
    assert p == pytest.approx(2 / 70)
    assert league_stats.compare(runs, "ref", alpha=p)["outcome"].tolist() == ["="]  # "below alpha" is strict
    assert league_stats.compare(runs, "ref", alpha=p * (1 + 1e-9))["outcome"].tolist() == ["+"]


def test_the_table_has_exactly_its_columns_sorted_by_entry_and_function():
    runs = pd.concat([_level_runs(e, k, [5, 10]) for k in (2, 1) for e in ("ref", "b", "a")])
    table = league_stats.compare(runs, "ref")
    assert table.columns.tolist() == league_stats.STAT_COLUMNS
    assert list(zip(table["entry"], table["function"])) == [("a", 1), ("a", 2), ("b", 1), ("b", 2)]
    assert table.index.tolist() == [0, 1, 2, 3]


def test_an_outcome_no_comparison_gave_counts_zero():
    out = league_stats.counts(pd.DataFrame({"entry": ["a", "b"], "outcome": ["+", "+"]}))
    assert out.columns.tolist() == ["entry", "plus", "equal", "minus"]
    assert out[["plus", "equal", "minus"]].to_numpy().tolist() == [[1, 0, 0], [1, 0, 0]]
