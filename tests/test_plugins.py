"""Plug-ins by name and the code in a cell's identity, in-process (the installed routes:
tests/test_plugins_install.py): rlns.plugins, rlns.catalogue, rlns.run.code_identity."""

from __future__ import annotations

import dataclasses
import importlib.metadata
import json
import os
import textwrap

import pandas as pd
import pytest

from rlns import catalogue, plugins

from rlns.run import code_identity
from rlns.report.analysis import code_versions, summarize_cells
from rlns.cli.overrides import prepare
from rlns.cli.run import override_keys
from rlns.config.validation import validate
from rlns.errors import ConfigError
from rlns.run.experiment import Cell

WALK = textwrap.dedent(
    """
    import dataclasses
    from rlns.algorithms.base import Algorithm, State
    from rlns.params import param

    @dataclasses.dataclass(frozen=True)
    class WalkParams:
        spread: float = param(0.1, None, "step")

    class Walk(Algorithm):
        name = "walk"
        label = "Walk (mine)"
        Params = WalkParams

        def init(self, task):
            X = task.problem.sample_uniform(task.population, task.rng)
            return State(X=X, f=task.evaluate(X))

        def step(self, task, state):
            return state
    """
)
HIMMELBLAU = {"_target_": "rlns.problems.toy.make_himmelblau"}
BUDGET = {"population": 10, "iterations": 2}


@pytest.fixture()
def walk_file(tmp_path):
    path = tmp_path / "walk_mod.py"
    path.write_text(WALK)
    return path


def cell(algorithm: dict) -> Cell:
    return Cell.from_validated(validate({"algorithm": algorithm, "problem": HIMMELBLAU, "budget": BUDGET}), {})


def test_an_edit_of_a_users_algorithm_makes_a_new_cell_and_rlns_own_code_is_recorded_not_hashed(walk_file):
    custom = {"_target_": plugins.CUSTOM_TARGET, "target": f"{walk_file}:Walk"}
    before = cell(custom)
    assert before.hash == cell(custom).hash  # the same code: the same cell (a rerun resumes)
    walk_file.write_text(WALK + "\n# a comment is an edit too\n")
    after = cell(custom)
    assert after.hash != before.hash and after.code["digest"] != before.code["digest"]
    assert after.algorithm_cfg == {**custom, "spread": 0.1}  # the class's Params filled in
    own = cell({"_target_": "rlns.algorithms.cde.CDE"})
    assert own.code["own"] and {"rlns.algorithms.cde", "rlns.algorithms.base"} <= set(own.code["modules"])
    assert dataclasses.replace(own, code=None).hash == own.hash  # rlns's rule: in the row, not the cell


def test_the_code_of_a_package_module_is_its_imports_within_the_package_transitively(tmp_path, monkeypatch):
    pkg = tmp_path / "pkgx"
    pkg.mkdir()
    files = {
        "__init__.py": "",
        "alg.py": "import numpy\nfrom . import consts\n\ndef f():\n    from pkgx.helpers import g\n    return g()\n",
        "helpers.py": "from pkgx.deep import h\n\ndef g():\n    return h()\n",
        "deep.py": "def h():\n    return 1\n",
        "consts.py": "K = 1\n",
        "unused.py": "U = 1\n",
    }
    for name, text in files.items():
        (pkg / name).write_text(text)
    monkeypatch.syspath_prepend(str(tmp_path))
    assert set(code_identity.module_files("pkgx.alg")) == {"pkgx", "pkgx.alg", "pkgx.consts", "pkgx.helpers", "pkgx.deep"}
    before = code_identity.algorithm_code(type("A", (), {"__module__": "pkgx.alg"}))
    (pkg / "deep.py").write_text("def h():\n    return 2\n")  # two imports away
    after = code_identity.algorithm_code(type("A", (), {"__module__": "pkgx.alg"}))
    assert before["digest"] != after["digest"] and not after["own"]
    (pkg / "unused.py").write_text("U = 2\n")
    assert code_identity.algorithm_code(type("A", (), {"__module__": "pkgx.alg"}))["digest"] == after["digest"]


