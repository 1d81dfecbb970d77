"""Per-entry settings of the CEC 2013 league (``conf/league_settings.yaml``; evidence per entry:
docs/league_settings.md): the population rule, parameters, settings source and basis of
every rlns entry, one row each, for the league's "settings source" column."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import yaml

from rlns.catalogue import CONF_DIR
from rlns.errors import DataError

SETTINGS_FILE = Path(CONF_DIR) / "league_settings.yaml"
BASES = ("published", "documented_rule", "protocol")
POPULATION_WORDS = ("suite_rule", "self_sized")
FIELDS = ("population", "basis", "parameters", "settings_source")


def load(path: Path = SETTINGS_FILE) -> pd.DataFrame:
    """One row per entry: ``entry, population, basis, parameters, settings_source``;
    raises DataError naming the entry and field that breaks the format."""
    entries = (yaml.safe_load(path.read_text()) or {}).get("entries") or {}
    rows = []
    for entry, spec in entries.items():
        missing = [k for k in FIELDS if k not in (spec or {})]
        if missing:
            raise DataError(path, f"{entry}: missing {', '.join(missing)} (fields: {', '.join(FIELDS)})")
        population = spec["population"]
        if not (population in POPULATION_WORDS or (isinstance(population, int) and population > 0)):
            raise DataError(path, f"{entry}.population: {population!r}; allowed: {', '.join(POPULATION_WORDS)} or a positive integer")
        if spec["basis"] not in BASES:
            raise DataError(path, f"{entry}.basis: {spec['basis']!r}; allowed: {', '.join(BASES)}")
        rows.append({"entry": entry, **{k: spec[k] for k in FIELDS}})
    return pd.DataFrame(rows, columns=["entry", *FIELDS])
