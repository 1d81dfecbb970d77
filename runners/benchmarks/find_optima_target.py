"""Issue 21's target for ``rlns.find_optima``: with default settings, every run either
finds >= 95 % of the known minima or does not report success.

The set: 26 functions with known minima, 1-D to 10-D, 1 to 216 of them (the ones
``keep="all"`` must report include local minima; issue 38 added the last ten, rugged
functions with a single global minimum, and a 3-D sphere), each run on ``SEEDS`` seeds with
``find_optima``'s defaults (budget, radius, algorithm, accuracy); only the function's
form differs (``vectorized=True``, which gives the same answer as a scalar ``fun``, see
tests/test_find_optima.py). A known minimum is *found* when a reported point lies within
``MATCH`` x (least distance between two known minima, at most 0.1 x the box diagonal) of
it with a value within ``VALUE_TOL`` of its own.

``python -m runners.benchmarks.find_optima_target`` writes the table into
docs/find_optima.md (between the markers; about 8 min CPU, most of it the 10-D case);
``make bench`` prints the summary of 3 seeds only; ``--algorithm rs_cmsa_esii`` prints the
table of another algorithm on the ``keep="global"`` cases (the docs are left alone), its
success column what the rules would claim (:func:`claims`), the measurement that extends them.
The known minima are exact (analytic), found by L-BFGS-B from a grid of starts
(``_grid_minima``), combined from 1-D ones (separable functions, Shubert's product), or the
literature's, checked when the set is built (``_checked_minimum``).

Griewank runs on [-50, 50]^5, not the usual [-600, 600]^5: there its bowl (0 to 450) dwarfs
the cosines' product (amplitude 1), so the search sees a sphere until its last 0.2 % of
value; on [-50, 50]^5 the bowl spans 0 to 3.1 and the local minima are of comparable depth.
"""

from __future__ import annotations

import dataclasses
import itertools
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import scipy.optimize
import scipy.stats

from runners.benchmarks import replace_block

SEEDS = range(10)
TARGET = 0.95
MATCH = 0.25
VALUE_TOL = 1e-4
DOC = Path(__file__).resolve().parents[2] / "docs" / "find_optima.md"
BEGIN, END = "<!-- target table: begin -->", "<!-- target table: end -->"


@dataclasses.dataclass
class Case:
    name: str
    fun: Callable  # vectorised: (n, d) -> (n,)
    bounds: list
    minima: np.ndarray  # (k, d): the minima a run must report (global, or all for keep="all")
    keep: str = "global"


def _grid_minima(fun, bounds, per_dim: int, only_global: bool) -> np.ndarray:
    """Distinct local minima (or the global ones) of ``fun`` reached by L-BFGS-B from a
    ``per_dim``^d grid of starts (known-minimum lists of this benchmark only)."""
    lower, upper = np.array(bounds, dtype=float).T
    axes = [np.linspace(lo, hi, per_dim) for lo, hi in zip(lower, upper)]
    points, values = [], []
    for start in itertools.product(*axes):
        out = scipy.optimize.minimize(lambda x: float(fun(x[None, :])[0]), np.array(start), method="L-BFGS-B",
                                      bounds=list(zip(lower, upper)), options={"gtol": 1e-10})
        interior = np.all((out.x > lower + 1e-6) & (out.x < upper - 1e-6))
        if interior and all(np.linalg.norm(out.x - p) > 1e-3 for p in points):
            points.append(out.x), values.append(out.fun)
    points, values = np.array(points), np.array(values)
    return points[values <= values.min() + 1e-6] if only_global else points


def _product(values, d: int) -> np.ndarray:
    """The minima of a separable sum: every combination of the 1-D minima."""
    return np.array(list(itertools.product(values, repeat=d)), dtype=float)


