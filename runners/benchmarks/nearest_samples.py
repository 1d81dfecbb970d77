"""HillVallEA's rejection test of new candidates: the k-d tree against the all-pairs kernel.

``hillvalley.scattered_sample`` asks, for each of 2N uniform candidates, which ``d + 1`` of
all earlier samples lie nearest. On the league's F18-F20 (10-D, 20-D; up to 32 768 earlier
samples) scipy's k-d tree took about a fifth of a HillVallEA run (docs/cec2013.md, "League
time"): in 10-20 dimensions it prunes little and costs more per pair than comparing every
pair in a compiled loop (``hillvallea_kernels._nearest_all_pairs``). This times both on
uniform samples of the shapes league runs reach, ``d + 1`` neighbours, and says whether the
sets agree; below ``NEAREST_MIN_DIM`` dimensions ``nearest_samples`` keeps the tree.
Process CPU time, one call each; the kernel is compiled before the clock.

    python -m runners.bench nearest_samples
"""

from __future__ import annotations

import numpy as np

from rlns.algorithms import hillvallea_kernels, hillvallea_numpy
from runners.benchmarks.farthest import cpu

SHAPES = ((5, 16384), (8, 16384), (10, 4096), (10, 16384), (20, 8192), (20, 32768))  # (dimension, earlier samples)
CANDIDATES = 4000


def run() -> list[dict]:
    hillvallea_kernels.compile_all()
    rows = []
    for dim, size in SHAPES:
        rng = np.random.default_rng(dim)
        P, Q = rng.random((size, dim)), rng.random((CANDIDATES, dim))
        tree_s, a = cpu(hillvallea_numpy.nearest_samples, P, Q, dim + 1)
        kernel_s, (b, clear) = cpu(hillvallea_kernels._nearest_all_pairs, P, Q, dim + 1)
        same = all(set(x) == set(y) for x, y in zip(a[clear], b[clear]))
        rows.append({
            "name": f"nearest samples {dim}-D, {size} rows, {CANDIDATES} candidates: tree / all pairs", "value": tree_s / kernel_s,
            "unit": "x", "note": f"tree {tree_s:.3f} s, all pairs {kernel_s:.3f} s; {clear.mean():.1%} clear, same sets: {same}",
        })  # fmt: skip
    return rows
