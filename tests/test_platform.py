"""Every row names its platform; tables state the platforms they pool and name a cell that
pools several; the portable mode pins what decides bits (issue 24, docs/reproducibility.md)."""

from __future__ import annotations

import json
import os
import platform
import re
import subprocess
import sys

import pandas as pd
import pyarrow.parquet as pq
import pytest

from rlns.run import platform as platform_info
from rlns.run.platform import COLUMNS, PLATFORM_KEYS, PORTABLE_ENV, platform_columns
from rlns.report.platform import describe_platforms, platform_mixes

from tests.conftest import ROOT
from tests.inprocess import call


def _columns_in(env: dict) -> dict:
    """platform_columns() of a fresh process started with ``env`` (none of the pins inherited)."""
    full = {k: v for k, v in os.environ.items() if k not in PORTABLE_ENV and k != platform_info.PORTABLE_FLAG}
    code = "import json; from rlns.run.platform import platform_columns; print(json.dumps(platform_columns()))"
    out = subprocess.run([sys.executable, "-c", code], env={**full, **env}, capture_output=True, text=True, check=True, cwd=ROOT)
    return json.loads(out.stdout)


def test_the_columns_name_cpu_simd_blas_numba_and_versions():
    info = platform_columns()
    assert list(info) == COLUMNS
    assert info["platform_simd"].startswith("X86_V") or info["platform_simd"]  # numpy's baseline first
    assert "OpenBLAS" in info["platform_blas"] and " threads " in info["platform_blas"]
    for package in ("numpy", "scipy", "numba", "pyarrow", "glibc"):
        assert f"{package} " in info["platform_versions"]
    # the values, not only the names (mutants reading the wrong field survived the above)
    from numpy._core import _multiarray_umath as umath

    assert info["platform_simd"].split("+")[0] == umath.__cpu_baseline__[-1]
    assert f"glibc {platform.libc_ver()[1] or 'none'} " in info["platform_versions"]
    assert all(re.match(r"OpenBLAS \d+\.\d+\S* core ", lib) for lib in info["platform_blas"].split("; "))
    assert re.fullmatch(r"[0-9a-f]{10}", info["platform"]) and not info["platform_cpu"].startswith("model name")


def test_the_digest_follows_what_decides_bits_and_not_the_cpu_name():
    native = _columns_in({})
    for env, key in (
        ({"NPY_DISABLE_CPU_FEATURES": PORTABLE_ENV["NPY_DISABLE_CPU_FEATURES"]}, "platform_simd"),
        ({"OPENBLAS_CORETYPE": "Prescott"}, "platform_blas"),
        ({"OPENBLAS_NUM_THREADS": "1"}, "platform_blas"),
        ({"NUMBA_CPU_NAME": "generic"}, "platform_numba_cpu"),
    ):
        other = _columns_in(env)
        assert other[key] != native[key], env
        assert other["platform"] != native["platform"], env
    assert "platform_cpu" not in PLATFORM_KEYS  # portable rows of two CPU models are one platform


def test_portable_pins_are_in_effect_in_a_process_started_with_them():
    pinned = _columns_in(dict(PORTABLE_ENV))
    assert pinned["platform_portable"] is True and pinned["platform_simd"] == "X86_V2"
    assert all(" core Nehalem threads 1" in f" {lib}" for lib in pinned["platform_blas"].split("; "))
    assert pinned["platform_numba_cpu"] == "generic"


def test_check_portable_refuses_a_process_without_the_pins(monkeypatch):
    for key in PORTABLE_ENV:
        monkeypatch.delenv(key, raising=False)
    with pytest.raises(RuntimeError, match="NPY_DISABLE_CPU_FEATURES"):
        platform_info.check_portable()


def test_portable_is_requested_by_option_or_environment(monkeypatch):
    monkeypatch.delenv(platform_info.PORTABLE_FLAG, raising=False)
    assert platform_info.portable_requested(["runner.portable=true"])
    assert not platform_info.portable_requested(["runner.portable=false", "seeds=2"])
    monkeypatch.setenv(platform_info.PORTABLE_FLAG, "1")
    assert platform_info.portable_requested([])


def _rlns_run(tmp_path, *args, env=None):
    full = {k: v for k, v in os.environ.items() if k not in PORTABLE_ENV and k != platform_info.PORTABLE_FLAG}
    return subprocess.run(
        [sys.executable, "-m", "rlns.cli.run", "problem=himmelblau", "algorithm=ssa_rlns", "budget.population=60",
         "budget.iterations=15", "seeds=2", "runner.workers=1", "runner.progress=false", f"runner.results_dir={tmp_path}", *args],
        capture_output=True, text=True, cwd=ROOT, env={**full, **(env or {})},
    )  # fmt: skip


