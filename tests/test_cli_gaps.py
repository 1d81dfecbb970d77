"""The command-line gaps of issue 24: a wrong type exits 2 naming the field (not Hydra's
exit 1), "did you mean" for a misspelt parameter, rlns-ik's JSON errors and allowed keys."""

from __future__ import annotations

import dataclasses
import io
import json
import subprocess
import sys
import typing

import pytest
from hydra import compose, initialize_config_dir
from rich.console import Console

from rlns import catalogue
from rlns.cli.overrides import prepare
from rlns.config.validation import Budget, Metrics, Runner, RunConfig, validate
from rlns.errors import ConfigError
from rlns.cli.run import CONF_DIR, override_keys, override_types

from tests.conftest import ROOT
from tests.inprocess import call


def _numeric(cls) -> list[str]:
    hints = typing.get_type_hints(cls)
    return [
        f.name for f in dataclasses.fields(cls)
        if {int, float} & {hints[f.name], *typing.get_args(hints[f.name])} and hints[f.name] is not bool
    ]


SCHEMA_FIELDS = [
    *(name for name in _numeric(RunConfig)),
    *(f"budget.{n}" for n in _numeric(Budget)),
    *(f"runner.{n}" for n in _numeric(Runner)),
    *(f"metrics.{n}" for n in _numeric(Metrics)),
]


def test_the_schema_fields_checked_are_every_numeric_one():
    # a field added to Budget/Runner/Metrics/RunConfig is checked without a change here
    assert {"seeds", "seed_start", "budget.population", "budget.iterations", "budget.evaluations",
            "runner.workers", "runner.max_retries", "metrics.accuracy", "metrics.radius"} <= set(SCHEMA_FIELDS)
    assert set(SCHEMA_FIELDS) <= set(override_types())


@pytest.mark.parametrize("field", SCHEMA_FIELDS)
def test_a_word_for_a_numeric_setting_names_the_field(field):
    with pytest.raises(ConfigError) as err:
        prepare([f"{field}=abc"], catalogue.CONF_DIR, override_keys(), override_types())
    assert err.value.field == field and "abc" in str(err.value)


@pytest.mark.parametrize("field", ["runner.progress", "runner.record_history"])
def test_a_word_for_a_boolean_setting_names_the_field(field):
    with pytest.raises(ConfigError, match=f"{field}: expected true or false"):
        prepare([f"{field}=maybe"], catalogue.CONF_DIR, override_keys(), override_types())


def test_a_sweep_is_checked_value_by_value_and_integral_floats_pass_as_integers():
    with pytest.raises(ConfigError, match="seeds: expected an integer, got 'x'"):
        prepare(["-m", "seeds=1,x"], catalogue.CONF_DIR, override_keys(), override_types())
    assert prepare(["budget.evaluations=1e5"], catalogue.CONF_DIR, override_keys(), override_types()) == [
        "budget.evaluations=100000"
    ]
    assert prepare(["metrics.radius=null", "runner.progress=false"], catalogue.CONF_DIR, override_keys(), override_types()) == [
        "metrics.radius=null", "runner.progress=false"
    ]


PARAMS = catalogue.algorithm_class("ssa_rlns").Params


@pytest.mark.parametrize("name", _numeric(PARAMS))
def test_a_word_for_an_algorithm_parameter_names_the_field(name):
    overrides = prepare(["algorithm=ssa_rlns", f"algorithm.{name}=abc"], catalogue.CONF_DIR, override_keys(), override_types())
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=overrides)
    with pytest.raises(ConfigError) as err:
        validate(cfg)
    assert err.value.field == f"algorithm.{name}"


def test_a_misspelt_parameter_gets_the_closest_name():
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["algorithm=eo_rlns", "++algorithm.t_q3=0.5"])
    with pytest.raises(ConfigError, match=r"algorithm.t_q3: unknown parameter \(did you mean t_q2\?\)"):
        validate(cfg)