def _shubert_minima() -> np.ndarray:
    """Shubert 2-D is ``g(x) g(y)``: its global minima pair a global minimum of ``g`` with a
    global maximum (3 + 3 of each in [-10, 10], so 18)."""
    def g(x):
        return float(np.sum(np.arange(1, 6) * np.cos((np.arange(1, 6) + 1) * x + np.arange(1, 6))))

    low = _grid_minima(lambda X: np.array([g(x[0]) for x in X]), [(-10, 10)], 150, True)[:, 0]
    high = _grid_minima(lambda X: np.array([-g(x[0]) for x in X]), [(-10, 10)], 150, True)[:, 0]
    return np.array([p for a, b in itertools.product(low, high) for p in ((a, b), (b, a))])


def _himmelblau(X):
    return (X[:, 0] ** 2 + X[:, 1] - 11) ** 2 + (X[:, 0] + X[:, 1] ** 2 - 7) ** 2


def _camel(X):
    a, b = X[:, 0], X[:, 1]
    return (4 - 2.1 * a**2 + a**4 / 3) * a**2 + a * b + (-4 + 4 * b**2) * b**2


def _shubert(X):
    j = np.arange(1, 6)
    return np.prod(np.sum(j * np.cos((j + 1) * X[:, :, None] + j), axis=2), axis=1)


def _vincent(X):
    return -np.mean(np.sin(10 * np.log(X)), axis=1)


def _double_well(X):
    return np.sum((X**2 - 1) ** 2, axis=1)


def _rastrigin(X):
    return 10 * X.shape[1] + np.sum(X**2 - 10 * np.cos(2 * np.pi * X), axis=1)


def _branin(X):
    x, y = X[:, 0], X[:, 1]
    return (y - 5.1 / (4 * np.pi**2) * x**2 + 5 / np.pi * x - 6) ** 2 + 10 * (1 - 1 / (8 * np.pi)) * np.cos(x) + 10


def _equal_wells(X):
    return -np.sin(5 * np.pi * X[:, 0]) ** 6


def _holey_himmelblau(X):
    return np.where(X[:, 0] + X[:, 1] > 4.5, np.nan, _himmelblau(X))  # NaN where (3, 2) is


CAMEL = np.array([[0.0898, -0.7126], [-0.0898, 0.7126], [-1.7036, 0.7961], [1.7036, -0.7961], [1.6071, 0.5687], [-1.6071, -0.5687]])
NARROW_WIDE = (np.array([[-3.0, -3.0], [3.0, 3.0], [-3.0, 3.0], [3.0, -3.0]]), np.array([2.0, 0.5, 0.1, 0.03]))


def _narrow_wide(X):
    centres, widths = NARROW_WIDE
    return np.min(np.sum((X[:, None, :] - centres[None]) ** 2, axis=2) / widths**2, axis=1)


def _two_wells(X):
    return (X[:, 0] ** 2 - 1) ** 2 + np.sum(X[:, 1:] ** 2, axis=1)


def _sphere(X):
    return np.sum((X - SPHERE_CENTRE) ** 2, axis=1)


def _schwefel(X):
    return 418.9829 * X.shape[1] - np.sum(X * np.sin(np.sqrt(np.abs(X))), axis=1)


def _levy(X):
    w = 1 + (X - 1) / 4
    inner = np.sum((w[:, :-1] - 1) ** 2 * (1 + 10 * np.sin(np.pi * w[:, :-1] + 1) ** 2), axis=1)
    last = (w[:, -1] - 1) ** 2 * (1 + np.sin(2 * np.pi * w[:, -1]) ** 2)
    return np.sin(np.pi * w[:, 0]) ** 2 + inner + last


def _ackley(X):
    return (-20 * np.exp(-0.2 * np.sqrt(np.mean(X**2, axis=1))) - np.exp(np.mean(np.cos(2 * np.pi * X), axis=1))
            + 20 + np.e)


def _griewank(X):
    return 1 + np.sum(X**2, axis=1) / 4000 - np.prod(np.cos(X / np.sqrt(np.arange(1, X.shape[1] + 1))), axis=1)


def _styblinski_tang(X):
    return 0.5 * np.sum(X**4 - 16 * X**2 + 5 * X, axis=1)


