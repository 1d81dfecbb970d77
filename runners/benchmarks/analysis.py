"""Analysis over many small files: time to tabulate 10^4 run files, before and after
``rlns-analyze compact`` (synthetic rows: 100 individuals in 5-D, 500-iteration history)."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from rlns.report.analysis import load_runs, paper_layout, summarize_cells
from rlns.run.results import compact_problem, run_dir, run_path, write_run

FILES = 10_000


def _row(problem: str, algorithm: str, seed: int, rng) -> dict:
    return {
        "experiment": "bench", "problem": problem, "algorithm": algorithm, "cfg_hash": "0" * 10, "seed": seed,
        "population": 100, "iterations": 500, "evaluations": 50_100, "nonfinite_evaluations": 0,
        "runtime_s": float(rng.random()), "n_global": 25, "found": int(rng.integers(0, 26)), "found_paper": 0,
        "found_cec2013": 0, "accuracy": 0.1, "radius": 1.0, "metric_method": "paper", "instance": "{}",
        "config": "{}", "package_version": "bench", "git_commit": "bench", "started_at": "", "dim": 5,
        "final_X": rng.random(500).tolist(), "final_f": rng.random(100).tolist(),
        "history_best": rng.random(500).tolist(), "history_found": [0] * 500,
    }


def run() -> list[dict]:
    rng = np.random.default_rng(0)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp) / "bench"
        problems, algorithms = [f"cec2015_f{i}" for i in range(1, 11)], [f"alg{j}" for j in range(10)]
        seeds = FILES // (len(problems) * len(algorithms))
        t0 = time.perf_counter()
        for p in problems:
            for a in algorithms:
                folder = run_dir(tmp, "bench", p, a, "0" * 10)
                for s in range(seeds):
                    write_run(run_path(folder, s), _row(p, a, s, rng))
        t_write = time.perf_counter() - t0

        def tabulate() -> float:
            t = time.perf_counter()
            runs, bad = load_runs(root)
            assert not bad and len(runs) == FILES
            paper_layout(summarize_cells(runs))
            return time.perf_counter() - t

        t_many = tabulate()
        t0 = time.perf_counter()
        for folder in sorted(root.glob("problem=*")):
            compact_problem(folder)
        t_compact = time.perf_counter() - t0
        t_compacted = tabulate()
    return [
        {"name": f"write {FILES} run files", "value": t_write, "unit": "s"},
        {"name": f"rlns-analyze table over {FILES} run files", "value": t_many, "unit": "s"},
        {"name": "compact into 10 files", "value": t_compact, "unit": "s"},
        {"name": "rlns-analyze table after compact", "value": t_compacted, "unit": "s"},
    ]
