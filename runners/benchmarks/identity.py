"""Bit-identity check across speed work (RS-CMSA-ES / RS-CMSA-ESII by default).

``record`` runs each algorithm on a set of CEC 2013 functions and seeds at a reduced budget and
writes, per run, the evaluations used and a SHA-256 of the answer (``solutions``: archive
positions and values) and of the last generation (``state.X``, ``state.f``) as JSON; ``check``
repeats the runs and lists every run whose digest differs from the recorded one (exit 1), so
that a change meant to leave the arithmetic alone can be shown to leave every bit alone.
``--league`` runs the league's protocol instead (``+experiment=cec2013``: its population
rule and each function's MaxFEs; ``--evaluations`` is then ignored). The compiled kernels
are warmed first, as ``rlns-run`` does (rlns/run/warmup.py).

    python -m runners.benchmarks.identity record results/rs_cmsa_identity.json
    python -m runners.benchmarks.identity check results/rs_cmsa_identity.json
    python -m runners.benchmarks.identity record /tmp/hv.json --league \
        --algorithms hillvallea,ssa_rlns_hv --functions 7,20 --seeds 0,1
    python -m runners.bench identity    # the check against RECORD, if recorded
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

import numpy as np

from rlns.catalogue import get_algorithm
from rlns.optimize import minimize
from rlns.problems.cec2013 import make
from rlns.run.results import write_atomic
from rlns.run.warmup import warm_up

ALGORITHMS = ("rs_cmsa_esii", "rs_cmsa")
FUNCTIONS = (1, 6, 8, 12)
SEEDS = (0, 1, 2)
EVALUATIONS = 20_000
RECORD = Path("results/rs_cmsa_identity.json")


def digest(*arrays: np.ndarray) -> str:
    h = hashlib.sha256()
    for a in arrays:
        a = np.ascontiguousarray(a, dtype=float)
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def budget(name: str, fn: int, evaluations: int | None) -> tuple:
    """``(algorithm, problem, minimize's budget keywords)``, the kernels warmed: ``evaluations``
    at population 1 (an algorithm sizing its own), or, for ``None``, the league's protocol
    (:func:`runners.profile_league.league_entry`)."""
    if evaluations is not None:
        algorithm = get_algorithm(name)
        warm_up(algorithm)
        return algorithm, make(fn), {"population": 1, "max_evaluations": evaluations}
    from hydra import initialize_config_dir

    from rlns.conf import CONF_DIR
    from runners.profile_league import league_entry

    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        return league_entry(name, fn)


def fingerprints(evaluations: int | None, algorithms=ALGORITHMS, functions=FUNCTIONS, seeds=SEEDS) -> dict[str, dict]:
    out = {}
    for name in algorithms:
        for fn in functions:
            algorithm, problem, keywords = budget(name, fn, evaluations)
            for seed in seeds:
                res = minimize(algorithm, problem, seed=seed, **keywords)
                out[f"{name} F{fn} seed {seed}"] = {
                    "evaluations": res.evaluations,
                    "answer": digest(res.X, res.f),
                    "last": digest(res.state.X, res.state.f),
                    "answer_size": len(res.f),
                }
    return out


def differing(recorded: dict) -> list[str]:
    """The recorded runs whose digests differ now (``recorded``: the JSON written by ``record``)."""
    plan = recorded.get("plan", {})
    now = fingerprints(recorded["evaluations"], **{k: tuple(v) for k, v in plan.items()})
    return [k for k, v in recorded["runs"].items() if now.get(k) != v]


def run() -> list[dict]:
    """``make bench``'s row: the runs of :data:`RECORD` still bit-identical (none recorded: say how)."""
    if not RECORD.exists():
        return [{"name": "bit-identical runs", "value": "-", "unit": "", "note": f"no {RECORD}: record it first (module docstring)"}]
    recorded = json.loads(RECORD.read_text())
    bad = differing(recorded)
    n = len(recorded["runs"])
    return [{"name": "bit-identical runs", "value": n - len(bad), "unit": f"of {n}", "note": ", ".join(bad) or f"{RECORD}"}]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode", choices=("record", "check"))
    ap.add_argument("path", type=Path)
    ap.add_argument("--evaluations", type=int, default=EVALUATIONS, help="budget of each run (record only; check uses the recorded one)")
    ap.add_argument("--league", action="store_true", help="the league's protocol instead of --evaluations (record only)")
    ap.add_argument("--algorithms", default=",".join(ALGORITHMS), help="record only")
    ap.add_argument("--functions", default=",".join(map(str, FUNCTIONS)), help="record only")
    ap.add_argument("--seeds", default=",".join(map(str, SEEDS)), help="record only")
    args = ap.parse_args()
    if args.mode == "record":
        evaluations = None if args.league else args.evaluations
        plan = {"algorithms": args.algorithms.split(","), "functions": [int(f) for f in args.functions.split(",")],
                "seeds": [int(s) for s in args.seeds.split(",")]}  # fmt: skip
        runs = fingerprints(evaluations, **plan)
        write_atomic(args.path, json.dumps({"evaluations": evaluations, "plan": plan, "runs": runs}, indent=1))
        print(f"recorded {len(runs)} runs in {args.path}")
        return
    if not args.path.is_file():
        ap.error(f"path: {args.path} not found (write it first with: record {args.path})")
    recorded = json.loads(args.path.read_text())
    bad = differing(recorded)
    for k in bad:
        print(f"DIFFERS {k}")
    budget_used = "the league's protocol" if recorded["evaluations"] is None else f"{recorded['evaluations']} evaluations"
    print(f"{len(recorded['runs']) - len(bad)} of {len(recorded['runs'])} runs bit-identical (recorded at {budget_used})")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
