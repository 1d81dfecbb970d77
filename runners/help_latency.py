"""The latency of ``--help`` with an empty cache (issue 40, item 7): each command of this
environment in a fresh process with a fresh ``HOME`` and no ``XDG_CACHE_HOME`` (as the first
call after an install), its CPU time (user + system, from ``getrusage``) and wall time,
the median of ``--repeat`` calls. A benchmark, not a test: the figures depend on the machine
and its load.

    python -m runners.help_latency [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

COMMANDS = {"rlns-run": "rlns.cli.run", "rlns-analyze": "rlns.cli.analyze", "rlns-league": "rlns.league"}


def measure(module: str) -> tuple[float, float]:
    """(CPU s, wall s) of one ``python -m module --help`` with an empty cache."""
    with tempfile.TemporaryDirectory() as home:
        env = {k: v for k, v in os.environ.items() if k != "XDG_CACHE_HOME"} | {"HOME": home}
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", module, "--help"], env=env, check=True, capture_output=True, cwd=home)
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime, wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print(f"{Path(sys.executable)}; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    for command, module in COMMANDS.items():
        cpu, wall = zip(*(measure(module) for _ in range(args.repeat)))
        print(f"{command} --help: {statistics.median(cpu):.2f} s CPU, {statistics.median(wall):.2f} s wall (median of {args.repeat})")


if __name__ == "__main__":
    main()
