"""Helpers for the reliability suite: run the command-line tools, ``rlns-run`` in this
process (its ``main()``, tests/inprocess.py) unless the test needs a process of its own
(``start_rlns_run``: signals; ``rlns_run(..., process=True)``: an environment numpy reads at
import, the portable restart)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pyarrow.parquet as pq

from tests.inprocess import call

RUN = [sys.executable, "-m", "rlns.cli.run"]
ANALYZE = [sys.executable, "-m", "rlns.cli.analyze"]


def _args(results: Path, overrides: tuple[str, ...]) -> list[str]:
    flags = [o for o in overrides if o.startswith("-")]  # e.g. -m must precede the overrides
    rest = [o for o in overrides if not o.startswith("-")]
    return [*RUN, *flags, f"runner.results_dir={results}", "runner.progress=false", *rest]


def rlns_run(results: Path, *overrides: str, process: bool = False, **kw) -> subprocess.CompletedProcess:
    """``rlns-run`` with ``runner.results_dir=results`` and no progress bar; ``env`` and
    ``cwd`` as for subprocess.run."""
    args = _args(results, overrides)
    if not process:
        return call("rlns.cli.run", args[3:], **kw)
    kw.setdefault("env", os.environ.copy())
    return subprocess.run(args, capture_output=True, text=True, **kw)


def analyze(folder: Path, *flags: str, **kw) -> subprocess.CompletedProcess:
    """``rlns-analyze folder`` in this process; ``env`` and ``cwd`` as for subprocess.run."""
    return call("rlns.cli.analyze", [folder, *flags], **kw)


def hangup_default() -> None:
    """A child's SIGHUP as a terminal's shell starts it (not inherited as ignored from a
    parent under ``nohup``, where rlns rightly leaves it ignored)."""
    signal.signal(signal.SIGHUP, signal.SIG_DFL)


def start_rlns_run(results: Path, *overrides: str) -> subprocess.Popen:
    args = _args(results, overrides)
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=hangup_default)


def run_files(results: Path) -> list[Path]:
    return sorted(p for p in Path(results).rglob("*.parquet") if not p.name.startswith(".tmp-"))


def rows_by_seed(results: Path) -> dict[int, dict]:
    out = {}
    for path in run_files(results):
        row = pq.read_table(path).to_pylist()[0]
        assert row["seed"] not in out, f"seed {row['seed']} present twice"
        out[row["seed"]] = row
    return out
