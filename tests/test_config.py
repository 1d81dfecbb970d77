"""conf/ is the one list of algorithms and problems; each default lives once, in code.

Every entry of conf/algorithm/ and conf/problem/ is discovered (never listed here): its
YAML holds its ``_target_`` and only values that differ from the target's defaults, the
composed config holds every default (so any parameter can be overridden on the command
line), and it builds and runs. Cell hashes are pinned: results written before stay found.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from rlns import catalogue
from rlns.config.validation import RunConfig, validate
from rlns.errors import ConfigError
from rlns.run.experiment import Cell, hashed_problem
from rlns.optimize import minimize
from rlns.cli.run import CONF_DIR

ALGORITHMS = catalogue.names("algorithm")
PROBLEMS = catalogue.names("problem")


def composed(*overrides: str) -> dict:
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        return OmegaConf.to_container(compose("config", overrides=list(overrides)), resolve=True)


def own_values(group: str, name: str) -> dict:
    """The values an entry's YAML sets itself (not its defaults list, not its _target_)."""
    own = OmegaConf.to_container(OmegaConf.load(catalogue.CONF_DIR / group / f"{name}.yaml"))
    return {k: v for k, v in own.items() if k not in ("_target_", "defaults")}


def test_conf_lists_the_known_entries():
    # a floor, not the list: an entry that silently disappears would drop its tests
    assert {"ssa_rlns", "pso_rlns", "eo_rlns", "cde", "clpso", "cnmm", "wsa_ic", "random_search"} <= set(ALGORITHMS)
    assert {"himmelblau", "puma560_ik", "cec2015_f1", "cec2015_f10"} <= set(PROBLEMS)


@pytest.mark.parametrize("group,name", [("algorithm", a) for a in ALGORITHMS] + [("problem", p) for p in PROBLEMS])
def test_yaml_repeats_no_default_and_the_composed_node_holds_every_one(group, name):
    factory = catalogue.locate(catalogue.target(group, name), f"{group}._target_")
    defaults = catalogue.defaults(factory)
    own = own_values(group, name)
    repeated = {k for k, v in own.items() if k in defaults and v == defaults[k]}
    assert not repeated, f"conf/{group}/{name}.yaml repeats defaults of its _target_: {sorted(repeated)}"
    node = composed(f"{group}={name}")[group]
    assert {k: v for k, v in node.items() if k in defaults} == {**defaults, **{k: v for k, v in own.items() if k in defaults}}
    assert node["_target_"] == catalogue.target(group, name)


@pytest.mark.parametrize("name", ALGORITHMS)
def test_every_algorithm_in_conf_builds_with_its_params_defaults_and_runs(name):
    cfg = composed(f"algorithm={name}", "problem=himmelblau")
    algorithm, problem = catalogue.build(cfg)
    cls = catalogue.algorithm_class(name)
    assert type(algorithm) is cls and cls.name == name  # rows are filed under the config's name
    assert algorithm.params == cls.Params(**own_values("algorithm", name))  # composed = dataclass defaults
    assert all(f.metadata.get("doc") for f in dataclasses.fields(cls.Params)), "every parameter says what it is"
    n = max(algorithm.min_population(), 20)
    budget = 50 * n if algorithm.needs_evaluations else None  # a method dividing an evaluation budget gets one
    result = minimize(algorithm, problem, population=n, iterations=3, max_evaluations=budget, seed=0)
    assert np.all((result.X >= problem.lower) & (result.X <= problem.upper)) and result.evaluations >= n


@pytest.mark.parametrize("name", ALGORITHMS)
def test_every_algorithm_gives_the_same_run_for_the_same_seed_and_another_for_another(name):
    problem = catalogue.get_problem("himmelblau")
    algorithm = catalogue.get_algorithm(name)
    n = max(algorithm.min_population(), 20)
    budget = 50 * n if algorithm.needs_evaluations else None
    a, b, c = (minimize(catalogue.get_algorithm(name), problem, population=n, iterations=10, max_evaluations=budget, seed=s) for s in (3, 3, 4))
    for x, y in ((a.X, b.X), (a.f, b.f), (a.state.X, b.state.X), (a.history["best"], b.history["best"])):
        np.testing.assert_array_equal(x, y)  # the answer, the population and the trajectory
    assert a.evaluations == b.evaluations
    assert not np.array_equal(a.state.X, c.state.X)


