"""Which platform settings change bits (issue 24), and what the portable mode costs.

Each setting is a fresh process started with its environment (numpy reads
``NPY_DISABLE_CPU_FEATURES`` at import, OpenBLAS its core type and threads at load, numba
its CPU name at the first compilation, glibc its tunables at start), so one machine plays
several platforms:

- ``ops``: the sha256 of one operation on one fixed array (float64 exp/log/sin/cos/pow/tanh,
  float32 exp/sin, a row sum, matmul, dot, a scipy solve, a numba loop strict and fastmath);
- ``runs``: found count and the sha256 of the final population of seeded runs
  (ssa_rlns on CEC 2015 F4, the ``make run`` cell; ``--population/--iterations/--seeds``);
- ``cost``: process CPU time per run, native against portable, of three algorithms;
- ``guard``: the CI metrics guard's cells (runners/regression.py) measured under a setting,
  each cell's move from the committed baseline against its tolerance; ``--write`` measures
  them natively, with numpy's dispatch at its X86_V2 baseline and in the portable mode and
  writes ``results/baselines/platform_spread.json``, whose spread per cell
  tests/test_regression.py checks against the cell's tolerance.

    python -m runners.benchmarks.platform_bits ops
    python -m runners.benchmarks.platform_bits runs --seeds 10 --iterations 500
    python -m runners.benchmarks.platform_bits cost
    python -m runners.benchmarks.platform_bits guard --settings "portable (all pins)"
    python -m runners.benchmarks.platform_bits guard --write   # the spread file the guard's test reads
    python -m runners.bench platform_bits      # ops, and runs at a small budget, as rows

Speed figures are process CPU time on a shared machine: compare ratios, not seconds.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

from rlns.run.platform import PORTABLE_ENV

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SETTINGS = {
    "native": {},
    "numpy baseline (X86_V3 off)": {"NPY_DISABLE_CPU_FEATURES": PORTABLE_ENV["NPY_DISABLE_CPU_FEATURES"]},
    "OpenBLAS core Nehalem": {"OPENBLAS_CORETYPE": "Nehalem"},
    "OpenBLAS core Prescott": {"OPENBLAS_CORETYPE": "Prescott"},
    "OpenBLAS core Zen": {"OPENBLAS_CORETYPE": "Zen"},
    "OpenBLAS 1 thread": {"OPENBLAS_NUM_THREADS": "1"},
    "numba generic CPU": {"NUMBA_CPU_NAME": "generic"},
    "glibc libm without FMA": {"GLIBC_TUNABLES": PORTABLE_ENV["GLIBC_TUNABLES"]},
    "portable (all pins)": dict(PORTABLE_ENV),
}


# the guard's platforms (issue 24): native, numpy's dispatch at its X86_V2 baseline, every pin
SPREAD_SETTINGS = ["native", "numpy baseline (X86_V3 off)", "portable (all pins)"]
SPREAD = Path(ROOT) / "results" / "baselines" / "platform_spread.json"


def write_spread(measured: dict[str, dict]) -> None:
    """Write the guard's cells as measured under each setting (``guard --write``), read by
    tests/test_regression.py: every cell's tolerance must cover its spread between them."""
    from rlns.run.experiment import provenance
    from rlns.run.results import write_atomic

    names = list(measured)
    cells = {c: {n: measured[n]["cells"][c]["peak_ratio"] for n in names} for c in measured[names[0]]["cells"]}
    data = {
        "what": "the CI guard's peak ratios (runners/regression.py) under platform settings of one machine",
        "command": "python -m runners.benchmarks.platform_bits guard --write",
        "git_commit": provenance()["git_commit"],
        "settings": {n: SETTINGS[n] for n in names},
        "platforms": {n: measured[n]["platform"] for n in names},
        "cells": cells,
        "spread": {c: max(v.values()) - min(v.values()) for c, v in cells.items()},
    }
    write_atomic(SPREAD, json.dumps(data, indent=1) + "\n")
    print(f"wrote {SPREAD}")


