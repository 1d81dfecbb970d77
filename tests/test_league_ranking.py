"""rlns/league/table.py ``ranking``: what its mutation check (issue 41) found untested -- the
unranked entries listed after the ranked ones whatever their mean, published means only in
a ranking over all 20 functions, and the table's shape."""

from __future__ import annotations

import pandas as pd

from rlns.league import table as league
from tests.test_league import _cells

MEANS = pd.DataFrame([{"entry": "g", "kind": "published", "mean_PR": 0.3, "source": "m.csv"}])


def test_an_unranked_entry_comes_after_the_ranked_ones_even_with_a_higher_mean():
    cells = pd.concat([_cells({"full": 0.5}), _cells({"part": 0.8}, functions=[1, 2, 3, 7], kind="yours")])
    table = league.ranking(cells, MEANS)
    assert table["entry"].tolist() == ["full", "g", "part"] and table["rank"].tolist()[:2] == [1, 2]
    assert table.columns[0] == "rank" and "index" not in table and table.index.tolist() == [0, 1, 2]
    assert table.set_index("entry").loc["g", ["functions", "runs_min", "runs_max"]].tolist() == [20, 50, 50]


def test_published_means_enter_only_a_ranking_over_all_twenty_functions():
    table = league.ranking(_cells({"full": 0.5}), MEANS, functions=[1, 2, 3])
    assert table["entry"].tolist() == ["full"]
