"""Issue 23's moonshot, first measurement: a two-member portfolio emulated from two runs.

HillVallEA runs on a share ``q`` of the suite's MaxFEs, then RS-CMSA-ESII on the rest
(same seed, independent runs); the portfolio answers with the union of the two answers.
Per function it prints each member's peak ratio and the union's (the mean over runs and
the five accuracy levels of found / optima, the league's PR), so the union's gain on
one function can be weighed against what the shorter budgets cost elsewhere. A
measurement of the idea, not a league entry: the members do not share what they found.

    python -m runners.moonshot_portfolio --share 0.5 --functions 14,20 --seeds 10
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from rlns.catalogue import get_algorithm
from rlns.config.validation import Budget, resolve_budget
from rlns.metrics import cec2013_count
from rlns.optimize import minimize
from rlns.problems.cec2013 import ACCURACY_LEVELS, make
from rlns.run.warmup import warm_up

FIRST, SECOND = "hillvallea", "rs_cmsa_esii"


def peak_ratio(X: np.ndarray, f: np.ndarray, problem) -> float:
    """Found / optima, the mean over the five accuracy levels (CEC 2013 procedure)."""
    return float(np.mean([cec2013_count(X, f, problem, a) for a in ACCURACY_LEVELS.values()])) / len(problem.global_optima)


def run_member(name: str, problem, seed: int, budget: int):
    algorithm = get_algorithm(name)
    population = resolve_budget(Budget(population=None, evaluations=budget), algorithm, problem).population  # as +experiment=cec2013
    return minimize(algorithm, problem, population=population, seed=seed, max_evaluations=budget)


def measure(function: int, share: float, seeds: int) -> dict[str, float]:
    problem = make(function)
    first_budget = int(share * problem.max_evaluations)
    rows = []
    for seed in range(seeds):
        a = run_member(FIRST, problem, seed, first_budget)
        b = run_member(SECOND, problem, seed, problem.max_evaluations - first_budget)
        union = peak_ratio(np.vstack([a.X, b.X]), np.concatenate([a.f, b.f]), problem)
        rows.append((peak_ratio(a.X, a.f, problem), peak_ratio(b.X, b.f, problem), union))
    first, second, union = np.mean(rows, axis=0)
    return {FIRST: first, SECOND: second, "union": union}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--share", type=float, default=0.5, help="HillVallEA's share of MaxFEs (0 < share < 1)")
    parser.add_argument("--functions", default="14,20", help="comma-separated CEC 2013 function numbers")
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0 .. N-1")
    args = parser.parse_args(argv)
    if not 0.0 < args.share < 1.0:
        parser.error(f"--share must lie in (0, 1) (got {args.share})")
    warm_up(get_algorithm(FIRST))
    print(f"| F | {FIRST} on {args.share:g} MaxFEs | {SECOND} on the rest | union | CPU s |")
    print("|---|---|---|---|---|")
    for function in (int(x) for x in args.functions.split(",")):
        start = time.process_time()
        m = measure(function, args.share, args.seeds)
        print(f"| {function} | {m[FIRST]:.3f} | {m[SECOND]:.3f} | {m['union']:.3f} | {time.process_time() - start:.0f} |", flush=True)


if __name__ == "__main__":
    main()
