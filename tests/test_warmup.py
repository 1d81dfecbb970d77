"""A row's runtime_s excludes compiling: rlns-run compiles HillVallEA's kernels before the
run's clock starts (rlns/run/warmup.py). Each test runs in a fresh process with an empty
numba cache (NUMBA_CACHE_DIR), and switches compiling off as the timed run starts, so a
kernel the run would still have to compile raises instead of passing silently."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

NO_COMPILE = """
import rlns.run.experiment as E
from rlns.algorithms import neighbour_kernels as C
from rlns.algorithms import hillvallea_kernels as K

real = E.minimize

def minimize(*args, **kwargs):  # the clock starts inside: from here on nothing may compile
    for kernel in (K.estimate_and_sample, K.select_and_adapt, K.farthest_points, C.nearest_rows):
        if not kernel.signatures:
            raise RuntimeError(f"not compiled before the clock: {kernel.__name__}")
        kernel.disable_compile()
    return real(*args, **kwargs)

E.minimize = minimize
"""


def _fresh(code: str, tmp_path) -> subprocess.CompletedProcess:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba_cache")}
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)


@pytest.mark.slow  # compiles the kernels from an empty cache (about 25 s CPU)
@pytest.mark.parametrize("algorithm", ["hillvallea", "crowding_de"])  # crowding_de: cde's crowding_replace calls them
def test_rlns_run_compiles_the_kernels_before_the_clock_with_a_cold_cache(algorithm, tmp_path):
    code = NO_COMPILE + f"""
from hydra import compose, initialize_config_dir
import rlns.config.validation  # registers run_schema, which compose needs
from rlns.cli.run import CONF_DIR, run
with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
    cfg = compose("config", overrides=["algorithm={algorithm}", "problem=himmelblau", "budget.evaluations=4000",
                                       "seeds=1", "runner.workers=1", "runner.progress=false", "runner.results_dir={tmp_path}"])
run(cfg)
from rlns.algorithms import kernel_path
print("ran", K.estimate_and_sample.signatures != [], kernel_path.kernels() is K, kernel_path.neighbour_kernels() is C)
"""
    out = _fresh(code, tmp_path)
    assert out.returncode == 0, out.stderr[-2000:]
    assert "ran True True True" in out.stdout  # the kernels were compiled before the clock, and the run took them
    assert any((tmp_path / "numba_cache").rglob("*.nbi"))  # and the cache really was cold: it was written


def test_without_the_warm_up_the_same_run_fails_to_compile(tmp_path):
    """The check above can fail: with warm_up switched off nothing is compiled before the
    clock (the run would take the numpy path, rlns/algorithms/kernel_path.py)."""
    code = NO_COMPILE + f"""
E.warm_up = lambda algorithm: None
from hydra import compose, initialize_config_dir
import rlns.config.validation  # registers run_schema, which compose needs
from rlns.cli.run import CONF_DIR, run
with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
    cfg = compose("config", overrides=["algorithm=hillvallea", "problem=himmelblau", "budget.evaluations=4000",
                                       "seeds=1", "runner.workers=1", "runner.progress=false", "runner.results_dir={tmp_path}"])
run(cfg)
"""
    out = _fresh(code, tmp_path)
    assert out.returncode != 0 and "not compiled before the clock: estimate_and_sample" in out.stderr + out.stdout


def test_find_optima_never_compiles_the_kernels(tmp_path):
    """issue 21: a first find_optima call in a fresh install compiled for 27 s CPU. It takes
    the numpy path now (same numbers, tests/test_hillvallea_kernels.py): the kernels'
    module is never imported and numba's cache gets no HillVallEA entry."""
    code = """
import sys
from rlns import find_optima
from rlns.algorithms import kernel_path
res = find_optima(lambda x: (x[0] ** 2 + x[1] - 11) ** 2 + (x[0] + x[1] ** 2 - 7) ** 2, [(-6, 6), (-6, 6)], seed=0)
compiled = [m for m in ("rlns.algorithms.hillvallea_kernels", "rlns.algorithms.neighbour_kernels") if m in sys.modules]
print("found", len(res.x), "kernels", compiled, kernel_path.kernels().__name__)
"""
    out = _fresh(code, tmp_path)
    assert out.returncode == 0, out.stderr[-2000:]
    assert "found 4 kernels [] rlns.algorithms.hillvallea_numpy" in out.stdout
    assert not [p for p in (tmp_path / "numba_cache").rglob("*") if "kernels" in p.name]
