"""RS-CMSA-ES and RS-CMSA-ESII beside HillVallEA: CPU time per evaluation on CEC 2013 functions.

For each function (the suite's MaxFEs, seeds 0..runs-1): microseconds of process CPU time per
evaluation of each algorithm, the ratio to ``hillvallea``'s, and the peak ratio at 1e-5. The
process's CPU time (``time.process_time``) keeps other work on a shared machine out of the
figures, not out of the caches: say the machine's load when quoting them. Each algorithm
makes one short untimed run first (imports, numba compilation).

``--before REV`` also times RS-CMSA(-ESII) as they were at git revision ``REV`` (its ``rlns``
package exported to a temporary folder and run there in a child process, the same clock) and
prints the ratio before / now; ``--evaluations`` caps every run's budget (default: MaxFEs).

    python -m runners.benchmarks.rs_cmsa --functions 1,2,6 --runs 2
    python -m runners.benchmarks.rs_cmsa --functions 6,12,20 --evaluations 40000 --before d662847
    python -m runners.bench rs_cmsa          # functions 1, 6, one run
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tarfile
import tempfile
import time
from io import BytesIO
from pathlib import Path

from rlns.catalogue import get_algorithm
from rlns.metrics import cec2013_count
from rlns.optimize import minimize
from rlns.problems.cec2013 import make
from rlns.run.warmup import warm_up

ALGORITHMS = ("rs_cmsa_esii", "rs_cmsa", "hillvallea")
ACCURACY = 1e-5


def measure(function: int, runs: int, evaluations: int | None = None, algorithms=ALGORITHMS) -> dict[str, tuple[float, float]]:
    """Per algorithm: (microseconds per evaluation, mean peak ratio at 1e-5)."""
    problem = make(function)
    budget = problem.max_evaluations if evaluations is None else min(evaluations, problem.max_evaluations)
    out = {}
    for name in algorithms:
        warm_up(get_algorithm(name))  # hillvallea's compiled kernels, as rlns-run runs it (rlns/run/warmup.py)
        minimize(get_algorithm(name), problem, population=1, seed=runs, max_evaluations=2000)  # untimed warm-up (imports, JIT)
        seconds = used = found = 0
        for seed in range(runs):
            start = time.process_time()
            res = minimize(get_algorithm(name), problem, population=1, seed=seed, max_evaluations=budget)
            seconds += time.process_time() - start
            used += res.evaluations
            found += cec2013_count(res.X, res.f, problem, accuracy=ACCURACY)
        out[name] = (1e6 * seconds / used, found / (runs * len(problem.global_optima)))
    return out


def measure_at(revision: str, function: int, runs: int, evaluations: int | None) -> dict[str, tuple[float, float]]:
    """:func:`measure` of the RS-CMSA entries with the ``rlns`` package of git ``revision``."""
    archive = subprocess.run(["git", "archive", revision, "rlns"], check=True, capture_output=True).stdout
    with tempfile.TemporaryDirectory() as folder:
        tarfile.open(fileobj=BytesIO(archive)).extractall(folder, filter="data")
        code = (  # sys.path: the exported folder (cwd, first), then this checkout (for runners)
            "import json, sys; sys.path.insert(1, sys.argv[1]); from runners.benchmarks.rs_cmsa import ALGORITHMS, measure; "
            "print(json.dumps(measure(int(sys.argv[2]), int(sys.argv[3]), json.loads(sys.argv[4]), ALGORITHMS[:2])))"
        )
        out = subprocess.run([sys.executable, "-c", code, str(Path.cwd()), str(function), str(runs), json.dumps(evaluations)],
                             cwd=folder, check=True, capture_output=True, text=True).stdout
    return {k: tuple(v) for k, v in json.loads(out.splitlines()[-1]).items()}


def run(functions=(1, 6), runs: int = 1, evaluations: int | None = None, before: str | None = None) -> list[dict]:
    rows = []
    for fn in functions:
        m = measure(fn, runs, evaluations)
        old = measure_at(before, fn, runs, evaluations) if before else {}
        base = m["hillvallea"][0]
        for name, (us, pr) in m.items():
            note = f"x{us / base:.2f} hillvallea; PR@1e-5 {pr:.3f} ({runs} run)"
            if name in old:
                note += f"; at {before}: {old[name][0]:.1f} us/eval (x{old[name][0] / us:.2f} now), PR {old[name][1]:.3f}"
            rows.append({"name": f"F{fn} {name}", "value": us, "unit": "us/eval", "note": note})
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--functions", default="1,6")
    ap.add_argument("--runs", type=int, default=1)
    ap.add_argument("--evaluations", type=int, default=None, help="cap on each run's budget (default: the suite's MaxFEs)")
    ap.add_argument("--before", default=None, help="git revision whose RS-CMSA code to time beside today's")
    args = ap.parse_args()
    for row in run(tuple(int(f) for f in args.functions.split(",")), args.runs, args.evaluations, args.before):
        print(f"{row['name']:<18} {row['value']:10.2f} {row['unit']}  {row['note']}")


if __name__ == "__main__":
    main()