@pytest.mark.parametrize("override, field", [("seeds=abc", "seeds"), ("budget.population=abc", "budget.population")])
def test_rlns_run_exits_2_naming_the_field(tmp_path, override, field):
    out = call("rlns.cli.run", [override, f"runner.results_dir={tmp_path}"], cwd=ROOT)
    assert out.returncode == 2 and f"{field}: expected an integer, got 'abc'" in out.stderr
    assert not any(tmp_path.iterdir())  # no work


def _ik(*args: str) -> tuple[int, str, str]:
    from rlns.cli.ik import run

    err, real_stdout = io.StringIO(), sys.stdout
    sys.stdout = out = io.StringIO()
    try:
        status = run([a for a in args if not a.startswith("--")], Console(file=err, width=200),
                     "json" if "--json" in args else "table")
    finally:
        sys.stdout = real_stdout
    return status, out.getvalue(), err.getvalue()


@pytest.mark.parametrize(
    "args, status, kind",
    [
        (("pose=[3,0,0.3,0,0,0]",), 1, "unreachable"),  # beyond reach
        (("pose=[0,0,0.3,0,0,0]", "algorithm=random_search", "population=50", "iterations=2"), 1, "unreachable"),
        (("pose=[1,2]",), 2, "bad_input"),
        (("pos=[1,2,3,0,0,0]",), 2, "bad_input"),
    ],
)
def test_rlns_ik_json_errors_are_a_json_object_on_stdout_with_the_same_status(args, status, kind):
    code, stdout, _ = _ik(*args, "--json")
    error = json.loads(stdout)
    assert code == status == error["exit_status"] and error["kind"] == kind and error["error"]
    table_code, table_stdout, _ = _ik(*args)
    assert table_code == code and table_stdout == ""  # the table output prints messages to its console only


def test_rlns_ik_unknown_key_lists_pose_and_robot():
    code, _, err = _ik("pos=[1,2,3,0,0,0]")
    assert code == 2 and "did you mean pose" in err
    allowed = err.split("allowed:", 1)[1]
    assert {"pose", "robot", "pose_seed", "end_frame", "population"} <= {k.strip(" \n.*") for k in allowed.split(",")}


def _fresh(code: str, env: dict | None = None) -> subprocess.CompletedProcess:
    import os

    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env={**os.environ, **(env or {})})


@pytest.mark.parametrize("args", [["seeds=abc"], ["algorithm=ssa_rnls"], ["budget.popsize=3"]])
def test_a_refused_override_imports_neither_numpy_nor_an_algorithm(args):
    # what makes rlns-run answer at once (measured: 0.35 s of CPU, was about 3 s)
    code = (
        "import sys\nfrom rlns.cli import run as run_cli\n"
        f"sys.argv = ['rlns-run', *{args!r}]\n"
        "try:\n    run_cli.main()\nexcept SystemExit as e:\n    print('exit', e.code)\n"
        "print('numpy' in sys.modules, any(m.startswith('rlns.algorithms') for m in sys.modules))\n"
    )
    out = _fresh(code)
    assert out.stdout.split("\n")[-3:-1] == ["exit 2", "False False"], out.stdout + out.stderr


def test_help_is_made_once_then_read_from_the_cache_without_numpy(tmp_path):
    code = (
        "import sys\nfrom rlns.cli import run as run_cli\nsys.argv = ['rlns-run', '--help']\nrun_cli.main()\n"
        "print('numpy' in sys.modules, file=sys.stderr)\n"
    )
    first, second = _fresh(code, {"XDG_CACHE_HOME": str(tmp_path)}), _fresh(code, {"XDG_CACHE_HOME": str(tmp_path)})
    assert first.stdout == second.stdout and "budget.population = 1000" in first.stdout
    assert first.stderr.split()[-1] == "True" and second.stderr.split()[-1] == "False"
    assert len(list((tmp_path / "rlns").glob("run-help-*.txt"))) == 1


