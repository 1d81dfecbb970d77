"""Where a league run's time goes (issue 25, section 3): per (algorithm, function) entry,
the CPU seconds of a run spent evaluating the problem, in the algorithm's own work, and
in the runner's per-job set-up (composing and validating the config, which builds the
problem on its data and checks its optima).

    python -m runners.profile_league --algorithms cde,clpso --functions 1,17,20 --seeds 2

Runs in this process, one worker, the ``+experiment=cec2013`` protocol (population rule,
MaxFEs), with the compiled kernels warmed as ``rlns-run`` warms them. CPU time of this
process (``time.process_time``); the evaluation share is timed around every
``problem.evaluate`` call. ``--cprofile N`` also prints the N costliest
functions of the runs (by own time). Prints one line per entry; writes nothing.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import time

from hydra import compose, initialize_config_dir

from rlns import catalogue
from rlns.config.validation import validate
from rlns.optimize import minimize
from rlns.conf import CONF_DIR
from rlns.run.warmup import warm_up
from runners.benchmarks.algorithms import Timed


def league_entry(algorithm: str, function: int) -> tuple:
    """``(algorithm, problem, minimize's budget keywords)`` of one league cell under the
    ``+experiment=cec2013`` protocol, the kernels warmed as rlns-run warms them (else
    HillVallEA's numpy path). Needs Hydra initialised on ``CONF_DIR``."""
    cfg = compose("config", overrides=["+experiment=cec2013", f"algorithm={algorithm}", f"problem.function={function}"])
    v = validate(cfg)
    algo, problem = catalogue.build({"algorithm": v.algorithm_cfg, "problem": v.problem_cfg})
    warm_up(algo)
    b = v.budget
    return algo, problem, {"population": b.population, "iterations": b.iterations, "max_evaluations": b.evaluations}


def profile_entry(algorithm: str, function: int, seeds: int, profiler: cProfile.Profile | None) -> dict:
    cpu = time.process_time()
    algo, problem, budget = league_entry(algorithm, function)
    setup = time.process_time() - cpu
    timed = Timed(problem, clock=time.process_time)  # CPU time spent evaluating
    run_cpu = 0.0
    for seed in range(seeds):
        start = time.process_time()
        if profiler is not None:
            profiler.enable()
        minimize(algo, timed, seed=seed, **budget)
        if profiler is not None:
            profiler.disable()
        run_cpu += time.process_time() - start
    return {"setup_s": setup, "run_s": run_cpu / seeds, "evaluate_s": timed.seconds / seeds}


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--algorithms", default="cde,clpso,cnmm,wsa_ic,ssa_rlns")
    ap.add_argument("--functions", default="1,5,14,17,20")
    ap.add_argument("--seeds", type=int, default=1)
    ap.add_argument("--cprofile", type=int, default=0, help="print the N costliest functions (own time)")
    args = ap.parse_args(argv)
    profiler = cProfile.Profile() if args.cprofile else None
    print(f"{'algorithm':>16} {'F':>3} {'setup s':>8} {'run s':>8} {'evaluate':>9} {'algorithm':>10}")
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        for algorithm in args.algorithms.split(","):
            for function in map(int, args.functions.split(",")):
                r = profile_entry(algorithm, function, args.seeds, profiler)
                share = r["evaluate_s"] / r["run_s"]
                times = f"{r['setup_s']:8.2f} {r['run_s']:8.2f} {share:9.0%} {1 - share:10.0%}"
                print(f"{algorithm:>16} {function:>3} {times}", flush=True)
    if profiler is not None:
        pstats.Stats(profiler).sort_stats("tottime").print_stats(args.cprofile)


if __name__ == "__main__":
    main()