def _digest(a) -> str:
    import numpy as np

    return hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()[:12]


def probe_ops() -> dict[str, str]:
    import numba
    import numpy as np
    import scipy.linalg

    rng = np.random.default_rng(0)
    x = rng.uniform(-50, 50, 1_000_000)
    xp = np.abs(x) + 1e-3
    A, M = rng.standard_normal((2000, 30)), rng.standard_normal((30, 30))

    @numba.njit
    def strict(a):
        s = 0.0
        for v in a:
            s += np.exp(v / 100.0) * v
        return s

    @numba.njit(fastmath=True)
    def fast(a):
        s = 0.0
        for v in a:
            s += v * 1.0000001
        return s

    return {
        "exp f64": _digest(np.exp(x / 10)), "log f64": _digest(np.log(xp)), "sin f64": _digest(np.sin(x)),
        "cos f64": _digest(np.cos(x)), "pow f64": _digest(np.power(xp, 1.7)), "tanh f64": _digest(np.tanh(x / 10)),
        "exp f32": _digest(np.exp(x.astype(np.float32) / 10)), "sin f32": _digest(np.sin(x.astype(np.float32))),
        "sum f64": _digest(x.reshape(1000, 1000).sum(axis=1)), "matmul": _digest(A @ M), "dot": _digest(A.ravel() @ A.ravel()),
        "scipy solve": _digest(scipy.linalg.solve(M @ M.T + np.eye(30), A.T)),
        "numba strict": _digest(np.array([strict(x)])), "numba fastmath": _digest(np.array([fast(x)])),
    }  # fmt: skip


def probe_runs(algorithm: str, problem: str, population: int, iterations: int, seeds: int) -> dict:
    import numpy as np

    from rlns import catalogue
    from rlns import metrics as M
    from rlns.optimize import minimize

    algo, prob = catalogue.get_algorithm(algorithm), catalogue.get_problem(problem)
    out = {}
    for seed in range(seeds):
        t0 = time.process_time()
        res = minimize(algo, prob, population=population, iterations=iterations, seed=seed)
        cpu = time.process_time() - t0
        found = M.count_found(res.X, res.f, prob, 0.1, None) if prob.f_star is not None else None
        out[seed] = {"found": found, "final": _digest(np.asarray(res.state.X)), "cpu_s": cpu}
    return out


