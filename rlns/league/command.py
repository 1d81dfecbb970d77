"""``rlns-league``, ``python -m rlns.league``: the arguments checked (and ``--help``
answered) by :mod:`rlns.league.args` before :mod:`rlns.league.table` imports pandas, numpy
and the CEC 2013 suite (issue 40: 1.0 s of CPU for ``--help``, most of it numba's import).
"""

from __future__ import annotations

import sys

from rlns.league.args import parse


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] != ["export-runs"]:
        parse(argv)  # exits 0 after --help, 2 after a bad argument
    from rlns.league.table import main as league

    return league(argv)
