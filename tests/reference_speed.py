"""``make bench``, second part: the vectorised CEC 2013 suite against the organisers'
Python code, side by side (the reference may only be imported here, under tests/).

Issue 12 asks for at least 50x the reference's evaluations per second on every
composition function (F11-F20). rlns evaluates ``POINTS`` uniform points in one call, the
reference (one point per call, maximising; loaded from the folder beside the data,
``$RLNS_CEC2013_DATA/../reference_python``) evaluates ``REFERENCE_POINTS`` of them in a
loop; each rate is the best of ``REPEATS`` CPU timings. Prints one ratio per function.

    python -m tests.reference_speed
"""

from __future__ import annotations

import os
import sys

import numpy as np

from rlns.problems.cec2013 import FUNCTIONS, make
from rlns.problems.cec2013_data import data_folder
from runners.benchmarks.cec2013 import POINTS, _best_cpu

REFERENCE_POINTS = 300


def main() -> int:
    folder = data_folder(None)
    code = folder.parent / "reference_python"
    if not (code / "cec2013" / "cec2013.py").is_file():
        print(f"no organisers' code at {code}: nothing to compare")
        return 1
    sys.path.insert(0, str(code))
    from cec2013.cec2013 import CEC2013

    rng = np.random.default_rng(0)
    print(f"{'function':>12} {'rlns evals/s':>14} {'reference evals/s':>18} {'ratio':>8}")
    for number in FUNCTIONS:
        problem = make(number)
        X = problem.sample_uniform(POINTS, rng)
        rate = POINTS / _best_cpu(lambda: problem.evaluate(X))  # noqa: B023 (timed at once, in this iteration)
        old = os.getcwd()
        os.chdir(folder.parent)  # the reference reads data/ relative to the working directory
        try:
            ref = CEC2013(number)
        finally:
            os.chdir(old)
        sub = X[:REFERENCE_POINTS]
        ref_rate = REFERENCE_POINTS / _best_cpu(lambda: [ref.evaluate(x) for x in sub])  # noqa: B023 (timed at once)
        print(f"{problem.name:>12} {rate:14.4g} {ref_rate:18.4g} {rate / ref_rate:8.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