@pytest.mark.parametrize("name", PROBLEMS)
def test_every_problem_in_conf_builds_and_is_named_after_its_config(name, request):
    options = {"instance": "generated"} if name.startswith("cec2015") else {}
    if name == "function":  # a user's function: its target and bounds are required
        options = {"target": "numpy:sum", "bounds": [[-1, 1], [-1, 1]]}
    if name.startswith("cec2013"):
        request.getfixturevalue("cec2013_data_dir")  # official data only: skip / fail as documented
    problem = catalogue.get_problem(name, **options)
    assert problem.name in (name, "function_sum") or problem.name.startswith(f"{name}_f")  # cec2013 -> cec2013_f1
    X = problem.sample_uniform(4, np.random.default_rng(0))
    assert problem.evaluate(X).shape == (4,)


def test_any_parameter_can_be_overridden_on_the_command_line():
    # keys no YAML lists (they are defaults) are in the composed config, so no '+' is needed
    cfg = composed("algorithm=eo_rlns", "algorithm.sub_n=10", "problem=cec2015_f2", "problem.instance=generated")
    assert cfg["algorithm"]["sub_n"] == 10 and cfg["problem"]["instance"] == "generated"
    assert validate(cfg).algorithm.params.sub_n == 10


def test_unknown_entries_and_bad_targets_name_their_field():
    with pytest.raises(ConfigError, match="unknown algorithm 'nope'"):
        catalogue.get_algorithm("nope")
    with pytest.raises(ConfigError) as err:
        catalogue.instantiate({"_target_": "rlns.problems.toy.no_such_factory"}, "problem")
    assert err.value.field == "problem._target_"
    with pytest.raises(ConfigError) as err:
        validate({"algorithm": {"sub_n": 5}, "problem": {"_target_": "rlns.problems.toy.make_himmelblau"}})
    assert err.value.field == "algorithm"


def test_run_settings_have_their_defaults_in_the_schema_only():
    # conf/runner/*.yaml and conf/config.yaml hold only what differs from RunConfig's dataclasses
    schema = OmegaConf.to_container(OmegaConf.structured(RunConfig))
    for runner in ("local", "ray"):
        own = OmegaConf.to_container(OmegaConf.load(catalogue.CONF_DIR / "runner" / f"{runner}.yaml"))
        assert own["backend"] == runner
        repeated = {k for k, v in own.items() if k != "backend" and schema["runner"].get(k) == v}
        assert not repeated, f"conf/runner/{runner}.yaml repeats {sorted(repeated)}"
    assert composed("runner=ray")["runner"]["max_retries"] == composed()["runner"]["max_retries"] == 3
    own = OmegaConf.to_container(OmegaConf.load(catalogue.CONF_DIR / "config.yaml"))
    settings = {k: v for k, v in own.items() if k not in ("defaults", "hydra")}
    assert not settings, f"conf/config.yaml repeats run settings of RunConfig: {sorted(settings)}"
    assert composed()["budget"] == schema["budget"] and composed()["metrics"] == schema["metrics"]


# Hashes computed on main before problems named their factories (commit a93cba5): a cell's
# rows are found by its hash, so these must not move. CEC problems are pinned through the
# v1 form their config takes in the hash, which does not depend on the data instance.
PINNED = {
    ("ssa_rlns", "himmelblau"): "223c082e6e",
    ("cde", "himmelblau"): "59218e8fb4",
    ("random_search", "faulty_sphere"): "51205b6564",
    ("wsa_ic", "puma560_ik"): "170e27f694",
    ("ssa_rlns", "ur5_ik"): "cd60f61ba3",
}


@pytest.mark.parametrize("cell", sorted(PINNED))
def test_cell_hashes_of_results_written_before_are_unchanged(cell):
    algorithm, problem = cell
    v = validate(composed(f"algorithm={algorithm}", f"problem={problem}"))
    assert Cell.from_validated(v, {}).hash == PINNED[cell]


