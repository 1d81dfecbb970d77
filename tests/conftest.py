"""Shared fixtures. The official CEC 2015 data is found through RLNS_CEC2015_DATA, or in
../shared/cec2015_niching beside the project; the CEC 2013 data through RLNS_CEC2013_DATA,
or in ../shared/cec2013_niching/data. Tests that need either skip with a clear reason
when it is absent on a developer machine, and FAIL under CI (CI=true), where it must exist.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from rlns.algorithms.base import Task
from rlns.objective import Objective

ROOT = Path(__file__).resolve().parents[1]  # the repository: conf/, results/, docs/
_SHARED = ROOT.parent / "shared" / "cec2015_niching"
if not os.environ.get("RLNS_CEC2015_DATA") and _SHARED.is_dir():
    os.environ["RLNS_CEC2015_DATA"] = str(_SHARED)
_SHARED_2013 = ROOT.parent / "shared" / "cec2013_niching"
if not os.environ.get("RLNS_CEC2013_DATA") and (_SHARED_2013 / "data").is_dir():
    os.environ["RLNS_CEC2013_DATA"] = str(_SHARED_2013 / "data")


@pytest.fixture(scope="session")
def cec_data_dir() -> Path:
    path = os.environ.get("RLNS_CEC2015_DATA")
    if path and Path(path).is_dir():
        return Path(path)
    reason = (
        "official CEC 2015 niching data not found: set RLNS_CEC2015_DATA to the folder "
        "holding input_data/ and optima/"
    )
    if os.environ.get("CI"):
        pytest.fail(reason)
    pytest.skip(reason)


@pytest.fixture(scope="session")
def cec2013_data_dir() -> Path:
    """The folder of the official CEC 2013 files (optima.dat, F*_opt.dat, CF*_M_D*.dat)."""
    path = os.environ.get("RLNS_CEC2013_DATA")
    if path and (Path(path) / "optima.dat").is_file():
        return Path(path)
    reason = "official CEC 2013 niching data not found: set RLNS_CEC2013_DATA to the folder holding optima.dat"
    if os.environ.get("CI"):
        pytest.fail(reason)
    pytest.skip(reason)


@pytest.fixture(scope="session")
def cec2013_reference(cec2013_data_dir):
    """The organisers' Python code (maximisation, one point per call), as an independent
    reference: ``(CEC2013, how_many_goptima)``. It reads ``data/...`` relative to the working
    directory, so each object is built there. Under numpy 2 ``evaluate`` of F1-F3 returns a
    one-element array, which ``how_many_goptima`` cannot store: the wrapper returns a float
    (memoised per point: ``how_many_goptima`` re-evaluates its population at every call)."""
    import sys

    code = cec2013_data_dir.parent / "reference_python"
    if not (code / "cec2013" / "cec2013.py").is_file():
        reason = f"CEC 2013 reference code not found in {code}"
        if os.environ.get("CI"):
            pytest.fail(reason)
        pytest.skip(reason)
    sys.path.insert(0, str(code))
    from cec2013.cec2013 import CEC2013, how_many_goptima

    class Reference:
        def __init__(self, number: int):
            old = os.getcwd()
            os.chdir(cec2013_data_dir.parent)
            try:
                self._f = CEC2013(number)
            finally:
                os.chdir(old)
            self._memo: dict[bytes, float] = {}

        def evaluate(self, x):
            key = np.asarray(x, dtype=float).tobytes()
            if key not in self._memo:
                self._memo[key] = float(np.asarray(self._f.evaluate(x)).reshape(-1)[0])
            return self._memo[key]

        def __getattr__(self, name):
            return getattr(self._f, name)

    return Reference, how_many_goptima


def require_extra(module: str, extra: str):
    """Import ``module`` from an optional extra: skip with the reason where the extra is
    absent (a lean `make install EXTRAS=test`), fail under CI, whose .ci/run installs every extra."""
    try:
        return __import__(module, fromlist=["_"])
    except ImportError:
        reason = f"{module} is missing: pip install -e '.[{extra}]' (make install and .ci/run install it)"
        if os.environ.get("CI"):
            pytest.fail(reason, pytrace=False)
        pytest.skip(reason, allow_module_level=True)


def make_task(problem, population: int, iterations: int = 10, seed: int = 0, objective=Objective) -> Task:
    """A run's Task built by hand, for tests that call init/step directly: its own seeded
    generator and ``objective(problem)`` as the evaluator (a counting Objective by default)."""
    return Task(problem, population, iterations, np.random.default_rng(seed), objective(problem))
