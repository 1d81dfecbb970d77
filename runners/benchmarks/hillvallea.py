"""HillVallEA: the port beside the authors' original C++, on the same CEC 2013 functions.

For each function and run (seeds 0..runs-1, the suite's MaxFEs): seconds per run,
evaluations used per run, microseconds per evaluation and the peak ratio at accuracy 1e-5,
for the port and for the original, and the ratio of their times per evaluation. Times are
the process's CPU time of a run on both sides (``time.process_time`` here, ``std::clock`` in
the driver), so that other work on the machine does not enter them. Each run
is timed ``repeats`` times on both sides and its fastest time kept (as ``timeit`` does: the
other times measure the machine's other work); the port makes one untimed run per function
first, so that one-time costs of a fresh interpreter are not billed to the first seed.
Two modes:

- ``full``: both spend their budget (the original's known-optima shortcut switched off by
  the driver; the port as configured by default): the same work, the time ratio that counts;
- ``shortcut``: the original as shipped (it stops once its archive holds the function's
  known number of optima) beside the port with ``stop_at_known_optima=true``.

The original is never part of rlns: build it outside the project with the driver
``runners/benchmarks/hillvallea_original_driver.cpp`` (docs/algorithms/hillvallea.md) and
pass its path:

    python -m runners.benchmarks.hillvallea --original CHECKOUT/hillvallea_driver \
        --functions 1,4,7 --runs 3 --modes full,shortcut
    RLNS_HILLVALLEA_ORIGINAL=/path/to/hillvallea_driver python -m runners.bench hillvallea

Without ``--original`` only the port is timed. Needs the official CEC 2013 data
(``RLNS_CEC2013_DATA``); the original reads its own copy from its checkout (``--original-dir``,
default: the binary's folder).
"""

from __future__ import annotations

import argparse
import os
import subprocess
from pathlib import Path

import numpy as np

from rlns.algorithms.hillvallea import HillVallEA
from rlns.metrics import cec2013_count
from rlns.optimize import minimize
from rlns.problems.cec2013 import make
from rlns.run.warmup import warm_up
from runners.benchmarks import best_cpu_seconds

ACCURACY = 1e-5
MODES = ("full", "shortcut")


def port_runs(function: int, runs: int, mode: str, repeats: int = 1) -> list[dict]:
    problem = make(function)
    shortcut = mode == "shortcut"
    alg = HillVallEA(stop_at_known_optima=shortcut)  # holds no run state: one serves every run
    warm_up(alg)  # the compiled kernels, as rlns-run takes them (else the numpy path, rlns/algorithms/kernel_path.py)
    minimize(alg, problem, population=1, seed=runs, max_evaluations=problem.max_evaluations)  # untimed warm-up
    out = []
    for seed in range(runs):
        results = []
        seconds = best_cpu_seconds(
            lambda: results.append(minimize(alg, problem, population=1, seed=seed, max_evaluations=problem.max_evaluations)),  # noqa: B023 (timed at once, in this iteration)
            repeats,
        )
        res = results[-1]
        found = cec2013_count(res.X, res.f, problem, ACCURACY) if len(res.f) else 0
        out.append({"seconds": seconds, "evaluations": res.evaluations, "pr": found / len(problem.global_optima)})
    return out


def original_runs(binary: Path, cwd: Path, function: int, runs: int, mode: str, repeats: int = 1) -> list[dict]:
    args = [str(binary), str(function), str(runs), "0"] + (["full"] if mode == "full" else [])
    out: list[dict] = []
    for _ in range(repeats):
        text = subprocess.run(args, cwd=cwd, check=True, capture_output=True, text=True).stdout
        rows = []
        for line in text.splitlines():
            fields = line.split()  # the original may print words before a run's numbers
            if len(fields) < 9:
                continue
            seed, evals, seconds, _, *prs = fields[-9:]
            rows.append({"seconds": float(seconds), "evaluations": int(evals), "pr": float(prs[-1])})
        if len(rows) != runs:
            raise RuntimeError(f"{binary} printed {len(rows)} runs for F{function}, expected {runs}:\n{text}")
        out = rows if not out else [dict(a, seconds=min(a["seconds"], b["seconds"])) for a, b in zip(out, rows)]
    return out