class _Points(dict):
    problems: dict


@pytest.fixture()
def entry_points(walk_file, monkeypatch):
    """Fake installed entry points (group rlns.algorithms) naming ``walk_mod:Walk``."""
    monkeypatch.syspath_prepend(str(walk_file.parent))
    points, problems = _Points(), {}

    def fake(group):
        return dict(points) if group == "algorithm" else dict(problems)

    monkeypatch.setattr(plugins, "entry_points", fake)
    points.problems = problems
    return points


def test_an_entry_point_is_selected_by_name_and_listed_and_a_clash_with_rlns_own_is_refused(entry_points):
    entry_points["walker"] = importlib.metadata.EntryPoint("walker", "walk_mod:Walk", "rlns.algorithms")
    algorithm = catalogue.get_algorithm("walker", spread=0.3)
    assert type(algorithm).__name__ == "Walk" and algorithm.params.spread == 0.3
    assert "walker" in catalogue.algorithm_names() and "custom" not in catalogue.algorithm_names()
    assert {"cde", "walker"} <= set(catalogue.algorithm_names())
    entry_points["cde"] = importlib.metadata.EntryPoint("cde", "walk_mod:Walk", "rlns.algorithms")
    with pytest.raises(ConfigError, match="plug-in 'cde' .* has the name of rlns's own algorithm"):
        catalogue.get_algorithm("walker")


def test_an_entry_point_that_is_not_an_algorithm_or_does_not_import_is_named(entry_points):
    entry_points["dumps"] = importlib.metadata.EntryPoint("dumps", "json:dumps", "rlns.algorithms")
    entry_points["gone"] = importlib.metadata.EntryPoint("gone", "no_such_module_xyz:Thing", "rlns.algorithms")
    with pytest.raises(ConfigError, match="json.dumps \\(entry point 'dumps' of an installed package\\) is not an Algorithm"):
        catalogue.get_algorithm("dumps")
    with pytest.raises(ConfigError, match="cannot import 'no_such_module_xyz.Thing' \\(entry point 'gone'"):
        catalogue.get_algorithm("gone")


def test_a_config_folder_of_ones_own_serves_names_by_environment_and_by_hydra_searchpath(tmp_path, walk_file, monkeypatch):
    conf = tmp_path / "conf" / "algorithm"
    conf.mkdir(parents=True)
    (conf / "slow_walk.yaml").write_text(f"_target_: {plugins.CUSTOM_TARGET}\ntarget: {walk_file}:Walk\nspread: 0.01\n")
    monkeypatch.setenv(plugins.ENV, "")  # restored after the test (adopt_searchpath sets it)
    args = plugins.adopt_searchpath(["algorithm=slow_walk", f"hydra.searchpath=[file://{tmp_path / 'conf'},pkg://other.conf]"])
    assert os.environ[plugins.ENV] == str(tmp_path / "conf")  # the workers and the catalogue see it
    assert args == ["algorithm=slow_walk", f"hydra.searchpath=[file://{tmp_path / 'conf'},pkg://other.conf]"]
    assert catalogue.get_algorithm("slow_walk").params.spread == 0.01 and "slow_walk" in catalogue.algorithm_names()
    monkeypatch.setenv(plugins.ENV, str(tmp_path / "missing"))
    with pytest.raises(ConfigError, match=f"{plugins.ENV}: .*missing' is not a folder"):
        plugins.adopt_searchpath(["algorithm=slow_walk"])


