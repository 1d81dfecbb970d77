"""``rlns-data check PATH``: does a folder hold a complete benchmark suite?

Reads every problem of the suite from ``PATH`` exactly as a run would (the same readers
and checks: :func:`rlns.problems.cec2015.make`, :func:`rlns.problems.cec2013.make`) and
prints one line per problem as soon as it is read: ``ok`` with the files' digest and
names, or the defect naming the file.

Each problem's check evaluates its listed optima once. The CEC 2013 compositions are numba
kernels compiled on first use: with an empty cache (a fresh install) that compilation took
21 s of the check's 30 s (40 s under load), for 6-8 points per function. This command
therefore runs the kernels' same source interpreted (``NUMBA_DISABLE_JIT=1``, set before
numba is imported): the whole CEC 2013 check reads and evaluates in ~2 s.
The suite is detected from the layout (``input_data/`` and ``optima/``: CEC 2015;
``optima.dat`` or ``data/optima.dat``: CEC 2013), or chosen with ``--suite``.
Exit status: 0 complete; 1 something missing or broken; 2 not a folder / unknown layout.
Where the data is published: README, section Data.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Iterator
from pathlib import Path

from rlns.errors import ConfigError, DataError

SUITES = ("cec2015", "cec2013")


def detect(path: Path) -> str | None:
    if (path / "input_data").is_dir() or (path / "optima").is_dir():
        return "cec2015"
    if (path / "optima.dat").is_file() or (path / "data" / "optima.dat").is_file():
        return "cec2013"
    return None


def check(path: Path, suite: str) -> Iterator[tuple[str, str]]:
    """(problem, ``ok ...`` or the defect) for every problem of ``suite``, one by one."""
    if suite == "cec2015":
        from rlns.problems.cec2015 import PAPER_PROBLEMS, make

        names = [(f"cec2015_f{i}", lambda i=i: make(i, data_dir=path)) for i in PAPER_PROBLEMS]
    else:
        from rlns.problems.cec2013 import FUNCTIONS, make

        names = [(f"cec2013_f{i}", lambda i=i: make(i, data_dir=path)) for i in FUNCTIONS]
    for name, build in names:
        try:
            problem = build()
        except (DataError, ConfigError) as err:
            yield name, str(err).split("; supply the official")[0]  # the how-to once, at the end
        else:
            files = problem.instance.get("files") or []
            yield name, f"ok  sha256 {problem.instance['sha256'][:16]}" + (f"  ({', '.join(files)})" if files else "")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="rlns-data",
        description="Check a folder of official benchmark data (README, section Data: where to get it).",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    cmd = sub.add_parser("check", help="does PATH hold a complete suite? (exit 0 yes, 1 no, 2 bad path)")
    cmd.add_argument("path", type=Path, help="the folder (CEC 2015: holding input_data/ and optima/; CEC 2013: data/)")
    cmd.add_argument("--suite", choices=SUITES, help="default: detected from the layout")
    args = parser.parse_args(argv)
    path = args.path
    if not path.is_dir():
        print(f"error: {path}: not a folder", file=sys.stderr)
        sys.exit(2)
    suite = args.suite or detect(path)
    if suite is None:
        print(
            f"error: {path}: neither a CEC 2015 folder (input_data/, optima/) nor a CEC 2013 one "
            "(optima.dat, or data/optima.dat); give --suite to see what is missing",
            file=sys.stderr,
        )
        sys.exit(2)
    if "numba" not in sys.modules:
        os.environ.setdefault("NUMBA_DISABLE_JIT", "1")  # the module's docstring: no 20-40 s compilation
    results = []
    for name, verdict in check(path, suite):
        print(f"{name:<11}  {verdict}", flush=True)
        results.append((name, verdict))
    bad = sum(not verdict.startswith("ok") for _, verdict in results)
    print(f"{path}: {'complete' if not bad else 'INCOMPLETE'} {suite} suite ({len(results) - bad} of {len(results)} problems read)")
    if bad:
        from rlns.problems import cec2013_data, cec2015_data

        print((cec2015_data if suite == "cec2015" else cec2013_data).HOW_TO_SUPPLY)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