def _michalewicz(X):
    i = np.arange(1, X.shape[1] + 1)
    return -np.sum(np.sin(X) * np.sin(i * X**2 / np.pi) ** 20, axis=1)  # m = 10


SPHERE_CENTRE = np.array([1.0, -2.0, 0.5])  # off the box's centre: no search gains from starting there


def _checked_minimum(fun, bounds, literature, value, x_tol: float, f_tol: float, separable: bool) -> np.ndarray:
    """The global minimum of ``fun`` (1, d), checked against the literature's point and value.

    ``separable`` (a sum of one function per coordinate): each coordinate's global minimum on
    a 100 001-point grid (the other coordinates held at the literature's point), refined by
    Brent's method within a grid step; L-BFGS-B from the literature's point must end within
    ``x_tol`` of it and no lower, and it must lie within ``x_tol`` and ``f_tol`` of the
    literature. Otherwise (Levy, Ackley, Griewank: sums of non-negative terms, 0 at the
    point) the point itself must give 0. Either way no point of 4096 Sobol points may be
    lower. Raises RuntimeError when a check fails (a wrong formula or literature value), so
    no table is measured against it."""
    lower, upper = np.array(bounds, dtype=float).T
    point = np.array(literature, dtype=float)
    if separable:
        for i in range(len(point)):
            grid = np.tile(point, (100_001, 1))
            grid[:, i] = np.linspace(lower[i], upper[i], 100_001)
            at, step = grid[np.argmin(fun(grid)), i], (upper[i] - lower[i]) / 100_000

            def along(t, i=i):
                x = point.copy()
                x[i] = t
                return float(fun(x[None, :])[0])

            point[i] = scipy.optimize.minimize_scalar(along, bounds=(max(at - step, lower[i]), min(at + step, upper[i])),
                                                      method="bounded", options={"xatol": 1e-12}).x
        descent = scipy.optimize.minimize(lambda x: float(fun(x[None, :])[0]), np.array(literature, dtype=float),
                                          method="L-BFGS-B", bounds=list(zip(lower, upper)), options={"gtol": 1e-12})
        if np.abs(descent.x - point).max() > x_tol or descent.fun < float(fun(point[None, :])[0]) - 1e-12:
            raise RuntimeError(f"{fun.__name__}: L-BFGS-B from the literature ({descent.x}) misses the grid's {point}")
    best = float(fun(point[None, :])[0])
    sobol = lower + (upper - lower) * scipy.stats.qmc.Sobol(len(point), seed=0).random(4096)
    if np.abs(point - literature).max() > x_tol or abs(best - value) > f_tol or fun(sobol).min() < best:
        raise RuntimeError(f"{fun.__name__}: minimum {point} of value {best} is not the literature's {literature}, {value}")
    return point[None, :]