def _rows(codes: list[str | None], label: str | None = "Walk (mine)") -> pd.DataFrame:
    return pd.DataFrame(
        [
            {"experiment": "e", "problem": "himmelblau", "algorithm": "walk", "cfg_hash": "abc", "seed": s,
             "n_global": 4, "found": 1, "runtime_s": 0.1, "evaluations": 10, "nonfinite_evaluations": 0,
             "instance": json.dumps({"kind": "analytic"}), "git_commit": "unknown", "population": 10, "iterations": 1,
             "config": json.dumps({"algorithm": {"_target_": "x"}, "seed": s}),
             "algorithm_code": None if c is None else json.dumps({"digest": c * 64, "modules": {}}),
             "algorithm_label": label}
            for s, c in enumerate(codes)
        ]
    )


def test_analysis_names_the_code_versions_a_cell_pools_and_the_label_its_rows_recorded():
    assert code_versions(_rows(["a", "a", None])) == [
        "walk on himmelblau (cfg=abc) pools runs of 2 code versions: aaaaaaaaaaaa (seeds 0, 1); unknown (seeds 2)"
    ]
    assert code_versions(_rows(["a", "a"])) == []
    summary = summarize_cells(_rows(["a", "b"]))
    assert summary["label"].tolist() == ["Walk (mine)"] and summary["code"].tolist() == ["aaaaaaaaaaaa;bbbbbbbbbbbb"]
    assert summarize_cells(_rows(["a"], label=None))["label"].tolist() == ["walk"]  # not installed: its name


def test_a_problem_entry_point_is_built_by_name(entry_points):
    entry_points.problems["bowl"] = importlib.metadata.EntryPoint("bowl", "rlns.problems.toy:make_himmelblau", "rlns.problems")
    assert catalogue.get_problem("bowl").name == "himmelblau" and "bowl" in catalogue.selectable("problem")


def test_overriding_an_entrys_target_points_to_algorithm_custom():
    with pytest.raises(ConfigError, match="algorithm._target_: to run a class of your own: algorithm=custom"):
        prepare(["algorithm=random_search", "algorithm._target_=myalg.CrowdDE"], catalogue.CONF_DIR, override_keys())
    assert prepare(["algorithm=custom", "algorithm.target=m:C"], catalogue.CONF_DIR, override_keys())[1] == "++algorithm.target=m:C"


def test_the_code_of_a_class_in_a_script_is_the_scripts_file(tmp_path):
    import subprocess
    import sys

    script = tmp_path / "script.py"
    body = "from rlns.algorithms.random_search import RandomSearch\nclass Mine(RandomSearch):\n    name = 'mine'\n"
    show = "from rlns.run.code_identity import algorithm_code\nprint(algorithm_code(Mine)['digest'])\n"

    def digest(text: str) -> str:
        script.write_text(text + show)
        return subprocess.run([sys.executable, str(script)], capture_output=True, text=True, check=True).stdout.strip()

    assert digest(body) != digest(body + "# edited\n")


BOWL = textwrap.dedent(
    """
    import numpy as np
    from rlns.problems.base import Problem

    class Bowl(Problem):
        def __init__(self):
            self.name, self.dim = "bowl", 2
            self.lower, self.upper = np.full(2, -1.0), np.full(2, 1.0)
            self.f_star, self.global_optima, self.niche_radius = 0.0, np.zeros((1, 2)), 0.1
            self.instance = {"kind": "analytic", "name": "bowl"}

        def evaluate(self, X):
            return (X**2).sum(axis=1)

    def make():
        return Bowl()
    """
)


def test_an_edit_of_a_users_problem_class_makes_a_new_cell_and_rlns_own_problem_code_is_recorded_not_hashed(
    tmp_path, monkeypatch
):
    pkg = tmp_path / "pkgbowl"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "prob.py").write_text(BOWL)
    monkeypatch.syspath_prepend(str(tmp_path))

    def bowl_cell() -> Cell:
        problem = {"_target_": "pkgbowl.prob.make"}
        return Cell.from_validated(validate({"algorithm": {"_target_": "rlns.algorithms.cde.CDE"}, "problem": problem, "budget": BUDGET}), {})

    before = bowl_cell()
    assert not before.problem_code["own"] and "pkgbowl.prob" in before.problem_code["modules"]
    assert bowl_cell().hash == before.hash
    (pkg / "prob.py").write_text(BOWL + "\n# an edit\n")
    assert bowl_cell().hash != before.hash  # a user's problem class: its code is in the cell
    own = cell({"_target_": "rlns.algorithms.cde.CDE"})
    assert own.problem_code["own"] and {"rlns.problems.toy", "rlns.problems.base"} <= set(own.problem_code["modules"])
    assert dataclasses.replace(own, problem_code=None).hash == own.hash  # rlns's own: in the row, not the cell