def test_a_user_function_gets_one_find_optima_searchs_budget_unless_a_budget_is_given(tmp_path):
    from rlns.find.optima import POPULATION_RULE, SEARCH_EVALUATIONS_PER_DIM
    from rlns.cli.run import user_function_budget

    target = tmp_path / "himmelblau.py"
    target.write_text("def f(x):\n    return (x[0]**2 + x[1] - 11)**2 + (x[0] + x[1]**2 - 7)**2\n")
    args = ["problem=function", f"problem.target={target}:f", "problem.bounds=[[-6,6],[-6,6]]"]
    assert user_function_budget(args + ["budget.iterations=7"]) == args + ["budget.iterations=7"]
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        v = validate(compose("config", overrides=prepare(user_function_budget(args), catalogue.CONF_DIR, override_keys())))
    assert v.budget.evaluations == SEARCH_EVALUATIONS_PER_DIM * 2 == 20_000
    assert v.budget.population == 20_000 // POPULATION_RULE and v.budget.iterations is None
    from rlns.cli.help import make_run_help

    assert "10 000 evaluations per\n           coordinate" in make_run_help(catalogue.CONF_DIR, [])


def test_the_summary_line_never_wraps_in_a_narrow_non_terminal(tmp_path):
    import os
    import re

    out = call(
        "rlns.cli.run",
        ["problem=himmelblau", "algorithm=cde", "budget.population=40", "budget.iterations=5", "seeds=2", "runner.workers=1",
         "runner.progress=false", f"runner.results_dir={tmp_path}"],
        cwd=ROOT, env={**os.environ, "COLUMNS": "40"},
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert any(re.fullmatch(r"runs 2  PeakRatio \d\.\d{4}  SuccessRate \d\.\d{4}  ANOF \d+\.\d{4}  mean run time \d+\.\d\d s", line)
               for line in out.stdout.splitlines()), out.stdout  # fmt: skip
    assert f"results: {tmp_path}" in out.stdout


def test_league_help_keeps_its_whole_description():
    out = call("rlns.league.table", ["--help"], cwd=ROOT)
    assert out.returncode == 0
    from rlns.league import args

    first_paragraph = " ".join(args.__doc__.replace("``", "").split("\n\n")[0].split())
    assert first_paragraph.endswith("(docs/cec2013.md).") and first_paragraph in " ".join(out.stdout.split())


@pytest.mark.parametrize("start", [
    "from importlib.metadata import entry_points\nentry_points(group='console_scripts')['rlns-league'].load()()",
    "import runpy\nrunpy.run_module('rlns.league', run_name='__main__')",
])  # fmt: skip
def test_league_help_imports_neither_pandas_nor_numpy_nor_numba(start):
    # issue 40, help latency: the installed rlns-league and python -m rlns.league answer --help
    # before rlns.league.table (was 1.0 s of CPU, numba's import most of it; runners/help_latency.py)
    code = (
        f"import sys\nsys.argv = ['rlns-league', '--help']\ntry:\n    {start.replace(chr(10), chr(10) + '    ')}\n"
        "except SystemExit as e:\n    print('exit', e.code)\n"
        "print(sorted(m for m in ('pandas', 'numpy', 'numba', 'rlns.league.table') if m in sys.modules))\n"
    )
    out = _fresh(code)
    assert out.stdout.startswith("usage: rlns-league") and out.stdout.split("\n")[-3:-1] == ["exit 0", "[]"], out.stdout + out.stderr


def test_the_help_cache_is_named_by_the_files_it_is_made_from(tmp_path):
    import os

    from rlns.cli.help import _cache_path

    conf = tmp_path / "conf"
    (conf / "algorithm").mkdir(parents=True)
    entry = conf / "algorithm" / "x.yaml"
    entry.write_text("_target_: a.B\n")
    before = _cache_path(conf, [])
    assert _cache_path(conf, []) == before and _cache_path(conf, ["algorithm=cde"]) != before
    os.utime(entry, ns=(1, 1))  # an edited config: a new text
    assert _cache_path(conf, []) != before
