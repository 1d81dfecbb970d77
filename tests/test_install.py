"""The built wheel works outside the checkout: a fresh venv, a temporary folder, no conf/ around.

Builds the wheel (``pip wheel --no-deps``), installs it with its dependencies into a new
virtual environment (pip's cache makes that a copy, not a download, once ``make install``
has run), then from an empty temporary folder runs ``rlns-run`` (its configs come from
the installed package ``rlns.conf``), ``rlns-run --help`` and ``find_optima``.
"""

from __future__ import annotations

import os
import subprocess
import sys
import venv
from pathlib import Path

import pytest

from tests.build_lock import checkout_build_lock

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow


def _run(args, cwd, env=None, timeout=900):
    out = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert out.returncode == 0, f"{args}\n{out.stdout[-3000:]}\n{out.stderr[-3000:]}"
    return out


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    base = tmp_path_factory.mktemp("wheel")
    with checkout_build_lock(tmp_path_factory):
        _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", str(ROOT), "-w", str(base)], cwd=base)
    (wheel,) = base.glob("rlns-*.whl")
    env_dir = base / "venv"
    venv.create(env_dir, with_pip=True)
    bin_dir = env_dir / "bin"
    _run([str(bin_dir / "python"), "-m", "pip", "install", "-q", "--disable-pip-version-check", str(wheel)], cwd=base)
    work = base / "elsewhere"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = f"{bin_dir}{os.pathsep}{env.get('PATH', '')}"
    return bin_dir, work, env


def test_the_installed_rlns_is_the_wheel_and_carries_its_configs(installed):
    bin_dir, work, env = installed
    out = _run([str(bin_dir / "python"), "-c", "import rlns, rlns.conf; print(rlns.__file__); print(rlns.conf.CONF_DIR)"], work, env)
    module, conf = out.stdout.split()
    assert str(ROOT) not in module and Path(module).is_relative_to(bin_dir.parent)
    assert (Path(conf) / "config.yaml").is_file() and (Path(conf) / "problem" / "function.yaml").is_file()


def test_rlns_run_and_its_help_work_from_a_folder_outside_the_checkout(installed):
    bin_dir, work, env = installed
    args = ["problem=himmelblau", "algorithm=cde", "budget.population=40", "budget.iterations=10", "seeds=1",
            "runner.workers=1", "runner.progress=false"]
    _run([str(bin_dir / "rlns-run"), *args], work, env)
    assert len(list((work / "results").rglob("seed=*.parquet"))) == 1
    text = _run([str(bin_dir / "rlns-run"), "--help"], work, env).stdout
    assert "algorithm: cde" in text and "scale_factor = 0.9" in text


def test_find_optima_runs_from_the_installed_package(installed):
    bin_dir, work, env = installed
    code = (
        "from rlns import find_optima\n"
        "res = find_optima(lambda x: (x[0]**2 + x[1] - 11)**2 + (x[0] + x[1]**2 - 7)**2, [(-6, 6), (-6, 6)], seed=0)\n"
        "print(len(res.x), res.nfev)\n"
    )
    found, nfev = _run([str(bin_dir / "python"), "-c", code], work, env).stdout.split()
    assert found == "4" and int(nfev) <= 40_000  # the default budget, 20 000 x d


def test_the_league_ranks_a_users_runs_under_her_working_directory(installed, cec2013_data_dir):
    bin_dir, work, env = installed
    env = {**env, "RLNS_CEC2013_DATA": str(cec2013_data_dir)}
    for k in (1, 2):
        _run([str(bin_dir / "rlns-run"), "+experiment=cec2013", "algorithm=cde", f"problem.function={k}", "seeds=2",
              "budget.evaluations=2000", "experiment_name=mine", "runner.workers=1", "runner.progress=false"], work, env)  # fmt: skip
    _run([str(bin_dir / "rlns-league"), "results/mine", "--other-budgets"], work, env)  # 2 000, not the protocol's
    out = work / "results" / "league"
    assert {p.name for p in out.iterdir()} == {"cec2013.md", "cec2013.csv", "cec2013_tests.csv", "cec2013.png"}
    assert "(other budget)" in (out / "cec2013.md").read_text()  # her entry, flagged
    assert "| hillvallea | **rlns** |" in (out / "cec2013.md").read_text()  # the shipped league cells
    assert not list(bin_dir.parent.rglob("site-packages/results"))
