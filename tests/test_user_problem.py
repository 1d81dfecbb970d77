"""A user's own function on the command line: ``rlns-run problem=function problem.target=...``."""

from __future__ import annotations

import json
import textwrap

import pyarrow.parquet as pq
import pytest

from tests.reliability.helpers import rlns_run, run_files

HIMMELBLAU_OPTIMA = "[[3,2],[-2.805118086952745,3.131312518250573],[-3.779310253377747,-3.283185991286170],[3.584428340330492,-1.848126526964404]]"
SMALL = ["algorithm=cde", "budget.population=60", "budget.iterations=30", "seeds=2", "runner.workers=1"]


@pytest.fixture()
def user_file(tmp_path):
    path = tmp_path / "user" / "my_objective.py"
    path.parent.mkdir()
    path.write_text(
        textwrap.dedent(
            """
            import numpy as np

            def himmelblau(x):
                return (x[0] ** 2 + x[1] - 11) ** 2 + (x[0] + x[1] ** 2 - 7) ** 2

            def himmelblau_all(X):
                return (X[:, 0] ** 2 + X[:, 1] - 11) ** 2 + (X[:, 0] + X[:, 1] ** 2 - 7) ** 2

            def words(x):
                return "high"
            """
        )
    )
    return path


def test_a_function_in_a_file_runs_with_metrics_and_its_rows_record_the_target(tmp_path, user_file):
    target = f"problem.target={user_file}:himmelblau"
    known = ["problem.f_star=0", f"problem.optima={HIMMELBLAU_OPTIMA}", "problem.niche_radius=0.5"]
    out = rlns_run(tmp_path / "r", "problem=function", target, "problem.bounds=[[-6,6],[-6,6]]", *known, *SMALL)
    assert out.returncode == 0, out.stderr
    rows = [pq.read_table(p).to_pylist()[0] for p in run_files(tmp_path / "r")]
    assert len(rows) == 2 and all(r["problem"] == "function_himmelblau" for r in rows)
    instance = json.loads(rows[0]["instance"])
    assert instance["target"] == f"{user_file}:himmelblau" and instance["file"] == str(user_file)
    assert len(instance["sha256"]) == 64
    assert all(r["n_global"] == 4 and r["found"] is not None and r["found"] >= 1 for r in rows)


def test_a_module_target_vectorised_matches_the_scalar_file_target(tmp_path, user_file, monkeypatch):
    monkeypatch.setenv("PYTHONPATH", str(user_file.parent))
    common = ["problem=function", "problem.bounds=[[-6,6],[-6,6]]", *SMALL]
    a = rlns_run(tmp_path / "a", *common, "problem.target=my_objective:himmelblau_all", "problem.vectorized=true")
    b = rlns_run(tmp_path / "b", *common, "problem.target=my_objective:himmelblau")
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    fa = [pq.read_table(p).to_pylist()[0]["final_f"] for p in run_files(tmp_path / "a")]
    fb = [pq.read_table(p).to_pylist()[0]["final_f"] for p in run_files(tmp_path / "b")]
    assert fa == fb  # one seed, one stream: the same numbers whichever way fun is called


@pytest.mark.parametrize(
    "overrides, message",
    [
        (["problem.target=no_such_module_xyz:f"], "problem.target: cannot import 'no_such_module_xyz'"),
        (["problem.target={file}:nothere"], "has no attribute 'nothere'"),
        (["problem.target={file}:words"], "problem.target: must return one number per point, got 'high'"),
        (["problem.target=missing_file.py:f"], "problem.target: file 'missing_file.py' not found"),
        (["problem.target={file}:himmelblau", "problem.bounds=[[1,1],[0,2]]"], "problem.bounds[0]: low must be below high"),
        (["problem.target={file}:himmelblau", "problem.bounds=[[0,inf],[0,2]]"], "problem.bounds[0]: bounds must be finite"),
        (["problem.target={file}:himmelblau", "problem.bounds=null"], "problem.bounds: required"),
        (["problem.target={file}:himmelblau", "problem.optima=[[0,0]]"], "problem.f_star: needed with problem.optima"),
    ],
)
def test_bad_user_problems_exit_2_naming_the_field_and_write_nothing(tmp_path, user_file, overrides, message):
    args = [o.format(file=user_file) for o in overrides]
    if not any(a.startswith("problem.bounds") for a in args):
        args.append("problem.bounds=[[-6,6],[-6,6]]")
    out = rlns_run(tmp_path / "r", "problem=function", *args, *SMALL)
    assert out.returncode == 2, out.stderr
    assert message in " ".join(out.stderr.split()), out.stderr
    assert not (tmp_path / "r").exists()