def _summary(rows: list[dict]) -> dict:
    seconds = sum(r["seconds"] for r in rows)
    evaluations = sum(r["evaluations"] for r in rows)
    return {
        "s_per_run": seconds / len(rows),
        "evaluations_per_run": evaluations / len(rows),
        "us_per_evaluation": seconds / max(evaluations, 1) * 1e6,
        "pr": float(np.mean([r["pr"] for r in rows])),
    }


def measure(functions, runs, modes, binary: Path | None, cwd: Path | None, repeats: int = 1) -> list[dict]:
    rows = []
    for mode in modes:
        for k in functions:
            port = _summary(port_runs(k, runs, mode, repeats))
            note = f"F{k} {mode}, {runs} runs, best of {repeats}"
            for key, unit in (("us_per_evaluation", "us"), ("evaluations_per_run", "evals"), ("s_per_run", "s"), ("pr", "PR@1e-5")):
                rows.append({"name": f"F{k} {mode} port {key}", "value": port[key], "unit": unit, "note": note})
            if binary is None:
                continue
            orig = _summary(original_runs(binary, cwd, k, runs, mode, repeats))
            for key, unit in (("us_per_evaluation", "us"), ("evaluations_per_run", "evals"), ("s_per_run", "s"), ("pr", "PR@1e-5")):
                rows.append({"name": f"F{k} {mode} original {key}", "value": orig[key], "unit": unit, "note": note})
            rows.append({
                "name": f"F{k} {mode} port/original time per evaluation",
                "value": port["us_per_evaluation"] / orig["us_per_evaluation"],
                "unit": "x",
                "note": f"{note}; target <= 5",
            })
    return rows


def _original_from_env() -> tuple[Path | None, Path | None]:
    binary = os.environ.get("RLNS_HILLVALLEA_ORIGINAL")
    if not binary:
        return None, None
    cwd = os.environ.get("RLNS_HILLVALLEA_ORIGINAL_DIR") or str(Path(binary).parent)
    return Path(binary), Path(cwd)


def run() -> list[dict]:
    """``make bench``: F1, F4, F7 shortcut mode, 3 runs, best of 3 (the original if configured)."""
    binary, cwd = _original_from_env()
    return measure((1, 4, 7), 3, ("shortcut",), binary, cwd, repeats=3)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--original", type=Path, help="the original's driver binary (hillvallea_original_driver.cpp)")
    ap.add_argument("--original-dir", type=Path, help="its working directory (holds CEC2013_niching_benchmark/data)")
    ap.add_argument("--functions", default="1,4,7", help="CEC 2013 function numbers, comma separated")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=1, help="time each run this many times on both sides, keep the fastest")
    ap.add_argument("--modes", default="full,shortcut", help=f"comma separated, of {', '.join(MODES)}")
    a = ap.parse_args(argv)
    modes = a.modes.split(",")
    if set(modes) - set(MODES):
        ap.error(f"--modes: allowed {', '.join(MODES)} (got {a.modes})")
    cwd = a.original_dir or (a.original.parent if a.original else None)
    if a.repeats < 1:
        ap.error(f"--repeats: at least 1 (got {a.repeats})")
    for row in measure([int(k) for k in a.functions.split(",")], a.runs, modes, a.original, cwd, a.repeats):
        shown = f"{row['value']:.4g}" if isinstance(row["value"], float) else row["value"]
        print(f"{row['name']:<55} {shown:>12} {row['unit']:<8} {row['note']}", flush=True)


if __name__ == "__main__":
    main()
