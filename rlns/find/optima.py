"""``find_optima``: every distinct minimum of your own function, in one call.

In the spirit of ``scipy.optimize.differential_evolution``: give a function and its box,
get back the distinct optima found, best first::

    from rlns import find_optima
    res = find_optima(lambda x: (x[0]**2 + x[1] - 11)**2 + (x[0] + x[1]**2 - 7)**2, [(-6, 6), (-6, 6)])
    res.x, res.fun      # (4, 2) and (4,): Himmelblau's four minima

What it does, in order (every evaluation counted against ``max_evaluations``; the rules
and their measurements: docs/find_optima.md):

1. evaluates ``SPREAD_SAMPLE`` uniform points: ``spread`` (median minus least value) sets
   the global threshold and the scale the algorithm sees (:mod:`rlns.find.record`);
2. runs a niching algorithm (``algorithm``, default below) through
   :func:`rlns.optimize.minimize` on the function wrapped as a problem
   (:class:`rlns.problems.function.FunctionProblem`), divided by ``spread`` rounded to a
   power of two, with ``max_evaluations`` minus the sample and the polishing reserve
   (``POLISH_SHARE`` of it when ``polish=True``), as independent *replicates* of 1, 1, 2
   and 4 eighths of that budget, each from its own seed (:mod:`rlns.find.replicates`); a
   method that ends its own run early is run again on what is left of its replicate
   (:mod:`rlns.find.search`);
3. pools the replicates' answers (:meth:`~rlns.algorithms.base.Algorithm.solutions`;
   after a callback stop also the population and the best point evaluated) with the
   ``x0`` points and keeps one representative per niche: the best-first seed merge of the
   CEC 2013 procedure (:func:`rlns.niches.seed_merge`) with ``radius``;
4. ``polish=True``: refines each representative, best first, with L-BFGS-B inside the
   bounds on central-difference gradients (:mod:`rlns.find.polish`) while the reserve
   lasts; then merges again with ``radius``; then descends from up to ``PROBES`` (8)
   uniform points on what the budget has left (:mod:`rlns.find.probe`): a minimum only a
   probe reached is reported, and the run is not saturated;
5. reports the optima: ``keep="global"`` (default) those within ``accuracy * spread`` (or
   ``atol``) of the best value found; ``keep="all"`` every distinct local minimum found
   (with ``polish=True``, only those L-BFGS-B converged on). ``reached`` says how many
   replicates reached each one, ``best_reached`` how many reached the best value;
   ``confirmed``: every replicate reached the best value and every reported minimum.
   ``is_global`` marks the minima within the threshold of a *confirmed* best value (none
   when it is not); ``saturated`` says whether minima were still appearing late in the
   search (:class:`rlns.find.record.Discovery`), ``unpolished`` how many starts the
   polishing reserve could not pay for; ``success`` needs confirmation, saturation, no
   start left unpolished, and the algorithm these rules were measured with for ``keep``
   (``DEFAULT_ALGORITHM``: another one reports ``confirmed`` and ``saturated`` but never
   ``success``, :func:`measured_for`).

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

import contextlib
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.optimize import OptimizeResult

from rlns import plugins
from rlns.errors import ConfigError
from rlns.find.args import algorithm_of, budget_of, check_keywords, plural, seed_of
from rlns.find.polish import polish_all
from rlns.find.probe import probe, probe_rng
from rlns.find.replicates import AGREE, best_confirmed, reached, replicate_seed, schedule, set_confirmed, value_reached
from rlns.find.record import DISCOVERY_SHARE, SATURATION_SHARE, SPREAD_SAMPLE, Discovery, ScaledProblem, value_spread
from rlns.find.search import search
from rlns.find.workers import check_workers, mapper, with_args
from rlns.config.function_budget import POPULATION_RULE, SEARCH_EVALUATIONS_PER_DIM
from rlns.niches import seed_merge
from rlns.objective import Objective
from rlns.problems.function import FunctionProblem

DEFAULT_ALGORITHM = {"global": "hillvallea", "all": "cde"}  # by keep=
POLISH_SHARE = 0.1  # of max_evaluations reserved for polishing when polish=True
EVALUATIONS_PER_DIM = 2 * SEARCH_EVALUATIONS_PER_DIM  # default max_evaluations = this x dimension: the replicates
# need twice one search's budget to confirm (docs/find_optima.md, "Confirmation")
RADIUS_SHARE = 0.01  # default radius = this x the box diagonal
KEEP = ("global", "all")


class OptimaResult(OptimizeResult):
    """The distinct optima found, best first, with scipy-style attribute access.

    ``x`` (k, d) and ``fun`` (k,): the optima; ``is_global`` (k,): within the global
    threshold of the best value, when that value is confirmed (else all False);
    ``confirmed``: every one of the ``replicates`` independent searches reached the best
    value (``best_reached`` of them did) and every reported minimum (``reached`` (k,):
    how many replicates reached each, as MultiStart's counts of the starts that ended in
    a minimum); ``saturated``: no reported minimum appeared in the last
    ``SATURATION_SHARE`` of the algorithm's evaluations and none was reached only by the
    probes (else more may exist: raise ``max_evaluations``); ``unpolished``: starts the
    polishing reserve could not pay for (kept unconfirmed; more minima may exist);
    ``probes``: descents from uniform points run after polishing, ``probe_found``: reported
    minima only they reached (then not saturated); ``nfev`` evaluations used (spread
    sample, ``x0``, algorithm, polishing and probes), ``nit`` iterations of the algorithm
    (over its ``runs`` in every replicate), ``nonfinite`` evaluations that gave NaN or inf
    (counted as +inf); ``success`` (minima reported, confirmed, saturated, no start
    unpolished, and the algorithm the one these rules were measured with for ``keep``:
    ``DEFAULT_ALGORITHM``) and ``message``; ``threshold``: global means ``fun <= fun[0] +
    threshold``; ``population`` (n, d) and ``population_fun`` (n,): the last replicate's
    final population; ``radius``, ``algorithm`` and ``seed`` as used.
    """

    _order_keys = ["message", "success", "confirmed", "saturated", "unpolished", "probe_found", "x", "fun", "is_global",
                   "reached", "best_reached", "replicates", "nfev", "nit", "nonfinite"]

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
    args: tuple = (),
    workers: Any = 1,
    x0: Any = None,
    progress: bool = False,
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
    radius: two optima closer than this are one, and a replicate reached a minimum when it
        holds a point this close to it (default ``RADIUS_SHARE`` x box diagonal).
    callback: ``callback(intermediate)`` after every iteration of the algorithm, with
        ``x``/``fun`` (best of the population), ``nit`` (over the replicates), ``nfev`` and
        ``max_evaluations`` (budget progress), ``population``/``population_fun`` and
        ``answer``/``answer_fun`` (the replicate's best points so far); returning True or raising
        ``StopIteration`` stops the algorithm: its answer, else its population and the
        best point evaluated, is then polished with the budget left.
    keep: ``"global"`` (optima within the threshold of the best) or ``"all"`` (every
        distinct local minimum found).
    accuracy: global means ``fun <= best + accuracy * spread``, ``spread`` the median
        minus the least value of a uniform sample of the box (:mod:`rlns.find.record`):
        the same minima are global when ``fun`` is shifted or scaled.
    atol: an absolute threshold instead (``fun <= best + atol``).
    population: individuals of the algorithm (default ``max(its minimum, algorithm
        budget // POPULATION_RULE)``: twice ``rlns-run``'s suite rule, since a larger
        population keeps more niches: six-hump camel back, CDE, 18 000 evaluations:
        all six minima in the final population in 10/10 seeds with 100, 6/10 with 45).
    args: extra positional arguments, ``fun(x, *args)`` (a tuple, as in scipy).
    workers: 1 (this process), an int of processes (-1: one per core) or a map-like
        callable evaluating the points of a batch in parallel; the answer is the one
        ``workers=1`` gives (:mod:`rlns.find.workers`).
    x0: a start point ``(d,)`` or several ``(m, d)`` inside ``bounds``: evaluated first
        (counted) and polished with the algorithm's answers, as MultiStart's start points.
    progress: show a progress bar (rich) of the evaluations against ``max_evaluations``.

    Any other keyword is a parameter of the algorithm; one it does not take raises a
    ``TypeError`` naming the closest allowed keyword.
    """
    check_keywords(algorithm_params, algorithm, DEFAULT_ALGORITHM.get(keep, "hillvallea"), OWN_KEYWORDS)
    check_workers(workers, vectorized)
    problem = FunctionProblem(with_args(fun, args), bounds, vectorized=vectorized)
    if keep not in KEEP:
        raise ConfigError("keep", f"must be one of {', '.join(KEEP)} (got {keep!r})")
    starts = _starts(x0, problem)
    algo = algorithm_of(algorithm, DEFAULT_ALGORITHM[keep], algorithm_params)
    accuracy = _positive(accuracy, "accuracy")
    atol = None if atol is None else _positive(atol, "atol")
    diagonal = float(np.linalg.norm(problem.upper - problem.lower))
    radius = RADIUS_SHARE * diagonal if radius is None else _positive(radius, "radius")
    budget = budget_of(max_evaluations, EVALUATIONS_PER_DIM * problem.dim)
    reserve = int(POLISH_SHARE * budget) if polish else 0
    left = budget - reserve - SPREAD_SAMPLE  # for the algorithm
    if population is not None and (isinstance(population, bool) or not isinstance(population, (int, np.integer))
                                   or population < algo.min_population()):
        raise ConfigError("population", f"{algo.name} needs an integer >= {algo.min_population()} (got {population!r})")

    n = max(algo.min_population(), left // POPULATION_RULE) if population is None else int(population)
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
        with mapper(workers) as problem.map, _progress_bar(progress, budget) as watch:
            return _run(problem, algo, budget, left, n, seed, polish, radius, callback, keep, accuracy, atol, starts,
                        watch)
    except ConfigError as err:
        failure = err
    raise _user_error(failure, problem)


OWN_KEYWORDS = ["algorithm", "max_evaluations", "seed", "rng", "vectorized", "polish", "radius", "callback", "keep",
                "accuracy", "atol", "population", "args", "workers", "x0", "progress"]


def _starts(x0: Any, problem: FunctionProblem) -> np.ndarray:
    """``x0`` as an ``(m, d)`` array of finite points inside the bounds (``(0, d)`` for None)."""
    if x0 is None:
        return np.zeros((0, problem.dim))
    try:
        X = np.asarray(x0, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError("x0", f"expected a point of {problem.dim} coordinates or a list of them (got {x0!r})") from None
    if X.ndim not in (1, 2) or X.shape[-1] != problem.dim or X.size == 0:
        raise ConfigError("x0", f"expected shape ({problem.dim},) or (m, {problem.dim}) (got {X.shape})")
    X = X.reshape(-1, problem.dim)
    outside = ~np.all(np.isfinite(X) & (X >= problem.lower) & (X <= problem.upper), axis=1)
    if outside.any():
        i = int(np.argmax(outside))
        raise ConfigError(f"x0[{i}]", f"must be finite and inside the bounds (got {X[i].tolist()})")
    return X


@contextlib.contextmanager
def _progress_bar(show: bool, budget: int):
    """A callable reporting the evaluations used so far to a rich progress bar (or None)."""
    if not show:
        yield None
        return
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(TextColumn("find_optima"), BarColumn(), MofNCompleteColumn(), TextColumn("evaluations"),
                  TimeElapsedColumn(), transient=False) as bar:
        task = bar.add_task("find_optima", total=budget)
        yield lambda used: bar.update(task, completed=used)


def _user_error(err: ConfigError, problem: FunctionProblem) -> Exception:
    """The exception ``fun`` raised itself (with a note of the point), or ``err``."""
    cause = err.__cause__
    if err.field != problem.field or not isinstance(cause, Exception):
        return err
    cause.add_note(f"rlns.find_optima: {err}")
    return cause


def _run(problem, algo, budget, left, n, seed, polish, radius, callback, keep, accuracy, atol, starts,
         watch) -> OptimaResult:
    sample_rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(1)[0])
    sample = np.asarray(problem.evaluate(problem.sample_uniform(SPREAD_SAMPLE, sample_rng)), dtype=float)
    spread = value_spread(sample)
    scaled = ScaledProblem(problem, spread, watch)
    scaled.evaluations, scaled.finite = SPREAD_SAMPLE, int(np.isfinite(sample).sum())  # counted in nfev
    start_f = scaled.evaluate(starts) if len(starts) else np.zeros(0)  # x0: polished with the answers
    threshold = atol if atol is not None else accuracy * spread
    found_tol = max(threshold, DISCOVERY_SHARE * spread) * scaled.factor  # a record or replicate holds a minimum
    discovery = Discovery(scaled, algo.solutions, left)
    stopped = []

    def stop(state, base: int) -> bool:
        best = int(np.argmin(state.f))
        answer_X, answer_f = algo.solutions(state)
        info = OptimizeResult(
            x=state.X[best].copy(), fun=float(scaled.unscaled(state.f[best])), nit=base + state.iteration,
            nfev=scaled.evaluations, max_evaluations=budget,
            population=state.X, population_fun=scaled.unscaled(state.f),
            answer=np.asarray(answer_X, dtype=float), answer_fun=scaled.unscaled(answer_f),
        )
        try:
            asked = callback(info)
        except StopIteration:
            asked = True
        if asked:
            stopped.append(info.nit)
        return bool(asked)

    answers, iterations, runs, run = [], 0, 0, None  # answers: each replicate's (X, f), scaled
    start = scaled.evaluations
    budgets = schedule(left, n, keep)
    for k, share in enumerate(budgets):
        room = left - (scaled.evaluations - start)
        give = room if k == len(budgets) - 1 else min(share, room)  # the last one takes what the others left
        if give < n:
            break
        shifted = None if callback is None else (lambda state, base, offset=iterations: stop(state, offset + base))
        run = search(algo, scaled, population=n, seed=replicate_seed(seed, k), budget=give,
                     observe=discovery.observe, stop=shifted)
        answers.append((run.X, run.f))  # +inf points reach nothing (reached, value_reached)
        discovery.record(run.X, run.f)  # what this replicate ended with, at the evaluations used so far
        iterations, runs = iterations + run.iterations, runs + run.runs
        if stopped:
            break
    X = np.vstack([*(a[0] for a in answers), starts])
    f = np.concatenate([*(a[1] for a in answers), start_f])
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
    scaled_f = f
    f = scaled.unscaled(f)
    within = f <= f.min(initial=np.inf) + threshold
    chosen = within if keep == "global" else (converged if polish else np.ones(len(f), dtype=bool))
    X, f, scaled_f, within, from_probe = X[chosen], f[chosen], scaled_f[chosen], within[chosen], from_probe[chosen]
    searched = ~from_probe  # the search's own record judges the minima it led to
    late = not discovery.saturated(X[searched], scaled_f[searched], radius, found_tol) and searched.any()
    probe_found = int(from_probe.sum())
    saturated = bool(len(f)) and not late and not probe_found
    counts = reached(X, scaled_f, answers, radius, found_tol)
    agreeing = value_reached(float(scaled_f.min(initial=np.inf)), answers, found_tol)
    best_ok = bool(len(f)) and best_confirmed(agreeing, len(answers))
    confirmed = set_confirmed(counts, agreeing, len(answers))
    is_global = within & best_ok
    measured = measured_for(algo, keep)
    nfev = scaled.evaluations
    return OptimaResult(
        x=X,
        fun=f,
        is_global=is_global,
        confirmed=confirmed,
        reached=counts,
        best_reached=int(agreeing),
        replicates=len(answers),
        saturated=saturated,
        unpolished=int(unpolished),
        probes=int(probes),
        probe_found=probe_found,
        nfev=int(nfev),
        nit=int(iterations),
        runs=int(runs),
        nonfinite=int(nfev - scaled.finite),
        success=bool(len(f) and confirmed and saturated and not unpolished and measured),
        message=_message(keep=keep, f=f, is_global=within, late=late, probe_found=probe_found, probes=probes,
                         unpolished=unpolished, stopped=stopped, nfev=nfev, budget=budget, finite=scaled.finite,
                         used=discovery.used(), counts=counts, agreeing=agreeing, best_ok=best_ok, confirmed=confirmed,
                         replicates=len(answers), unmeasured=None if measured else _label(algo)),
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
             counts, agreeing, best_ok, confirmed, replicates, unmeasured=None) -> str:
    """What the run did, every branch true (tests/test_find_trust.py checks each): the
    count found, then each reason success is not claimed, then one piece of advice."""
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
        reasons = []
        if replicates < AGREE:
            reasons.append(f"unconfirmed: the budget paid for {plural(replicates, 'independent search', 'independent searches')}"
                           f" only, and a minimum is confirmed by {AGREE} that reach it")
        elif not best_ok:
            reasons.append(f"unconfirmed: the best value was reached by {agreeing} of the {replicates} independent "
                           "searches (all must reach it), so a lower minimum may exist")
        elif not confirmed:
            missed = int(np.sum(counts < replicates))
            reasons.append(f"unconfirmed: {missed} of the {plural(len(f), 'minimum', 'minima')} reported "
                           f"{'was' if missed == 1 else 'were'} missed by some of the {replicates} independent "
                           "searches, so more may exist")
        if late:
            reasons.append(f"not saturated: a minimum first appeared in the last {SATURATION_SHARE:.0%} of the "
                           f"search's {used} evaluations, so more may exist")
        if probe_found:
            reasons.append(f"not saturated: {plural(probe_found, 'minimum was', 'minima were')} found only by the "
                           f"{plural(probes, 'random probe')} after the search, so more may exist")
        if unpolished:
            reasons.append(f"{unpolished} of the starts left unpolished (the polishing reserve ran out), so more "
                           "minima may exist")
        if reasons and not stopped:
            reasons.append(f"raise max_evaluations (to about {2 * budget})")
        if unmeasured and not reasons:
            reasons.append(
                f"success not claimed: the rules behind it were measured for {DEFAULT_ALGORITHM[keep]} "
                f"(keep={keep!r}), not for {unmeasured}, whose search can miss minima it never samples "
                "(docs/find_optima.md, \"Other algorithms\")"
            )
        text = "; ".join([text, *reasons])
    if stopped:
        text += f"; stopped by the callback after iteration {stopped[0]}"
    return text


def _positive(value: Any, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)) or not (np.isfinite(value) and value > 0):
        raise ConfigError(field, f"must be a positive finite number (got {value!r})")
    return float(value)