def test_the_data_fallback_warning_prints_once_per_run_as_one_line(tmp_path, monkeypatch):
    monkeypatch.delenv("RLNS_CEC2015_DATA", raising=False)
    args = ["problem=cec2015_f2", "problem.data_dir=null", "algorithm=random_search", "budget.population=20",
            "budget.iterations=2", "seeds=3", "runner.workers=2"]
    out = rlns_run(tmp_path / "r", *args)
    assert out.returncode == 0, out.stderr
    lines = [line for line in out.stderr.splitlines() if "FALLING BACK" in line]
    assert len(lines) == 1 and lines[0].startswith("warning: cec2015_f2: no official CEC 2015 data configured")
    assert "warnings.warn" not in out.stderr and "UserWarning" not in out.stderr


def test_rlns_data_check_tells_a_complete_suite_from_an_incomplete_one(tmp_path, cec_data_dir, cec2013_data_dir):
    import shutil
    import subprocess
    import sys

    import os

    cache = tmp_path / "numba_cache"  # empty, as after a fresh install

    def check(path):
        env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
        return subprocess.run([sys.executable, "-m", "rlns.cli.data", "check", str(path)], capture_output=True, text=True, env=env)

    for folder, suite, n in ((cec_data_dir, "cec2015", 10), (cec2013_data_dir, "cec2013", 20)):
        out = check(folder)
        assert out.returncode == 0 and f"complete {suite} suite ({n} of {n} problems read)" in out.stdout
    lines = out.stdout.splitlines()  # the CEC 2013 check: one line per problem, naming its files
    assert lines[10].startswith("cec2013_f11  ok  sha256 ") and lines[10].endswith("(optima.dat)")
    assert lines[19].endswith("(optima.dat, CF4_M_D20.dat)")
    assert not cache.exists() or not any(cache.rglob("*.nbi"))  # nothing compiled: the check's 20-40 s were numba's
    partial = tmp_path / "partial"
    shutil.copytree(cec_data_dir / "input_data", partial / "input_data")
    shutil.copytree(cec_data_dir / "optima", partial / "optima")
    (partial / "optima" / "optima_positions_3_2D.txt").unlink()
    out = check(partial)
    assert out.returncode == 1 and "INCOMPLETE cec2015 suite (9 of 10" in out.stdout
    assert "cec2015_f4" in out.stdout and "optima_positions_3_2D.txt: file missing" in out.stdout
    assert check(tmp_path / "nowhere").returncode == 2


def test_every_command_answers_help_and_rlns_run_lists_groups_and_parameters_with_defaults():
    import subprocess
    import sys

    from rlns import catalogue
    from rlns.params import describe

    modules = {"rlns-run": "rlns.cli.run", "rlns-ik": "rlns.cli.ik", "rlns-analyze": "rlns.cli.analyze", "rlns-data": "rlns.cli.data"}
    texts = {}
    for command, module in modules.items():
        out = subprocess.run([sys.executable, "-m", module, "--help"], capture_output=True, text=True)
        assert out.returncode == 0 and "usage" in out.stdout.lower(), f"{command}: {out.stderr}"
        texts[command] = out.stdout
    text = texts["rlns-run"]
    assert "algorithm: cde, clpso" in text and "(default ssa_rlns)" in text and "runner: local, ray" in text
    assert "budget.population = 1000" in text and "metrics.accuracy = 0.1" in text
    for name, _default, doc in describe(catalogue.algorithm_class("cde").Params):
        assert f"{name} = " in text and doc.split()[0] in text
    assert " ssa_rlns (rlns.algorithms.ssa_rlns.SSARLNS)" in text and "producer_fraction = 0.2" in text
    assert max(map(len, text.splitlines())) <= 80