def _in_process(env: dict, *args: str) -> dict:
    full = {k: v for k, v in os.environ.items() if k not in PORTABLE_ENV}
    full.update(env)
    cmd = [sys.executable, "-m", "runners.benchmarks.platform_bits", "--probe", *args]
    out = subprocess.run(cmd, env=full, cwd=ROOT, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def compare_ops() -> dict[str, list[str]]:
    """Setting -> the operations whose bits differ from native."""
    base = _in_process({}, "ops")
    return {name: [k for k, v in _in_process(env, "ops").items() if v != base[k]] for name, env in SETTINGS.items() if env}


def compare_runs(population: int, iterations: int, seeds: int, algorithm="ssa_rlns", problem="cec2015_f4") -> dict:
    args = ("runs", algorithm, problem, str(population), str(iterations), str(seeds))
    return {name: _in_process(env, *args) for name, env in SETTINGS.items()}


def run() -> list[dict]:
    """Rows for ``make bench``: the operations each setting changes; runs at a small budget."""
    rows = [{"name": f"bits changed by {k}", "value": len(v), "unit": "ops", "note": ", ".join(v) or "none"} for k, v in compare_ops().items()]
    runs = compare_runs(population=200, iterations=50, seeds=3)
    native = runs["native"]
    for name, seeds in runs.items():
        same = sum(seeds[s]["final"] == native[s]["final"] for s in seeds)
        rows.append({"name": f"F4 seeds bit-identical to native: {name}", "value": same, "unit": f"of {len(seeds)}", "note": "ssa_rlns 200 x 50"})
    return rows


def main(argv: list[str] | None = None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--probe"]:
        kind, *rest = argv[1:]
        if kind == "guard":
            from rlns.run.platform import platform_columns
            from runners import regression

            result = {"cells": regression.measure(), "platform": platform_columns()}
        else:
            result = probe_ops() if kind == "ops" else probe_runs(rest[0], rest[1], *map(int, rest[2:]))
        print(json.dumps(result))
        return
    ap = argparse.ArgumentParser(prog="platform_bits", description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=("ops", "runs", "cost", "guard"))
    ap.add_argument("--population", type=int, default=1000)
    ap.add_argument("--iterations", type=int, default=100)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--settings", default="", help="comma-separated names of SETTINGS (default all)")
    ap.add_argument("--write", action="store_true", help=f"guard: write the spread between settings to {SPREAD.relative_to(ROOT)}")
    args = ap.parse_args(argv)
    if args.what == "ops":
        for name, changed in compare_ops().items():
            print(f"{name:30s} changes: {', '.join(changed) or 'nothing'}")
        return
    if args.what == "guard":
        from runners import regression

        base = json.loads(regression.BASELINE.read_text())["cells"]
        measured = {}
        for name in [s for s in args.settings.split(",") if s] or (SPREAD_SETTINGS if args.write else ["portable (all pins)"]):
            measured[name] = _in_process(SETTINGS[name], "guard")
            now = measured[name]["cells"]
            moves = {c: abs(now[c]["peak_ratio"] - base[c]["peak_ratio"]) for c in base}
            same = sum(now[c]["per_seed"] == base[c]["per_seed"] for c in base)
            print(f"{name}: {same} of {len(base)} cells seed-for-seed equal to the baseline; "
                  f"{sum(m > 0 for m in moves.values())} moved, largest move / tolerance "
                  f"{max(moves[c] / base[c]['tolerance'] for c in base):.2f}; failures: {regression.compare(base, now) or 'none'}")
            for c in sorted(base, key=lambda c: -moves[c] / base[c]["tolerance"])[:8]:
                print(f"  {c}: baseline {base[c]['peak_ratio']:.4f} now {now[c]['peak_ratio']:.4f} "
                      f"move {moves[c]:.4f} tolerance {base[c]['tolerance']:.4f}")
        if args.write:
            write_spread(measured)
        return
    if args.what == "runs":
        wanted = [s for s in args.settings.split(",") if s] or list(SETTINGS)
        ref = None
        for name in wanted:
            seeds = _in_process(SETTINGS[name], "runs", "ssa_rlns", "cec2015_f4", str(args.population), str(args.iterations), str(args.seeds))
            ref = ref or seeds
            found = " ".join(str(seeds[s]["found"]) for s in seeds)
            same = sum(seeds[s]["final"] == ref[s]["final"] for s in seeds)
            digest = hashlib.sha256("".join(seeds[s]["final"] for s in seeds).encode()).hexdigest()[:12]
            print(f"{name:30s} found {found}  populations {digest}  bit-identical to {wanted[0]}: {same}/{len(seeds)}")
        return
    for algorithm, problem in (("ssa_rlns", "cec2015_f4"), ("pso_rlns", "cec2015_f4"), ("cde", "cec2015_f4")):
        times = {}
        for name in ("native", "portable (all pins)"):
            seeds = _in_process(SETTINGS[name], "runs", algorithm, problem, str(args.population), str(args.iterations), str(args.seeds))
            times[name] = sum(s["cpu_s"] for s in seeds.values()) / len(seeds)
        print(f"{algorithm} on {problem} ({args.population} x {args.iterations}, {args.seeds} seeds): CPU s per run "
              f"native {times['native']:.2f}, portable {times['portable (all pins)']:.2f}, "
              f"ratio {times['portable (all pins)'] / times['native']:.2f}")


if __name__ == "__main__":
    main()