def test_table11_cells_keep_their_hash():
    from runners.paper import cell_hash

    assert cell_hash("table11", "paper", ["algorithm=ssa_rlns", "problem.pose_seed=0"])[0] == "66746fbe20"
    assert cell_hash("table11", "paper", ["algorithm=random_search", "problem.pose_seed=1"])[0] == "bc6e036410"


def test_cec_problems_enter_the_hash_in_their_v1_form():
    v = validate(composed("problem=cec2015_f7", "problem.instance=generated"))
    assert hashed_problem(v.problem_cfg) == {
        "_target_": "rlns.problems.get", "name": "cec2015_f7", "instance": "generated", "data_dir": None, "instance_seed": 0,
    }


ONE_ENTRY = """
import json, sys
from hydra.core.config_store import ConfigStore
from rlns import catalogue
out = {}
for group in catalogue.GROUPS:
    for name in catalogue.names(group):
        ConfigStore.instance().repo.pop("params", None)  # as in a fresh process: nothing registered
        catalogue._register.cache_clear()
        catalogue._composed.cache_clear()
        out[f"{group}/{name}"] = catalogue.entry(group, name)
json.dump(out, sys.stdout)
"""


def test_an_entry_composed_alone_equals_the_entry_in_a_run_config_composed_with_everything_registered():
    import json
    import subprocess
    import sys

    alone = json.loads(subprocess.run([sys.executable, "-c", ONE_ENTRY], capture_output=True, text=True, check=True).stdout)
    everything = {f"{g}/{n}": composed(f"{g}={n}")[g] for g in catalogue.GROUPS for n in catalogue.names(g)}  # rlns-run's way
    assert alone == everything and len(alone) > 20


def test_looking_up_one_algorithm_by_name_imports_no_other_entry():
    import subprocess
    import sys

    code = ("import sys\nfrom rlns import catalogue\ncatalogue.get_algorithm('hillvallea')\n"
            "print(sorted(m for m in sys.modules if m.startswith(('rlns.algorithms.', 'rlns.problems.', 'numba'))))")  # fmt: skip
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert "rlns.algorithms.hillvallea" in loaded
    assert "rlns.algorithms.cde" not in loaded and "rlns.problems.cec2013" not in loaded and "'numba" not in loaded


def test_registering_the_catalogue_imports_no_entry_and_composing_imports_only_the_chosen_ones():
    import subprocess
    import sys

    code = ("import sys\nfrom hydra import compose, initialize_config_dir\nimport rlns.config.validation\nfrom rlns import catalogue\n"
            "def loaded():\n    return sorted(m for m in sys.modules if m.startswith(('rlns.algorithms.', 'rlns.problems.')))\n"
            "print(loaded())\n"
            "with initialize_config_dir(config_dir=str(catalogue.CONF_DIR), version_base='1.3'):\n"
            "    cfg = compose('config', overrides=['algorithm=cde', 'problem=himmelblau'])\n"
            "print(loaded())\nprint(cfg.algorithm.scale_factor, cfg.problem._target_)\n")  # fmt: skip
    before, after, values = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.splitlines()
    assert before == "[]"
    assert "'rlns.algorithms.cde'" in after and "'rlns.problems.toy'" in after
    assert "rlns.algorithms.ssa'" not in after and "rlns.problems.cec2013'" not in after and "rlns.problems.ik" not in after
    assert values.split() == ["0.9", "rlns.problems.toy.make_himmelblau"]


def test_an_algorithms_own_file_over_its_targets_defaults_is_its_composed_entry():
    # what rlns-run --help reads without composing (rlns.cli.help): equal, in the same order
    for name in catalogue.names("algorithm"):
        node = catalogue.own_node("algorithm", name)
        assert "defaults" not in node and "${" not in repr(node), name
        plain, composed = catalogue.resolve(node, "algorithm"), catalogue.resolve(catalogue.entry("algorithm", name), "algorithm")
        assert list(plain.items()) == list(composed.items()), name
