"""Helpers for the reliability suite: run the real command-line tools in subprocesses."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pyarrow.parquet as pq

RUN = [sys.executable, "-m", "rlns.cli.run"]
ANALYZE = [sys.executable, "-m", "rlns.cli.analyze"]


def _args(results: Path, overrides: tuple[str, ...]) -> list[str]:
    flags = [o for o in overrides if o.startswith("-")]  # e.g. -m must precede the overrides
    rest = [o for o in overrides if not o.startswith("-")]
    return [*RUN, *flags, f"runner.results_dir={results}", "runner.progress=false", *rest]


def rlns_run(results: Path, *overrides: str, **kw) -> subprocess.CompletedProcess:
    args = _args(results, overrides)
    kw.setdefault("env", os.environ.copy())
    return subprocess.run(args, capture_output=True, text=True, **kw)


def start_rlns_run(results: Path, *overrides: str) -> subprocess.Popen:
    args = _args(results, overrides)
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)


def run_files(results: Path) -> list[Path]:
    return sorted(p for p in Path(results).rglob("*.parquet") if not p.name.startswith(".tmp-"))


def rows_by_seed(results: Path) -> dict[int, dict]:
    out = {}
    for path in run_files(results):
        row = pq.read_table(path).to_pylist()[0]
        assert row["seed"] not in out, f"seed {row['seed']} present twice"
        out[row["seed"]] = row
    return out
