"""``rlns.find_optima`` side by side with what a user would pick instead (issue 38, item 3).

On the same ten functions with several known minima (the
:class:`~runners.benchmarks.find_optima_target.Case` objects of issue 21's target, 2-D to
5-D, plus double wells 4-D and equal wells 2-D), in one process:

- ``find_optima``: default settings (``vectorized=True``, ``seed``);
- ``scipy.optimize.shgo``: ``sampling_method="sobol"`` (its docs' advice for many minima),
  ``n=256 * d``, ``iters=3``; its ``xl`` / ``funl`` are all the local minima it found. Its
  Sobol points are not scrambled, so it is run once per function whatever the seeds;
- a multistart: L-BFGS-B (finite-difference gradients) from the points of a scrambled
  Sobol sequence (``seed``), one after another, stopped when it has spent find_optima's
  evaluations (the descent under way then is dropped);
- ``find_optima`` again with ``max_evaluations`` = shgo's count (``-`` when that is below
  what find_optima accepts: it raises ConfigError).

No 6-D function: shgo (``n=256 * 6``, ``iters=3``, sobol) on 4 coupled wells in 6-D had
not returned after 3 min 54 s of CPU (the machine loaded), against 54 s for the 5-D
double wells. The single-global functions of the target are left to its own table.

Every evaluation is counted by :class:`Counted` (one point one evaluation, gradients
included). A method's *reported global points* are its minima within find_optima's
threshold (``res.threshold`` of the default run of that seed: ``1e-4`` x the value spread)
of its own best, find_optima's too (``res.fun <= res.fun[0] + res.threshold``: its
``is_global`` marks them only once the best value is confirmed, and the peers confirm
nothing; the table gives find_optima's ``success`` beside). *found* counts the
known minima matched by a reported global point, by :func:`find_optima_target.found`
(within a quarter of the least spacing of the known minima, at most 0.025 x the box
diagonal, and within 1e-4 of the minimum's value); *false* counts reported global points
that match no known minimum (distinct points: a multistart's repeated descents into one
minimum are merged within ``MERGE_SHARE`` x the box diagonal first).

``python -m runners.benchmarks.find_optima_peers [--seeds N] [--cases TEXT ...] [--write]``
prints the table (seeds 0 .. N-1, default 1; cases whose name contains one of the texts,
any case; all when none); ``--write`` puts it into docs/find_optima.md between the markers.
``make bench`` runs ``QUICK`` on seed 0 and prints ratios of evaluations and CPU time.

The command runs itself again with ``OPENBLAS_NUM_THREADS=1`` when that is not set: with
OpenBLAS's default threads on the shared 2-core machine (load 5), each L-BFGS-B step
(scipy's ``setulb``) cost about 6 ms of busy-waiting, and the multistart of six-hump camel
back 5.8 s CPU for 5 000 evaluations against 0.24 s on one thread. Every method runs in
the one process, so all of them get the same setting.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from types import SimpleNamespace

import numpy as np
import scipy.optimize
import scipy.stats

from runners.benchmarks import find_optima_target as target
from runners.benchmarks import replace_block

MERGE_SHARE = 1e-3  # multistart endpoints closer than this x the box diagonal are one point
SOBOL_POINTS = 2**14  # multistart starts drawn (more than any budget here uses)
QUICK = ("Himmelblau", "double wells 3-D")
BEGIN, END = "<!-- peers table: begin -->", "<!-- peers table: end -->"
NAMES = ("Himmelblau", "six-hump camel back", "Branin", "narrow + wide basins", "Shubert 2-D", "Vincent 2-D",
         "equal wells 2-D", "double wells 3-D", "double wells 4-D", "double wells 5-D")


class Budget(Exception):
    """Raised by :class:`Counted` when its limit is reached."""


class Counted:
    """A vectorised ``(n, d) -> (n,)`` function as a scalar one for scipy, counting points;
    past ``limit`` evaluations it raises :class:`Budget` instead of evaluating."""

    def __init__(self, fun, limit: float = np.inf):
        self.fun, self.limit, self.nfev = fun, limit, 0

    def __call__(self, x) -> float:
        if self.nfev >= self.limit:
            raise Budget
        self.nfev += 1
        return float(self.fun(np.asarray(x, dtype=float)[None, :])[0])

    def many(self, X) -> np.ndarray:
        """``fun(X)`` for ``(n, d)`` points at once (find_optima's ``vectorized=True``)."""
        self.nfev += len(X)
        return self.fun(X)


def _equal_wells_2d(X):
    """The 1-D equal wells of the target summed over two coordinates: 25 global minima."""
    return target._equal_wells(X[:, :1]) + target._equal_wells(X[:, 1:])


def cases(wanted=()) -> list[target.Case]:
    """The side-by-side set (``NAMES``, in that order), those whose name contains one of
    ``wanted`` (case-insensitive) when given."""
    by_name = {c.name: c for c in target.cases()}
    by_name["double wells 4-D"] = target.Case("double wells 4-D", target._double_well, [(-2, 2)] * 4,
                                              target._product([-1.0, 1.0], 4))
    by_name["equal wells 2-D"] = target.Case("equal wells 2-D", _equal_wells_2d, [(0, 1)] * 2,
                                             target._product([0.1, 0.3, 0.5, 0.7, 0.9], 2))
    chosen = [by_name[n] for n in NAMES]
    return [c for c in chosen if not wanted or any(w.lower() in c.name.lower() for w in wanted)]


def merged(X: np.ndarray, f: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Best first, each point kept unless a kept one lies within ``radius``."""
    order = np.argsort(f, kind="stable")
    keep: list[int] = []
    for i in order:
        if all(np.linalg.norm(X[i] - X[j]) > radius for j in keep):
            keep.append(i)
    return X[keep], f[keep]


def judged(case: target.Case, X: np.ndarray, f: np.ndarray) -> tuple[int, int]:
    """(known minima found, false points) of the reported global points ``X``, ``f``."""
    X, f = np.asarray(X, dtype=float).reshape(-1, len(case.bounds)), np.asarray(f, dtype=float).ravel()
    false = sum(target.found(case, SimpleNamespace(x=X[i:i + 1], fun=f[i:i + 1])) == 0 for i in range(len(f)))
    return target.found(case, SimpleNamespace(x=X, fun=f)), int(false)


def global_points(X, f, threshold: float):
    """The points of ``X`` within ``threshold`` of the least of ``f``."""
    X, f = np.asarray(X, dtype=float), np.asarray(f, dtype=float)
    if len(f) == 0:
        return X, f
    chosen = f <= f.min() + threshold
    return X[chosen], f[chosen]


def timed(fn):
    """``fn()``, its wall and CPU seconds."""
    wall, cpu = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - wall, time.process_time() - cpu


def run_find_optima(case: target.Case, seed: int, max_evaluations=None) -> dict | str:
    """find_optima's row; ``"-"`` when ``max_evaluations`` is below what it accepts."""
    from rlns import find_optima
    from rlns.errors import ConfigError

    counted = Counted(case.fun)
    try:
        res, wall, cpu = timed(lambda: find_optima(counted.many, case.bounds, vectorized=True, seed=seed,
                                                   max_evaluations=max_evaluations))
    except ConfigError as err:
        if err.field != "max_evaluations":
            raise
        return "-"
    within = res.fun <= res.fun[0] + res.threshold if len(res.fun) else np.zeros(0, dtype=bool)
    found, false = judged(case, res.x[within], res.fun[within])
    return {"found": found, "false": false, "nfev": counted.nfev, "wall": wall, "cpu": cpu, "success": bool(res.success),
            "threshold": float(res.threshold)}


def run_shgo(case: target.Case) -> dict:
    """shgo's row before judging: all its local minima (``xl``, ``funl``)."""
    counted = Counted(case.fun)
    d = len(case.bounds)
    res, wall, cpu = timed(lambda: scipy.optimize.shgo(counted, case.bounds, n=256 * d, iters=3, sampling_method="sobol"))
    return {"X": np.atleast_2d(res.xl), "f": np.atleast_1d(res.funl), "nfev": counted.nfev, "wall": wall, "cpu": cpu}


def run_multistart(case: target.Case, seed: int, budget: int) -> dict:
    """L-BFGS-B from scrambled Sobol points until ``budget`` evaluations are spent; the
    distinct end points of the descents that finished."""
    lower, upper = np.array(case.bounds, dtype=float).T
    counted = Counted(case.fun, budget)
    ends, values = [], []

    def descend():
        starts = lower + (upper - lower) * scipy.stats.qmc.Sobol(len(lower), seed=seed).random(SOBOL_POINTS)
        for start in starts:
            try:
                out = scipy.optimize.minimize(counted, start, method="L-BFGS-B", bounds=list(zip(lower, upper)))
            except Budget:
                return
            ends.append(out.x), values.append(out.fun)
        raise RuntimeError(f"{case.name}: {SOBOL_POINTS} starts spent {counted.nfev} < {budget} evaluations")

    _, wall, cpu = timed(descend)
    X, f = merged(np.array(ends).reshape(-1, len(lower)), np.array(values), MERGE_SHARE * np.linalg.norm(upper - lower))
    return {"X": X, "f": f, "nfev": counted.nfev, "wall": wall, "cpu": cpu}


def measure(case: target.Case, seeds, shgo: dict | None = None) -> list[dict]:
    """One dict a seed: ``fo`` (find_optima), ``shgo``, ``ms`` (multistart), ``fo_at_shgo``."""
    shgo = run_shgo(case) if shgo is None else shgo
    rows = []
    for seed in seeds:
        fo = run_find_optima(case, seed)
        if isinstance(fo, str):
            raise RuntimeError(f"{case.name}, seed {seed}: find_optima {fo} at its default budget")
        ms = run_multistart(case, seed, fo["nfev"])
        peers = {}
        for name, raw in (("shgo", shgo), ("ms", ms)):
            found, false = judged(case, *global_points(raw["X"], raw["f"], fo["threshold"]))
            peers[name] = {"found": found, "false": false, **{k: raw[k] for k in ("nfev", "wall", "cpu")}}
        rows.append({"seed": seed, "fo": fo, **peers, "fo_at_shgo": run_find_optima(case, seed, shgo["nfev"])})
    return rows


def _span(values) -> str:
    lo, hi = min(values), max(values)
    return f"{lo}" if lo == hi else f"{lo}-{hi}"


def _cell(rows, key: str) -> str:
    """found, mean evaluations, mean wall / CPU seconds, false points (summed over seeds)."""
    r = [row[key] for row in rows]
    return (f"{_span([x['found'] for x in r])} | {np.mean([x['nfev'] for x in r]):,.0f} | "
            f"{np.mean([x['wall'] for x in r]):.2f} / {np.mean([x['cpu'] for x in r]):.2f} | {sum(x['false'] for x in r)}")


def _at_shgo(rows) -> str:
    r = [row["fo_at_shgo"] for row in rows]
    if any(isinstance(x, str) for x in r):
        return "-"
    return (f"{_span([x['found'] for x in r])} in {np.mean([x['nfev'] for x in r]):,.0f} "
            f"(success {sum(x['success'] for x in r)}/{len(r)}, false {sum(x['false'] for x in r)})")


def table(results: dict) -> str:
    head = ("| function | d | known | find_optima found | ev | wall / CPU s | false | success "
            "| shgo found | ev | wall / CPU s | false | L-BFGS-B x Sobol found | ev | wall / CPU s | false "
            "| find_optima at shgo's count |")
    lines = [head, "|" + "---|" * head.count(" | ") + "---|"]
    for case, rows in results.values():
        lines.append(f"| {case.name} | {len(case.bounds)} | {len(case.minima)} | {_cell(rows, 'fo')} | "
                     f"{sum(r['fo']['success'] for r in rows)}/{len(rows)} | {_cell(rows, 'shgo')} | {_cell(rows, 'ms')} | "
                     f"{_at_shgo(rows)} |")
    return "\n".join(lines)


def verdict(results: dict) -> str:
    """Issue 38's goal, per function: in every seed find_optima finds at least as many known
    minima as the multistart (at the same count) and, at shgo's count, as shgo; then the
    same against shgo at find_optima's default budget."""
    behind = {"shgo": [], "multistart": []}
    for case, rows in results.values():
        if any(isinstance(r["fo_at_shgo"], str) or r["fo_at_shgo"]["found"] < r["shgo"]["found"] for r in rows):
            behind["shgo"].append(case.name)
        if any(r["fo"]["found"] < r["ms"]["found"] for r in rows):
            behind["multistart"].append(case.name)
    either = {n for names in behind.values() for n in names}
    spent = [case.name for case, rows in results.values() if any(r["fo"]["found"] < r["shgo"]["found"] for r in rows)]
    return (f"find_optima finds at least as many known minima as both peers at no more evaluations on "
            f"{len(results) - len(either)} of {len(results)} functions; behind shgo (at shgo's count): "
            f"{', '.join(behind['shgo']) or 'none'}; behind the multistart: {', '.join(behind['multistart']) or 'none'}. "
            f"At its default budget (more evaluations than shgo's) it finds at least as many as shgo on "
            f"{len(results) - len(spent)} of {len(results)}; behind: {', '.join(spent) or 'none'}.")


def run() -> list[dict]:
    """``make bench``: ``QUICK`` on seed 0; find_optima's evaluations and CPU over shgo's
    (BLAS threads as the bench's environment sets them)."""
    out = []
    for case in cases():
        if case.name not in QUICK:
            continue
        (row,) = measure(case, [0])
        fo, shgo, ms = row["fo"], row["shgo"], row["ms"]
        note = f"found {fo['found']} / shgo {shgo['found']} / multistart {ms['found']} of {len(case.minima)}"
        out.append({"name": f"{case.name}: evaluations find_optima / shgo", "value": fo["nfev"] / shgo["nfev"],
                    "unit": "x", "note": note})
        out.append({"name": f"{case.name}: CPU find_optima / shgo", "value": fo["cpu"] / max(shgo["cpu"], 1e-9),
                    "unit": "x", "note": f"multistart: {ms['cpu']:.2f} s CPU for find_optima's {fo['nfev']} evaluations"})
    return out


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(prog="python -m runners.benchmarks.find_optima_peers", description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, default=1, help="seeds 0 .. N-1 (default 1)")
    parser.add_argument("--cases", nargs="+", default=(), metavar="TEXT", help="cases whose name contains one of these")
    parser.add_argument("--write", action="store_true", help="put the table into docs/find_optima.md")
    args = parser.parse_args(argv)
    if args.seeds < 1:
        parser.error(f"--seeds must be a positive integer (got {args.seeds})")
    chosen = cases(args.cases)
    if not chosen:
        parser.error(f"--cases {' '.join(args.cases)} matches none of: {', '.join(NAMES)}")
    results = {}
    for case in chosen:
        results[case.name] = (case, measure(case, range(args.seeds)))
        print(f"{case.name}: done", file=sys.stderr, flush=True)
    text = f"{table(results)}\n\n{verdict(results)}"
    print(text)
    if args.write:
        replace_block(target.DOC, BEGIN, END, text)


if __name__ == "__main__":
    if os.environ.get("OPENBLAS_NUM_THREADS") != "1":  # see the module docstring
        os.execve(sys.executable, [sys.executable, "-m", "runners.benchmarks.find_optima_peers", *sys.argv[1:]],
                  {**os.environ, "OPENBLAS_NUM_THREADS": "1"})
    main(sys.argv[1:])
