"""Every import path the README and docs/ tell users to write keeps working whatever module
holds it (issue 41; docs/architecture.md, "Old module -> new place"), and so do the command
names, ``python -m rlns.league`` and the ``rlns.algorithms`` entry-point group."""

from __future__ import annotations

import importlib
import subprocess
import sys
import tomllib

import pytest
from conftest import ROOT

PATHS = [  # module, attribute
    ("rlns", "find_optima"),
    ("rlns", "OptimaResult"),
    ("rlns", "load_results"),
    ("rlns", "__version__"),
    ("rlns.optimize", "minimize"),
    *(("rlns.algorithms.base", n) for n in ("Algorithm", "State", "Task", "clip_to_bounds", "greedy_select")),
    *(("rlns.params", n) for n in ("param", "in_range", "one_of", "positive")),
    ("rlns.problems.cec2013", "make"),
    ("rlns.problems.cec2015", "make"),
    ("rlns.problems.ik", "make"),
    *(("rlns.errors", n) for n in ("ConfigError", "DataError", "DataFallbackWarning")),
    *(("rlns.metrics", n) for n in ("count_found", "cec2013_count", "found_optima", "METHODS")),
    ("rlns.results", "ResultFileError"),
    *(("rlns.catalogue", n) for n in ("register", "get_problem", "get_algorithm", "algorithm_names", "build")),
]


@pytest.mark.parametrize(("module", "name"), PATHS, ids=[f"{m}.{n}" for m, n in PATHS])
def test_a_documented_import_path_resolves(module, name):
    if module == "rlns.problems.ik":
        pytest.importorskip("pinocchio")
    assert getattr(importlib.import_module(module), name) is not None


def test_the_five_commands_and_the_entry_point_group():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    scripts = project["scripts"]
    assert sorted(scripts) == ["rlns-analyze", "rlns-data", "rlns-ik", "rlns-league", "rlns-run"]
    for target in scripts.values():
        module, _, function = target.partition(":")
        assert callable(getattr(importlib.import_module(module), function)), target
    from rlns.plugins import ENTRY_POINT_GROUPS

    assert ENTRY_POINT_GROUPS["algorithm"] == "rlns.algorithms"


def test_python_m_rlns_league_is_the_league_command():
    out = subprocess.run([sys.executable, "-m", "rlns.league", "--help"], capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 0 and out.stdout.startswith("usage: rlns-league"), out.stderr