def _rows(folder):
    return pd.concat([pq.read_table(p).to_pandas() for p in sorted(folder.rglob("seed=*.parquet"))], ignore_index=True)


def test_portable_runs_record_it_and_are_bit_identical_whatever_the_starting_environment(tmp_path):
    """Two 'machines': one starts clean, one with other BLAS and numpy settings already set;
    runner.portable=true overrides both alike, so the final populations agree bit for bit."""
    a = _rlns_run(tmp_path / "a", "runner.portable=true")
    b = _rlns_run(tmp_path / "b", "runner.portable=true", env={"OPENBLAS_CORETYPE": "Prescott", "OPENBLAS_NUM_THREADS": "2"})
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    ra, rb = _rows(tmp_path / "a"), _rows(tmp_path / "b")
    assert ra["platform_portable"].all() and (ra["platform_simd"] == "X86_V2").all()
    assert ra["platform"].tolist() == rb["platform"].tolist()
    assert [list(x) for x in ra["final_X"]] == [list(x) for x in rb["final_X"]]


def test_a_resume_on_another_platform_reuses_the_runs_and_says_so(tmp_path):
    first = _rlns_run(tmp_path, "seeds=1")
    assert first.returncode == 0, first.stderr
    second = _rlns_run(tmp_path, env={"OPENBLAS_NUM_THREADS": "1"})  # another platform digest
    assert second.returncode == 0, second.stderr
    assert "reused 1 finished run of 2" in second.stderr
    assert "1 of these 2 runs were made on another platform" in " ".join(second.stderr.split())
    rows = _rows(tmp_path)
    assert rows["platform"].nunique() == 2
    analyzed = call("rlns.cli.analyze", [tmp_path / "default", "--no-write"], cwd=ROOT)
    assert analyzed.returncode == 0, analyzed.stderr  # pooled, and said: not an error
    assert "pools runs of 2 platforms" in " ".join(analyzed.stderr.split())
    text = " ".join(analyzed.stdout.split())
    assert "platforms: " in text and all(p in text for p in rows["platform"]) and "not bit-reproducible" in text


def test_tables_state_their_platforms_and_name_a_cell_that_pools_two():
    runs = pd.DataFrame(
        {
            "problem": ["p"] * 3 + ["q"], "algorithm": ["a"] * 4, "cfg_hash": ["h"] * 4,
            "platform": ["aaa", "aaa", "bbb", "aaa"], "platform_cpu": ["X"] * 4, "platform_simd": ["X86_V2"] * 4,
            "platform_blas": ["OpenBLAS"] * 4, "platform_portable": [False] * 4,
        }
    )  # fmt: skip
    text = describe_platforms(runs)
    assert "aaa (X, native" in text and "bbb" in text and "not bit-reproducible" in text
    (message,) = platform_mixes(runs, ["problem", "algorithm", "cfg_hash"])
    assert message.startswith("problem=p") and "2 platforms" in message and "aaa (2 runs)" in message
    assert platform_mixes(runs[runs.platform == "aaa"], ["problem", "algorithm", "cfg_hash"]) == []
    assert "several" not in describe_platforms(runs[runs.platform == "aaa"])


def test_rows_written_before_the_platform_was_recorded_count_as_unrecorded():
    runs = pd.DataFrame({"problem": ["p", "p"], "algorithm": ["a", "a"], "cfg_hash": ["h", "h"], "platform": [None, "aaa"],
                         "platform_cpu": [None, "X"], "platform_simd": [None, "X86_V2"], "platform_blas": [None, "B"],
                         "platform_portable": [None, True]})  # fmt: skip
    assert "unrecorded (1 runs" in describe_platforms(runs)
    assert "unrecorded (1 runs)" in platform_mixes(runs, ["problem", "algorithm", "cfg_hash"])[0]


def test_a_tables_platforms_are_listed_in_digest_order_whatever_the_rows_order():
    runs = pd.DataFrame({"platform": ["bbb", "aaa", "bbb"], "platform_cpu": ["Y", "X", "Y"], "platform_simd": ["V"] * 3,
                         "platform_blas": ["B"] * 3, "platform_portable": [False] * 3})  # fmt: skip
    text = describe_platforms(runs)
    assert text.index("aaa (X") < text.index("bbb (Y") and "bbb (Y, native, numpy V, B; 2 runs)" in text


def test_check_portable_refuses_pins_set_after_numpy_was_imported(monkeypatch):
    if platform_columns()["platform_simd"] == "X86_V2":
        pytest.skip("this test process was started with the pins: they are in effect")
    for key, value in PORTABLE_ENV.items():
        monkeypatch.setenv(key, value)
    assert platform_info.portable_env_missing() == {}
    with pytest.raises(RuntimeError, match="here: simd"):  # set, but numpy chose its SIMD before
        platform_info.check_portable()