def cases() -> list[Case]:
    from rlns.problems.toy import _HIMMELBLAU_OPTIMA

    vincent = np.exp((np.pi / 2 + 2 * np.pi * np.arange(-2, 4)) / 10)  # sin(10 log x) = 1
    michalewicz_5 = [2.202906, 1.570796, 1.284992, 1.923058, 1.720470]
    return [
        Case("equal wells 1-D", _equal_wells, [(0, 1)], np.array([[0.1], [0.3], [0.5], [0.7], [0.9]])),
        Case("Vincent 1-D", _vincent, [(0.25, 10)], vincent[:, None]),
        Case("Himmelblau", _himmelblau, [(-6, 6)] * 2, _HIMMELBLAU_OPTIMA),
        Case("Himmelblau, NaN region", _holey_himmelblau, [(-6, 6)] * 2, _HIMMELBLAU_OPTIMA[1:]),
        Case("six-hump camel back", _camel, [(-3, 3), (-2, 2)], CAMEL[:2]),
        Case("camel back, keep=all", _camel, [(-3, 3), (-2, 2)], CAMEL, "all"),
        Case("Branin", _branin, [(-5, 10), (0, 15)], np.array([[-np.pi, 12.275], [np.pi, 2.275], [9.42478, 2.475]])),
        Case("narrow + wide basins", _narrow_wide, [(-5, 5)] * 2, NARROW_WIDE[0]),
        Case("Shubert 2-D", _shubert, [(-10, 10)] * 2, _shubert_minima()),
        Case("Vincent 2-D", _vincent, [(0.25, 10)] * 2, _product(vincent, 2)),
        Case("Vincent 3-D", _vincent, [(0.25, 10)] * 3, _product(vincent, 3)),
        Case("double wells 3-D", _double_well, [(-2, 2)] * 3, _product([-1.0, 1.0], 3)),
        Case("double wells 5-D", _double_well, [(-2, 2)] * 5, _product([-1.0, 1.0], 5)),
        Case("Rastrigin 1-D, keep=all", _rastrigin, [(-5.12, 5.12)], _grid_minima(_rastrigin, [(-5.12, 5.12)], 41, False), "all"),
        Case("Rastrigin 2-D, keep=all", _rastrigin, [(-5.12, 5.12)] * 2, _product(_grid_minima(_rastrigin, [(-5.12, 5.12)], 41, False)[:, 0], 2), "all"),
        Case("two wells 10-D", _two_wells, [(-2, 2)] * 10, np.array([[-1.0] + [0.0] * 9, [1.0] + [0.0] * 9])),
        # single global minimum, rugged (issue 38): success must not be claimed on a local one
        Case("sphere 3-D", _sphere, [(-5, 5)] * 3, _checked_minimum(_sphere, [(-5, 5)] * 3, SPHERE_CENTRE, 0, 1e-6, 1e-12, True)),
        Case("Rastrigin 5-D", _rastrigin, [(-5.12, 5.12)] * 5, _checked_minimum(_rastrigin, [(-5.12, 5.12)] * 5, [0] * 5, 0, 1e-6, 1e-12, True)),
        Case("Schwefel 2-D", _schwefel, [(-500, 500)] * 2, _checked_minimum(_schwefel, [(-500, 500)] * 2, [420.9687] * 2, 0, 1e-4, 1e-4, True)),
        Case("Schwefel 5-D", _schwefel, [(-500, 500)] * 5, _checked_minimum(_schwefel, [(-500, 500)] * 5, [420.9687] * 5, 0, 1e-4, 1e-4, True)),
        Case("Levy 5-D", _levy, [(-10, 10)] * 5, _checked_minimum(_levy, [(-10, 10)] * 5, [1] * 5, 0, 0, 1e-12, False)),
        Case("Ackley 5-D", _ackley, [(-32.768, 32.768)] * 5, _checked_minimum(_ackley, [(-32.768, 32.768)] * 5, [0] * 5, 0, 0, 1e-12, False)),
        Case("Griewank 5-D", _griewank, [(-50, 50)] * 5, _checked_minimum(_griewank, [(-50, 50)] * 5, [0] * 5, 0, 0, 1e-12, False)),
        Case("Styblinski-Tang 4-D", _styblinski_tang, [(-5, 5)] * 4,
             _checked_minimum(_styblinski_tang, [(-5, 5)] * 4, [-2.903534] * 4, -39.16617 * 4, 1e-6, 1e-4, True)),
        Case("Michalewicz 2-D", _michalewicz, [(0, np.pi)] * 2, _checked_minimum(_michalewicz, [(0, np.pi)] * 2, [2.20, 1.57], -1.8013, 5e-3, 1e-4, True)),
        Case("Michalewicz 5-D", _michalewicz, [(0, np.pi)] * 5, _checked_minimum(_michalewicz, [(0, np.pi)] * 5, michalewicz_5, -4.687658, 1e-5, 1e-6, True)),
    ]


def found(case: Case, res) -> int:
    """Known minima of ``case`` with a reported point near it and no worse than VALUE_TOL."""
    lower, upper = np.array(case.bounds, dtype=float).T
    M = case.minima
    gaps = np.where(np.eye(len(M), dtype=bool), np.inf, np.linalg.norm(M[:, None] - M[None], axis=2))
    near = MATCH * min(gaps.min(initial=np.inf), 0.1 * np.linalg.norm(upper - lower))
    fM = case.fun(M)
    if len(res.x) == 0:
        return 0
    dist = np.linalg.norm(res.x[None, :, :] - M[:, None, :], axis=2)
    good = (dist <= near) & (res.fun[None, :] <= fM[:, None] + VALUE_TOL)
    return int(good.any(axis=1).sum())


