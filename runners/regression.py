"""CI guard on the metrics: a quick suite (three 2-D CEC 2015 functions for every
algorithm, two CEC 2013 functions for a few, reduced budget, fixed seeds) compared with
the committed baseline ``results/baselines/regression.json``. CEC 2015 cells count
optima by the paper's method, CEC 2013 cells by the competition's (accuracy 0.1, rho).

    python -m runners.regression check     # exit 1 and name every cell outside baseline +- tolerance
    python -m runners.regression update    # measure and rewrite the baseline (make baseline)

The guard is two-sided: a cell whose peak ratio moves ABOVE baseline + tolerance fails too
(and says "above"), since a change that lifts results (a rescaled term of eq. (4), say)
changes the algorithm as surely as one that lowers them; record a deliberate change with
``make baseline``.

Tolerance of a cell (written beside its figure in the baseline): with r_s the peak ratio
of seed s and n seeds, ``max(2 sd(r) / sqrt(n), 1 / (K n))`` -- two standard errors of the
mean over the fixed seeds, but never less than one optimum of one run (a cell whose
seeds all agree would otherwise have no tolerance at all). The runs are deterministic, so
an unchanged algorithm reproduces its baseline exactly on one platform; the tolerance
absorbs changes that alter the random stream without making the algorithm worse, and the
last-bit differences between platforms (numpy's SIMD level, libm, BLAS): measured native,
with numpy's dispatch at its X86_V2 baseline and in the portable mode, one cell in 40
moved, by 0.4 of its tolerance (docs/reproducibility.md; ``platform_bits guard --write``
writes results/baselines/platform_spread.json, and tests/test_regression.py fails if a
tolerance is narrower than its cell's spread).
"""

from __future__ import annotations

import json
import math
import sys
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir

from rlns import catalogue, metrics
from rlns.config.validation import validate
from rlns.optimize import minimize
from rlns.run.platform import platform_columns
from rlns.cli.analyze import write_atomic
from rlns.conf import CONF_DIR

ROOT = Path(__file__).resolve().parents[1]
BASELINE = ROOT / "results" / "baselines" / "regression.json"
PROBLEMS = ["cec2015_f2", "cec2015_f4", "cec2015_f7"]
ALGORITHMS = ["ssa_rlns", "pso_rlns", "eo_rlns", "cde", "clpso", "cnmm", "wsa_ic", "ssa", "pso", "eo"]
# CEC 2013 cells: name -> overrides selecting the problem; F6 (Shubert, 18 optima), F12 (CF2, 8)
CEC2013_PROBLEMS = {"cec2013_f6": ["problem=cec2013", "problem.function=6"], "cec2013_f12": ["problem=cec2013", "problem.function=12"]}
CEC2013_ALGORITHMS = ["ssa_rlns", "pso_rlns", "eo_rlns", "cde", "crowding_de"]
SEEDS = list(range(6))
POPULATION, ITERATIONS = 200, 100


def _cell_config(algorithm: str, problem: list[str]) -> dict:
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose("config", overrides=[f"algorithm={algorithm}", *problem])
    v = validate(cfg)
    method = "cec2013" if v.problem.name.startswith("cec2013") else "paper"
    return {"algorithm": v.algorithm_cfg, "problem": v.problem_cfg, "method": method}


def cells() -> dict[str, dict]:
    """Every cell of the suite: ``algorithm/problem`` -> its configs and counting method."""
    out = {f"{a}/{p}": _cell_config(a, [f"problem={p}"]) for p in PROBLEMS for a in ALGORITHMS}
    out.update({f"{a}/{p}": _cell_config(a, o) for p, o in CEC2013_PROBLEMS.items() for a in CEC2013_ALGORITHMS})
    return out


def _found(args: tuple[dict, int]) -> int:
    cfg, seed = args
    algorithm, problem = catalogue.build(cfg)
    res = minimize(algorithm, problem, population=POPULATION, iterations=ITERATIONS, seed=seed)
    return metrics.count_found(res.X, res.f, problem, method=cfg["method"])


def measure(workers: int = 2) -> dict[str, dict]:
    suite = cells()
    jobs = [(cfg, seed) for cfg in suite.values() for seed in SEEDS]
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        found = list(pool.map(_found, jobs, chunksize=2))
    out = {}
    for i, (name, cfg) in enumerate(suite.items()):
        k = len(catalogue.instantiate(cfg["problem"], "problem").global_optima)
        ratios = np.array(found[i * len(SEEDS) : (i + 1) * len(SEEDS)], float) / k
        sd = float(np.std(ratios, ddof=1))
        out[name] = {
            "peak_ratio": float(ratios.mean()),
            "sd_over_seeds": sd,
            "tolerance": max(2 * sd / math.sqrt(len(SEEDS)), 1 / (k * len(SEEDS))),
            "per_seed": ratios.tolist(),
        }
    return out


def update() -> None:
    data = {
        "suite": {
            "problems": PROBLEMS, "algorithms": ALGORITHMS, "cec2013_problems": list(CEC2013_PROBLEMS),
            "cec2013_algorithms": CEC2013_ALGORITHMS, "seeds": SEEDS, "population": POPULATION, "iterations": ITERATIONS,
        },  # fmt: skip
        "tolerance_rule": "max(2 sd(peak ratio over seeds) / sqrt(seeds), 1 / (optima x seeds))",
        "platform": platform_columns(),  # where it was measured (docs/reproducibility.md)
        "cells": measure(),
    }
    BASELINE.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(BASELINE, json.dumps(data, indent=1) + "\n")
    print(f"wrote {BASELINE}")


def compare(base: dict[str, dict], now: dict[str, dict]) -> list[str]:
    """The cells outside baseline +- tolerance (or missing from either side), described
    with the direction of the move."""
    failures = [f"{name}: measured but not in the baseline (make baseline)" for name in now if name not in base]
    for name, b in base.items():
        if name not in now:
            failures.append(f"{name}: in the baseline but not measured")
            continue
        ratio, lo, hi = now[name]["peak_ratio"], b["peak_ratio"] - b["tolerance"], b["peak_ratio"] + b["tolerance"]
        if ratio < lo or ratio > hi:
            direction, sign, bound = ("below", "<", "-") if ratio < lo else ("above", ">", "+")
            failures.append(
                f"{name}: peak ratio {ratio:.4f} {direction} the baseline: {ratio:.4f} {sign} "
                f"{b['peak_ratio']:.4f} {bound} tolerance {b['tolerance']:.4f}"
            )
    return failures


def check() -> list[str]:
    """Measure the suite and compare it with the committed baseline."""
    return compare(json.loads(BASELINE.read_text())["cells"], measure())


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv == ["update"]:
        update()
        return 0
    if argv in ([], ["check"]):
        failures = check()
        for line in failures:
            print(f"REGRESSION {line}")
        print("metrics regression check:", "FAILED" if failures else "ok")
        return 1 if failures else 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main())
