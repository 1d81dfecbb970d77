"""``find_optima``: every distinct minimum of your own function, in one call.

In the spirit of ``scipy.optimize.differential_evolution``: give a function and its box,
get back the distinct optima found, best first::

    from rlns import find_optima
    res = find_optima(lambda x: (x[0]**2 + x[1] - 11)**2 + (x[0] + x[1]**2 - 7)**2, [(-6, 6), (-6, 6)])
    res.x, res.fun      # (4, 2) and (4,): Himmelblau's four minima

What it does, in order (every evaluation counted against ``max_evaluations``; the rules
and their measurements: docs/find_optima.md):

1. evaluates ``SPREAD_SAMPLE`` uniform points: ``spread`` (median minus least value) sets
   the global threshold and the scale the algorithm sees (:mod:`rlns.find_record`);
2. runs a niching algorithm (``algorithm``, default below) through
   :func:`rlns.optimize.minimize` on the function wrapped as a problem
   (:class:`rlns.problems.function.FunctionProblem`), divided by ``spread`` rounded to a
   power of two, with ``max_evaluations`` minus the sample and the polishing reserve
   (``POLISH_SHARE`` of it when ``polish=True``); a method that ends its own run early is
   run again on what is left (:mod:`rlns.find_search`);
3. takes the algorithm's answer (:meth:`~rlns.algorithms.base.Algorithm.solutions`; after
   a callback stop also its population and the best point evaluated) and keeps one
   representative per niche: the best-first seed merge of the CEC 2013 procedure
   (:func:`rlns.niches.seed_merge`) with ``radius``;
4. ``polish=True``: refines each representative, best first, with L-BFGS-B inside the
   bounds on central-difference gradients (:mod:`rlns.find_polish`) while the reserve
   lasts; then merges again with ``radius``; then descends from up to ``PROBES`` (8)
   uniform points on what the budget has left (:mod:`rlns.find_probe`): a minimum only a
   probe reached is reported, and the run is not saturated;
5. reports the optima: ``keep="global"`` (default) those within ``accuracy * spread`` (or
   ``atol``) of the best value found; ``keep="all"`` every distinct local minimum found
   (with ``polish=True``, only those L-BFGS-B converged on). ``is_global`` marks which are
   which; ``saturated`` says whether minima were still appearing late in the search
   (:class:`rlns.find_record.Discovery`), ``unpolished`` how many starts the polishing
   reserve could not pay for; ``success`` needs saturation, no start left unpolished, and
   the algorithm these rules were measured with for ``keep`` (``DEFAULT_ALGORITHM``:
   another one reports ``saturated`` but never ``success``, :func:`measured_for`).

Default algorithm (``algorithm=None``): ``hillvallea`` for ``keep="global"`` (CEC 2013
league, results/tables/cec2013.md: mean peak ratio 0.884 over 50 seeds), kept although
rlns's ``rs_cmsa_esii`` ranks higher there (0.907): at find_optima's budgets the latter
breaks the 95 % target (narrow + wide basins: success with 2-3 of 4 minima in 6 of 10
seeds) and finds fewer minima of Vincent 2-D / 3-D (docs/find_optima.md, "Other
algorithms"); ``cde`` (NCDE, Qu, Suganthan & Liang 2012) for ``keep="all"``, because
HillVallEA's archive keeps only optima of the best value, so it reports no local
minimum (six-hump camel back, ``keep="all"``: hillvallea 2 of 6 minima, cde 2 global + 4
local in 30/30 seeds). ``DEFAULT_ALGORITHM`` holds the two choices.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.optimize import OptimizeResult

from rlns import plugins
from rlns.errors import ConfigError
from rlns.find_args import algorithm_of, budget_of, plural, seed_of
from rlns.find_polish import polish_all
from rlns.find_probe import probe, probe_rng
from rlns.find_record import DISCOVERY_SHARE, SATURATION_SHARE, SPREAD_SAMPLE, Discovery, ScaledProblem, value_spread
from rlns.find_search import search
from rlns.niches import seed_merge
from rlns.objective import Objective
from rlns.problems.function import FunctionProblem

DEFAULT_ALGORITHM = {"global": "hillvallea", "all": "cde"}  # by keep=
POLISH_SHARE = 0.1  # of max_evaluations reserved for polishing when polish=True
EVALUATIONS_PER_DIM = 10_000  # default max_evaluations = this x dimension
RADIUS_SHARE = 0.01  # default radius = this x the box diagonal
KEEP = ("global", "all")
POPULATION_RULE = 200  # default population = algorithm budget // this (at least its minimum)


class OptimaResult(OptimizeResult):
    """The distinct optima found, best first, with scipy-style attribute access.

    ``x`` (k, d) and ``fun`` (k,): the optima; ``is_global`` (k,): within the global
    threshold of the best; ``saturated``: no reported minimum appeared in the last
    ``SATURATION_SHARE`` of the algorithm's evaluations and none was reached only by the
    probes (else more may exist: raise ``max_evaluations``); ``unpolished``: starts the
    polishing reserve could not pay for (kept unconfirmed; more minima may exist);
    ``probes``: descents from uniform points run after polishing, ``probe_found``: reported
    minima only they reached (then not saturated); ``nfev`` evaluations used (spread
    sample, algorithm, polishing and probes), ``nit`` iterations of the algorithm (over its
    ``runs``), ``nonfinite`` evaluations that gave NaN or inf (counted as +inf);
    ``success`` (minima reported, saturated, no start unpolished, and the algorithm the one
    these rules were measured with for ``keep``: ``DEFAULT_ALGORITHM``) and
    ``message``; ``threshold``: global means ``fun <= fun[0] + threshold``; ``population``
    (n, d) and ``population_fun`` (n,): the algorithm's final population; ``radius``,
    ``algorithm`` and ``seed`` as used.
    """

    _order_keys = ["message", "success", "saturated", "unpolished", "probe_found", "x", "fun", "is_global", "nfev", "nit",
                   "nonfinite"]

    def __repr__(self) -> str:
        shown = OptimizeResult({k: v for k, v in self.items() if k != "population_fun"})
        pop = self.get("population")
        if pop is not None:
            shown["population"] = f"<array {pop.shape[0]} x {pop.shape[1]}> (values: population_fun)"
        shown._order_keys = self._order_keys
        return OptimizeResult.__repr__(shown)


def find_optima(
    fun: Callable,
    bounds: Any,
    *,
    algorithm: Any = None,
    max_evaluations: int | float | None = None,
    seed: Any = None,
    rng: Any = None,
    vectorized: bool = False,
    polish: bool = True,
    radius: float | None = None,
    callback: Callable[[OptimizeResult], Any] | None = None,
    keep: str = "global",
    accuracy: float = 1e-4,
    atol: float | None = None,
    population: int | None = None,
    **algorithm_params: Any,
) -> OptimaResult:
    """Distinct minima of ``fun`` in the box ``bounds`` (see the module docstring).

    fun: ``fun(x) -> float`` for ``x`` of shape ``(d,)``; with ``vectorized=True``
        ``fun(X) -> (n,)`` for ``X`` of shape ``(n, d)``. NaN / inf values count as +inf.
        An exception it raises reaches the caller as it is, with a note naming the point.
    bounds: ``[(low, high), ...]`` (one pair a coordinate, or a ``(d, 2)`` array) or
        ``scipy.optimize.Bounds``.
    algorithm: a name of ``conf/algorithm/`` (``rlns-run --help``), an
        :class:`~rlns.algorithms.base.Algorithm` subclass (both built with
        ``**algorithm_params``; ``rlns-run --help`` lists them with their defaults) or an
        instance; None: the default for ``keep`` (``DEFAULT_ALGORITHM``).
    max_evaluations: every call's points count, polishing included (default
        ``EVALUATIONS_PER_DIM * d``); an int or an integral float (``1e4``).
    seed, rng: the run's random generator: an int, ``numpy.random.Generator`` or
        ``RandomState`` (one int is drawn from it); None: fresh entropy. The int used is
        ``res.seed``.
    polish: refine each optimum with L-BFGS-B (``POLISH_SHARE`` of the budget reserved).
    radius: two optima closer than this are one (default ``RADIUS_SHARE`` x box diagonal).
    callback: ``callback(intermediate)`` after every iteration of the algorithm, with
        ``x``/``fun`` (best so far), ``nit``, ``population``; returning True or raising
        ``StopIteration`` stops the algorithm: its answer, else its population and the
        best point evaluated, is then polished with the budget left.
    keep: ``"global"`` (optima within the threshold of the best) or ``"all"`` (every
        distinct local minimum found).
    accuracy: global means ``fun <= best + accuracy * spread``, ``spread`` the median
        minus the least value of a uniform sample of the box (:mod:`rlns.find_record`):
        the same minima are global when ``fun`` is shifted or scaled.
    atol: an absolute threshold instead (``fun <= best + atol``).
    population: individuals of the algorithm (default ``max(its minimum, algorithm
        budget // POPULATION_RULE)``: twice ``rlns-run``'s suite rule, since a larger
        population keeps more niches: six-hump camel back, CDE, 18 000 evaluations:
        all six minima in the final population in 10/10 seeds with 100, 6/10 with 45).
    """
    problem = FunctionProblem(fun, bounds, vectorized=vectorized)
    if keep not in KEEP:
        raise ConfigError("keep", f"must be one of {', '.join(KEEP)} (got {keep!r})")
    algo = algorithm_of(algorithm, DEFAULT_ALGORITHM[keep], algorithm_params)
    accuracy = _positive(accuracy, "accuracy")
    atol = None if atol is None else _positive(atol, "atol")
    diagonal = float(np.linalg.norm(problem.upper - problem.lower))
    radius = RADIUS_SHARE * diagonal if radius is None else _positive(radius, "radius")
    budget = budget_of(max_evaluations, EVALUATIONS_PER_DIM * problem.dim)
    reserve = int(POLISH_SHARE * budget) if polish else 0
    left = budget - reserve - SPREAD_SAMPLE  # for the algorithm
    n = max(algo.min_population(), left // POPULATION_RULE) if population is None else population
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < algo.min_population():
        raise ConfigError("population", f"{algo.name} needs an integer >= {algo.min_population()} (got {population!r})")
    if left < n:
        raise ConfigError(
            "max_evaluations",
            f"{budget} leaves {left} for the algorithm (after the spread sample of {SPREAD_SAMPLE} and the polishing "
            f"reserve of {reserve}), below one population of {n}; give at least "
            f"{int(np.ceil((n + SPREAD_SAMPLE) / (1 - POLISH_SHARE))) if polish else n + SPREAD_SAMPLE}",
        )
    if callback is not None and not callable(callback):
        raise ConfigError("callback", f"must be callable or None (got {callback!r})")
    seed = seed_of(seed, rng)
    try:
        return _run(problem, algo, budget, left, int(n), seed, polish, radius, callback, keep, accuracy, atol)
    except ConfigError as err:
        failure = err
    raise _user_error(failure, problem)


def _user_error(err: ConfigError, problem: FunctionProblem) -> Exception:
    """The exception ``fun`` raised itself (with a note of the point), or ``err``."""
    cause = err.__cause__
    if err.field != problem.field or not isinstance(cause, Exception):
        return err
    cause.add_note(f"rlns.find_optima: {err}")
    return cause


def _run(problem, algo, budget, left, n, seed, polish, radius, callback, keep, accuracy, atol) -> OptimaResult:
    sample_rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(1)[0])
    sample = np.asarray(problem.evaluate(problem.sample_uniform(SPREAD_SAMPLE, sample_rng)), dtype=float)
    spread = value_spread(sample)
    scaled = ScaledProblem(problem, spread)
    scaled.evaluations, scaled.finite = SPREAD_SAMPLE, int(np.isfinite(sample).sum())  # counted in nfev
    discovery = Discovery(scaled, algo.solutions, left)
    stopped = []

    def stop(state, base: int) -> bool:
        best = int(np.argmin(state.f))
        info = OptimizeResult(
            x=state.X[best].copy(), fun=float(scaled.unscaled(state.f[best])), nit=base + state.iteration,
            population=state.X, population_fun=scaled.unscaled(state.f),
        )
        try:
            asked = callback(info)
        except StopIteration:
            asked = True
        if asked:
            stopped.append(info.nit)
        return bool(asked)

    run = search(algo, scaled, population=n, seed=seed, budget=left, observe=discovery.observe, stop=stop if callback else None)
    X, f = run.X, run.f
    discovery.record(X, f)
    if stopped:  # the answer so far may be empty (HillVallEA's archive): add what was seen
        extra_X, extra_f = [run.state.X], [run.state.f]
        if scaled.best_x is not None:
            extra_X.append(scaled.best_x[None, :]), extra_f.append([scaled.best_f])
        X, f = np.vstack([X, *extra_X]), np.concatenate([f, *map(np.asarray, extra_f)])
    finite = np.isfinite(f)
    seeds = seed_merge(X[finite], f[finite], radius)
    X, f = X[finite][seeds], f[finite][seeds]
    converged, unpolished, probes = np.zeros(len(f), dtype=bool), 0, 0
    from_probe = np.zeros(len(f), dtype=bool)
    if polish and len(f):
        objective = Objective(scaled, budget - scaled.evaluations)
        X, f, converged, unpolished = polish_all(objective, X, f)
        order = seed_merge(X, f, radius)
        X, f, converged = X[order], f[order], converged[order]
        probe_X, probe_f, probes = probe(objective, X, radius, probe_rng(seed))
        from_probe = np.r_[np.zeros(len(f), dtype=bool), np.ones(len(probe_f), dtype=bool)]
        X, f = np.vstack([X, probe_X]), np.concatenate([f, probe_f])
        converged = np.r_[converged, np.ones(len(probe_f), dtype=bool)]
        # probe minima lie farther than radius from every answer and from each other, so
        # nothing merges: the answers and the probes' minima are only put best first
        order = np.argsort(f, kind="stable")
        X, f, converged, from_probe = X[order], f[order], converged[order], from_probe[order]
    f = scaled.unscaled(f)
    threshold = atol if atol is not None else accuracy * spread
    is_global = f <= f.min(initial=np.inf) + threshold
    chosen = is_global if keep == "global" else (converged if polish else np.ones(len(f), dtype=bool))
    X, f, is_global, from_probe = X[chosen], f[chosen], is_global[chosen], from_probe[chosen]
    found_tol = max(threshold, DISCOVERY_SHARE * spread) * scaled.factor
    searched = ~from_probe  # the search's own record judges the minima it led to
    late = not discovery.saturated(X[searched], f[searched] * scaled.factor, radius, found_tol) and searched.any()
    probe_found = int(from_probe.sum())
    saturated = bool(len(f)) and not late and not probe_found
    measured = measured_for(algo, keep)
    nfev = scaled.evaluations
    return OptimaResult(
        x=X,
        fun=f,
        is_global=is_global,
        saturated=saturated,
        unpolished=int(unpolished),
        probes=int(probes),
        probe_found=probe_found,
        nfev=int(nfev),
        nit=int(run.iterations),
        runs=int(run.runs),
        nonfinite=int(nfev - scaled.finite),
        success=bool(len(f) and saturated and not unpolished and measured),
        message=_message(keep=keep, f=f, is_global=is_global, late=late, probe_found=probe_found, probes=probes,
                         unpolished=unpolished, stopped=stopped, nfev=nfev, budget=budget, finite=scaled.finite,
                         used=discovery.used(), unmeasured=None if measured else _label(algo)),
        threshold=float(threshold),
        population=np.asarray(run.state.X, dtype=float),
        population_fun=scaled.unscaled(run.state.f),
        radius=float(radius),
        algorithm=algo.name,
        seed=int(seed),
    )


def measured_for(algo, keep: str) -> bool:
    """Whether ``algo`` is rlns's own algorithm the success rules were measured with for
    ``keep`` (``DEFAULT_ALGORITHM``; docs/find_optima.md, "Other algorithms")."""
    return algo.name == DEFAULT_ALGORITHM[keep] and type(algo).__module__.split(".")[0] == "rlns"


def _label(algo) -> str:
    """The algorithm's name, or its class's path when the name is rlns's own but the class is not."""
    cls = type(algo)
    foreign = algo.name in DEFAULT_ALGORITHM.values() and cls.__module__.split(".")[0] != "rlns"
    return plugins.written_as(cls) if foreign else algo.name


def _message(*, keep, f, is_global, late, probe_found, probes, unpolished, stopped, nfev, budget, finite, used,
             unmeasured=None) -> str:
    """What the run did, every branch true (tests/test_find_trust.py checks each)."""
    if finite == 0:
        text = f"no finite value found in {nfev} evaluations (all {nfev} non-finite)"
    elif len(f) == 0:
        text = (
            f"no minimum confirmed: {plural(finite, 'finite value')} in {nfev} evaluations, but the polishing "
            "reserve could not confirm any as a minimum; raise max_evaluations or pass polish=False"
        )
    else:
        if keep == "global":
            found = plural(len(f), "global minimum", "global minima")
        else:
            found = f"{plural(len(f), 'distinct minimum', 'distinct minima')} ({int(is_global.sum())} global)"
        text = f"{found} found in {nfev} of {budget} evaluations"
        if late:
            text += (
                f"; not saturated: a minimum first appeared in the last {SATURATION_SHARE:.0%} of the search's "
                f"{used} evaluations, so more may exist" + ("" if stopped else ": raise max_evaluations")
            )
        if probe_found:
            text += (
                f"; not saturated: {plural(probe_found, 'minimum was', 'minima were')} found only by the "
                f"{plural(probes, 'random probe')} after the search, so more may exist"
                + ("" if stopped else ": raise max_evaluations")
            )
        if unpolished:
            text += (
                f"; {unpolished} of the starts left unpolished (the polishing reserve ran out), so more minima may "
                "exist: raise max_evaluations"
            )
        if unmeasured and not (late or probe_found or unpolished):
            text += (
                f"; success not claimed: the rules behind it were measured for {DEFAULT_ALGORITHM[keep]} "
                f"(keep={keep!r}), not for {unmeasured}, whose search can miss minima it never samples "
                "(docs/find_optima.md, \"Other algorithms\")"
            )
    if stopped:
        text += f"; stopped by the callback after iteration {stopped[0]}"
    return text


def _positive(value: Any, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)) or not (np.isfinite(value) and value > 0):
        raise ConfigError(field, f"must be a positive finite number (got {value!r})")
    return float(value)