def test_analysis_names_the_problem_code_versions_a_cell_pools():
    rows = _rows(["a", "a", "a"]).assign(problem_code=[json.dumps({"digest": c * 64, "modules": {}}) for c in "ccd"])
    assert code_versions(rows) == [
        "walk on himmelblau (cfg=abc) pools runs of 2 problem code versions: cccccccccccc (seeds 0, 1); dddddddddddd (seeds 2)"
    ]


def test_the_code_of_rlns_own_classes_is_read_once_per_process_and_a_users_at_every_call(walk_file, monkeypatch):
    from rlns.algorithms.cde import CDE

    read = []
    real = code_identity.module_files
    monkeypatch.setattr(code_identity, "module_files", lambda *a, **k: read.append(a[0]) or real(*a, **k))
    monkeypatch.setattr(code_identity, "_OWN", {})
    first = code_identity.algorithm_code(CDE)
    assert code_identity.algorithm_code(CDE) is first and read == ["rlns.algorithms.cde"]
    custom = {"_target_": plugins.CUSTOM_TARGET, "target": f"{walk_file}:Walk"}
    walk = type(catalogue.build({"algorithm": validate({"algorithm": custom, "problem": HIMMELBLAU, "budget": BUDGET}).algorithm_cfg, "problem": HIMMELBLAU})[0])
    code_identity.algorithm_code(walk)
    code_identity.algorithm_code(walk)
    assert len(read) == 3  # the user's class twice


BARE = textwrap.dedent(
    """
    from rlns.algorithms.base import Algorithm, State

    class Bare(Algorithm):
        name = "bare"

        def init(self, task):
            X = task.problem.sample_uniform(task.population, task.rng)
            return State(X=X, f=task.evaluate(X))

        def step(self, task, state):
            return state

    class BadParams(Bare):
        name = "bad_params"
        Params = dict
    """
)


def test_a_plugin_without_params_takes_none_and_errors_name_the_users_file(tmp_path):
    """Issue 40, item 4: on main a class without Params was refused, naming the internal
    module ``rlns_user_<digest>`` of the file."""
    path = tmp_path / "bare_mod.py"
    path.write_text(BARE)
    target = f"{path}:Bare"
    v = validate({"algorithm": {"_target_": plugins.CUSTOM_TARGET, "target": target}, "problem": HIMMELBLAU, "budget": BUDGET})
    assert v.algorithm.name == "bare" and dataclasses.fields(v.algorithm.params) == ()
    with pytest.raises(ConfigError) as err:
        validate({"algorithm": {"_target_": plugins.CUSTOM_TARGET, "target": target, "x": 1}, "problem": HIMMELBLAU, "budget": BUDGET})
    assert err.value.field == "algorithm.x" and "Bare takes no parameters" in str(err.value)
    with pytest.raises(ConfigError) as err:
        plugins.load_algorithm(f"{path}:BadParams")
    assert f"{path}:BadParams: its Params must be a dataclass" in str(err.value) and "rlns_user_" not in str(err.value)
    loaded = plugins.load_algorithm(target)  # a class of the file, named without loading it again
    assert plugins.written_as(loaded) == f"{path.resolve()}:Bare"
    with pytest.raises(ConfigError) as err:
        plugins.check_algorithm_class(plugins.load_algorithm(target).init, "algorithm.target")
    assert str(path.resolve()) in str(err.value) and "rlns_user_" not in str(err.value)
