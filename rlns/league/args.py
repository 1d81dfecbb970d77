"""``rlns-league``: entries on the CEC 2013 niching suite ranked beside the published
entrants of the competitions and rlns's own league (docs/cec2013.md).

    rlns-league results/mine [more folders ...]      # your runs (any functions) beside everyone
    rlns-league --results results/mine --reference crowd_de --output league_out
    rlns-league --shipped                             # rlns's shipped league beside the published
    rlns-league --scale paper                         # run rlns's league (50 seeds, MaxFEs), then tables
                                                      # (one campaign: every cell's runs on one pool, rlns.run.campaign)
    rlns-league --scale quick --algorithms ssa_rlns,cde [--seeds N] [--tables-only]
    rlns-league export-runs results/cec2013 --output rlns/data/league_runs.csv.gz

Writes ``cec2013.md``, ``cec2013.csv`` (every cell and one mean row per entry),
``cec2013_tests.csv`` (the run-by-run tests against ``--reference``) and ``cec2013.png``
(the heatmaps) into ``--output``, by default under the working directory:
``results/league/`` (folders), ``results/tables/`` (``--shipped``, ``--scale paper``) or
``results/<scale>_tables/``. Bad input stops before anything is written, with one line
(exit 2 for arguments, 1 for data).
"""

from __future__ import annotations

import argparse
from pathlib import Path

# rlns-league's arguments: parsed, and --help answered, before rlns.league.table imports pandas,
# numpy and the suite (numba); issue 40, help latency (runners/help_latency.py)

ALGORITHMS = [
    "ssa_rlns", "pso_rlns", "eo_rlns", "ssa", "pso", "eo",
    "cde", "crowding_de", "clpso", "cnmm", "wsa_ic", "random_search",
    "hillvallea", "hillvallea_rlns", "ssa_rlns_hv", "rs_cmsa", "rs_cmsa_esii",
]  # fmt: skip  (rlns's league entries; any algorithm rlns-run knows can be run)
SCALES = {"paper": [], "quick": ["seeds=2", "budget.evaluations=20000"]}
VERSIONS = ("latest", "all")  # --versions: rank the latest code of an entry, or each of its versions


def parse(argv: list[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog="rlns-league", description=__doc__.replace("``", ""), formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folders", nargs="*", type=Path, help="results folder(s) with CEC 2013 rows")
    ap.add_argument("--results", action="append", type=Path, default=[], help="a results folder (repeatable)")
    ap.add_argument("--reference", default=None, help="the entry the run-by-run tests compare against (default: your first, alphabetically)")
    ap.add_argument("--output", type=Path, default=None, help="folder for the tables and the figure")
    ap.add_argument("--shipped", action="store_true", help="no folder: rlns's shipped league beside the published entrants")
    ap.add_argument("--no-figure", action="store_true", help="skip cec2013.png")
    ap.add_argument("--scale", choices=list(SCALES), default=None, help="run rlns's own league at this scale (from a checkout)")
    ap.add_argument("--algorithms", default=",".join(ALGORITHMS), help="with --scale: comma-separated algorithms")
    ap.add_argument("--seeds", type=int, default=None, help="with --scale: override the scale's number of seeds")
    ap.add_argument("--workers", type=int, default=2, help="with --scale: worker processes of the league's one pool")
    ap.add_argument("--tables-only", action="store_true", help="with --scale: tables from the runs already there")
    ap.add_argument("--other-budgets", action="store_true", help="test run by run also the entries run at another "
                    "budget than the protocol's MaxFEs (marked '(other budget)'; left out of the tests by default)")  # fmt: skip
    ap.add_argument("--versions", choices=VERSIONS, default="latest", help="an entry with runs of several versions of its "
                    "code: rank the latest (default, the others named) or each as its own entry 'name [code digest]'")  # fmt: skip
    return ap.parse_args(argv)
