"""Speed of the vectorised CEC 2013 suite: evaluations per second of every function.

For each function rlns evaluates ``POINTS`` uniform points in one call; each rate is the
best of ``REPEATS`` timings in this process's CPU time (other jobs on a shared machine
disturb it less than wall time). The side-by-side ratio against the organisers' Python
code lives in ``tests/reference_speed.py`` (that code may only be imported by tests);
``make bench`` runs both. Without the official data the benchmark reports nothing.
"""

from __future__ import annotations


import numpy as np

from rlns.problems.cec2013 import FUNCTIONS, make
from rlns.problems.cec2013_data import data_folder
from runners.benchmarks import best_cpu_seconds

POINTS = 100_000
REPEATS = 3


def _best_cpu(fn) -> float:
    return best_cpu_seconds(fn, REPEATS)


def run() -> list[dict]:
    try:
        data_folder(None)
    except Exception as err:  # no data configured: nothing to measure
        return [{"name": "cec2013 suite", "value": "skipped", "note": str(err)[:120]}]
    rows = []
    rng = np.random.default_rng(0)
    for number in FUNCTIONS:
        problem = make(number)
        X = problem.sample_uniform(POINTS, rng)
        rate = POINTS / _best_cpu(lambda: problem.evaluate(X))  # noqa: B023 (timed at once, in this iteration)
        note = f"D={problem.dim}, {POINTS} points per call, best of {REPEATS}"
        rows.append({"name": f"{problem.name} evaluations", "value": rate, "unit": "evals/s (CPU)", "note": note})
    return rows
