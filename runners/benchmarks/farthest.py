"""HillVallEA's farthest-point selection: the compiled blocks against the numpy path.

The league profile (docs/cec2013.md, 2026-12-23) put 60-80 % of a HillVallEA run in the
greedy scattered subset of its large samples (``hillvalley.farthest_subset``: keep n of 2n
uniform candidates). This times the compiled kernel (blocks of rows in leaf order with
bounding boxes, SIMD distances; ``hillvallea_kernels.farthest_points``) against the numpy
path's selection (``hillvallea_numpy.farthest_points``: beyond 4 096 rows, ball queries of
a k-d tree), on uniform samples of the sizes and dimensions league runs reach, keeping
half. Process CPU time, one call each; the kernel is compiled before the clock.

    python -m runners.bench farthest
"""

from __future__ import annotations

import time

import numpy as np
from scipy.spatial import cKDTree

from rlns.algorithms import hillvallea_kernels, hillvallea_numpy

SHAPES = ((2, 8192), (3, 32768), (10, 8192), (20, 8192))  # (dimension, candidates)


def cpu(fn, *args) -> tuple[float, np.ndarray]:
    start = time.process_time()
    out = fn(*args)
    return time.process_time() - start, out


def run() -> list[dict]:
    hillvallea_kernels.compile_all()
    rows = []
    for dim, size in SHAPES:
        X = np.random.default_rng(dim).random((size, dim))
        Y = X[cKDTree(X).indices]
        numpy_s, a = cpu(hillvallea_numpy.farthest_points, Y, size // 2, 0)
        kernel_s, b = cpu(hillvallea_kernels.farthest_points, Y, size // 2, 0)
        rows.append({
            "name": f"farthest points {dim}-D, {size} rows: numpy path / compiled", "value": numpy_s / kernel_s, "unit": "x",
            "note": f"numpy path {numpy_s:.2f} s, compiled {kernel_s:.3f} s; same points: {np.array_equal(a, b)}",
        })  # fmt: skip
    return rows