def claims(res) -> bool:
    """What the success rules claim of a run: ``res.success`` for the algorithm they were
    measured with; for another (whose ``success`` is never True), what it would be."""
    return bool(len(res.x) and res.confirmed and res.saturated and not res.unpolished)


def measure(case: Case, seeds=SEEDS, algorithm: str | None = None) -> list[dict]:
    """``algorithm``: find_optima's default when None; a name is used for ``keep="global"``
    cases only (the ``keep="all"`` ones keep their default, the one that reports local minima)."""
    from rlns import find_optima

    chosen = algorithm if case.keep == "global" else None
    rows = []
    for seed in seeds:
        start = time.process_time()
        res = find_optima(case.fun, case.bounds, vectorized=True, keep=case.keep, seed=seed, algorithm=chosen)
        rows.append({"seed": seed, "found": found(case, res), "known": len(case.minima), "success": claims(res),
                     "saturated": bool(res.saturated), "unpolished": int(res.unpolished), "probe_found": int(res.probe_found), "nfev": int(res.nfev), "cpu_s": time.process_time() - start})
    return rows


def table(results: dict[str, tuple[Case, list[dict]]]) -> str:
    lines = ["| function | d | keep | known | found (min-max) | runs >= 95 % | saturated | probes found more | starts unpolished | success | success below 95 % | nfev (mean) | CPU s / run |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, (case, rows) in results.items():
        f = [r["found"] for r in rows]
        ok = [r["found"] >= TARGET * r["known"] for r in rows]
        succ = [r["success"] for r in rows]
        bad = sum(s and not o for s, o in zip(succ, ok))
        lines.append(f"| {name} | {case.minima.shape[1]} | {case.keep} | {len(case.minima)} | {min(f)}-{max(f)} | "
                     f"{sum(ok)}/{len(rows)} | {sum(r['saturated'] for r in rows)}/{len(rows)} | "
                     f"{sum(r['probe_found'] > 0 for r in rows)}/{len(rows)} | {sum(r['unpolished'] > 0 for r in rows)}/{len(rows)} | {sum(succ)}/{len(rows)} | **{bad}** | {np.mean([r['nfev'] for r in rows]):.0f} | "
                     f"{np.mean([r['cpu_s'] for r in rows]):.2f} |")
    return "\n".join(lines)


BENCH_SEEDS = range(3)  # make bench: a moderate CPU cost (the docs table: SEEDS)


def run() -> list[dict]:
    """``make bench``: the summary over every case on ``BENCH_SEEDS`` (the table: ``main``)."""
    results = {case.name: (case, measure(case, BENCH_SEEDS)) for case in cases()}
    rows = [r for _, rs in results.values() for r in rs]
    bad = sum(r["success"] and r["found"] < TARGET * r["known"] for r in rows)
    return [
        {"name": "runs reporting success below 95 %", "value": bad, "unit": "runs", "note": f"of {len(rows)}; target 0"},
        {"name": "runs reporting success", "value": sum(r["success"] for r in rows), "unit": "runs", "note": f"of {len(rows)}"},
    ]


def main(argv: list[str]) -> None:
    """``[--algorithm NAME] [case name ...]``: every case (or those named) on ``SEEDS``; the
    docs table is rewritten only for every case at the default algorithm."""
    algorithm = None
    if argv[:1] == ["--algorithm"]:
        algorithm, argv = argv[1], argv[2:]
    wanted = set(argv)
    results = {c.name: (c, measure(c, algorithm=algorithm)) for c in cases() if not wanted or c.name in wanted}
    text = table(results)
    print(text)
    if not wanted and algorithm is None:
        replace_block(DOC, BEGIN, END, text)


if __name__ == "__main__":
    main(sys.argv[1:])
