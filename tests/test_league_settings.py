"""conf/league_settings.yaml: every league entry has its settings row, and the population
column is what the code resolves under +experiment=cec2013 on every MaxFEs of the suite."""

from __future__ import annotations

import pytest

from rlns.catalogue import get_algorithm, get_problem
from rlns.config.validation import Budget, resolve_budget
from rlns.errors import DataError
from rlns.league.args import ALGORITHMS
from rlns.league.settings import load
from rlns.optimize import minimize

SUITE_BUDGETS = (50_000, 200_000, 400_000)  # the MaxFEs of F1-F5, F6-F7/F10-F13, F8-F9/F14-F20


class _Suite:
    def __init__(self, max_evaluations):
        self.max_evaluations = max_evaluations


def _population_is_not_used(algorithm) -> bool:
    """Two short runs that differ only in the budget's population give the same answer."""
    runs = [minimize(algorithm, get_problem("himmelblau"), population=n, seed=0, max_evaluations=3000) for n in (10, 400)]
    return runs[0].X.shape == runs[1].X.shape and (runs[0].X == runs[1].X).all()


def test_every_league_entry_has_exactly_one_row():
    settings = load()
    assert sorted(settings["entry"]) == sorted(ALGORITHMS)
    assert (settings["settings_source"].str.len() > 0).all()


@pytest.mark.parametrize("name", ALGORITHMS)
def test_population_column_is_what_the_protocol_resolves(name):
    row = load().set_index("entry").loc[name]
    algorithm = get_algorithm(name)
    for evaluations in SUITE_BUDGETS:
        resolved = resolve_budget(Budget(population=None, iterations=None, evaluations=None), algorithm, _Suite(evaluations))
        rule = max(algorithm.min_population(), evaluations // 400)
        if row["population"] == "suite_rule":
            assert resolved.population == rule
        elif row["population"] == "self_sized":
            assert _population_is_not_used(algorithm)
        else:
            assert resolved.population == row["population"]


def test_crowding_de_runs_its_own_population_and_an_explicit_budget_still_wins():
    algorithm = get_algorithm("crowding_de")
    assert resolve_budget(Budget(population=None, iterations=None, evaluations=400_000), algorithm, _Suite(400_000)).population == 100
    assert resolve_budget(Budget(population=321, iterations=None, evaluations=400_000), algorithm, _Suite(400_000)).population == 321


@pytest.mark.parametrize(
    ("text", "field"),
    [("entries:\n  x: {population: suite_rule, basis: guessed, parameters: p, settings_source: s}\n", "x.basis"),
     ("entries:\n  x: {population: -3, basis: protocol, parameters: p, settings_source: s}\n", "x.population"),
     ("entries:\n  x: {population: suite_rule, basis: protocol, parameters: p}\n", "settings_source")],
)  # fmt: skip
def test_a_malformed_row_names_its_entry_and_field(tmp_path, text, field):
    path = tmp_path / "league_settings.yaml"
    path.write_text(text)
    with pytest.raises(DataError, match=field.replace(".", r"\.")):
        load(path)
