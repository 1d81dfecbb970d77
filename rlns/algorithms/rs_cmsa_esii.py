"""RS-CMSA-ESII: one repelled CMSA-ES subpopulation per restart, an archive of distinct
global minima with adapted normalised taboo distances.

Ahrari, Elsayed, Sarker, Essam, IEEE TEVC 26(3) 2022 (GECCO 2020 / CEC 2020 winner; [RS22])
on RS-CMSA ([RS17], :mod:`rlns.algorithms.rs_cmsa`). Every rule, its source and our readings:
docs/algorithms/rs_cmsa.md. The pieces: :mod:`rlns.algorithms.cmsa` (core search),
:mod:`rlns.algorithms.taboo` (taboo regions, basin test, distance adaptation).

A restart starts one subpopulation at a centre outside the archived solutions' taboo
regions; each ``step`` is one generation of it; when it stops (converged, stagnated,
predicted to merge with an archived basin or to end in a local minimum), its best solution
is tested against the archive and the taboo distances adapt. The answer (:meth:`solutions`)
is the archive. RS-CMSA-ESII sizes its own subpopulation (``task.population`` is unused).
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from rlns.algorithms import taboo
from rlns.algorithms.base import Algorithm, State, Task
from rlns.algorithms.cmsa import Strategy, Subpopulation
from rlns.params import in_range, param, positive

# [RS22]'s constants (docs/algorithms/rs_cmsa.md, "RS-CMSA-ESII")
MU_RATIO = 0.2  # parents / offspring
ELITE_RATIO = 0.1
TAU_SIGMA_COEFF = 0.5  # tau_sigma = sqrt(coeff / (2 D))
MAX_INITIAL_SIGMA = 0.3
INITIAL_SIGMA_COEFF = 2.0  # sigma_0 = min(0.3, 2 R0)
R0_GROWTH = 1.04  # the initialisation radius grows by 4 % after each restart
MAX_REJECTIONS = 100  # consecutive rejected centres before the radius shrinks
DEFAULT_DELTA_PERCENTILE = 10.0
HILL_VALLEY_TRIALS = 10
NEIGHBOURS = 5  # a new best is tested against its 5 nearest archived solutions
TOL_HIST_FUN = 1e-6
TOL_HIST_SIZE = (10, 30)  # tolHistSize = 10 + 30 D / lambda
STAGNATION = (120, 0.2, 30)  # window = 120 + 0.2 iteration + 30 D / lambda
STAGNATION_BLOCK = 20
MAX_CONDITION = 1e14
TOL_X = 1e-12
CRITICAL = 0.01
MERGE_WINDOW, MERGE_THRESHOLD, MERGE_CONST, MERGE_INTERVAL = 0.1, 0.5, 1.0, 0.1
LOCAL_WINDOW, LOCAL_COEFF, LOCAL_CRITICAL = 0.5, 0.04, 0.01
MERGE_FRACTIONS = (np.arange(HILL_VALLEY_TRIALS) + 0.5) / HILL_VALLEY_TRIALS


@dataclasses.dataclass(frozen=True)
class RSCMSAESIIParams:
    population_factor: float = param(6.0, positive, "subpopulation size lambda = floor(factor sqrt(D)) ([RS22]: 6)")
    taboo_shrink: float = param(0.99, in_range(0.0, 1.0, lo_open=True, hi_open=True), "a rejected sample shrinks every taboo region by shrink**(1/D) ([RS17], [RS22]: 0.99)")
    target_new_fraction: float = param(0.5, in_range(0.0, 1.0, lo_open=True, hi_open=True), "wanted fraction of global minima found that are new basins ([RS22]: 0.5)")
    target_global_fraction: float = param(0.5, in_range(0.0, 1.0, lo_open=True, hi_open=True), "wanted fraction of subpopulations that reach a global minimum ([RS22]: 0.5)")
    tolerance: float = param(1e-5, in_range(0.0, lo_open=True), "tolFunArch: a minimum within this of the best value is global ([RS22]: 1e-5)")


@dataclasses.dataclass
class ESIIState(State):
    archive: taboo.Archive = None
    sub: Subpopulation | None = None
    radius: float = 0.0  # R0: the initialisation radius (in the unit box) for the next restart
    radius_used: float = 0.0
    default_delta: float = 1.0
    best: float = np.inf  # best value of every finished restart
    merge_index: list = dataclasses.field(default_factory=list)
    merge_count: list = dataclasses.field(default_factory=list)
    merge_after: float = 0.0
    max_criticality: list = dataclasses.field(default_factory=list)
    restarts: int = 0


class RSCMSAESII(Algorithm):
    name = "rs_cmsa_esii"
    label = "RS-CMSA-ESII"
    Params = RSCMSAESIIParams

    def min_population(self) -> int:
        return 1

    def strategy(self, d: int) -> Strategy:
        return _strategy(self.params.population_factor, d)

    def solutions(self, state: ESIIState) -> tuple[np.ndarray, np.ndarray]:
        if len(state.archive.f) or state.sub is None:
            return state.archive.X, state.archive.f
        return state.sub.best_X[None, :], np.array([state.sub.best_f])

    def init(self, task: Task, known: tuple[np.ndarray, np.ndarray] | None = None) -> ESIIState:
        """The first generation of the first restart. ``known`` (positions, values): minima an
        earlier search found (:mod:`rlns.algorithms.relay`); the global ones among them (within
        ``tolerance`` of their best) enter the archive with the default taboo distance, as if
        earlier restarts had archived them, so that the restarts avoid their basins."""
        d = task.problem.dim
        state = ESIIState(X=np.empty((0, d)), f=np.empty(0), archive=taboo.Archive.empty(d), radius=0.5 * np.sqrt(d))
        if known is not None and len(known[1]):
            X, f = np.asarray(known[0], dtype=float), np.asarray(known[1], dtype=float)
            state.best = float(f.min())
            glob = f - self.params.tolerance < state.best
            state.archive = taboo.Archive(X[glob], f[glob], np.full(int(glob.sum()), state.default_delta))
        return self.step(task, state)

    def step(self, task: Task, state: ESIIState) -> ESIIState:
        problem = task.problem
        strategy = self.strategy(problem.dim)
        if state.sub is None:
            state.sub = self._start(task, state)
        sub = state.sub
        tol_hist = int(TOL_HIST_SIZE[0] + TOL_HIST_SIZE[1] * problem.dim / strategy.lam)
        stag = int(STAGNATION[0] + STAGNATION[1] * (sub.iteration + 1) + STAGNATION[2] * problem.dim / strategy.lam)
        arch = state.archive
        L = sub.distances(sub.mean[None, :], arch.X)[0] if len(arch.f) else np.empty(0)  # normalised distances of the archive
        better = np.flatnonzero(arch.f < sub.best_f)  # archived solutions fitter than the subpopulation are taboo
        crit, top = taboo.critical_at(L[better], arch.delta[better], CRITICAL)
        T, delta = arch.X[better[crit]], arch.delta[better[crit]]
        state.max_criticality.append(top)
        self._track_merge(state, L)
        s, X = self._sample(task, sub, strategy, T, delta)
        f = task.evaluate(X)
        sub.record(f, max(stag, tol_hist))
        ok = taboo.taboo_ratios(sub, sub.elite_X, T, delta) >= 1.0  # elites re-enter only taboo-acceptable
        pool_X, pool_s, pool_f = np.concatenate([X, sub.elite_X[ok]]), np.concatenate([s, sub.elite_s[ok]]), np.concatenate([f, sub.elite_f[ok]])
        sub.recombine(pool_X, pool_s, pool_f, strategy, problem.lower, problem.upper)
        sub.flag = self._termination(task, state, sub, tol_hist, stag)
        state.X, state.f = np.concatenate([arch.X, X]), np.concatenate([arch.f, f])
        if sub.flag and not task.evaluate.exhausted:
            self._end_restart(task, state)
        return state

    # -- a restart's start: a centre outside the archived taboo regions ([RS22]) ----------
    def _start(self, task: Task, state: ESIIState) -> Subpopulation:
        problem, rng = task.problem, task.rng
        width = problem.upper - problem.lower
        A = (state.archive.X - problem.lower) / width  # the archive in the unit box
        R0 = state.radius
        while True:  # batches of the sequential draws: MAX_REJECTIONS + 1 failures shrink R0
            U = rng.random((MAX_REJECTIONS + 1, problem.dim))
            if len(A):
                ok = (np.linalg.norm(U[:, None, :] - A[None, :, :], axis=2) > state.archive.delta * R0).all(axis=1)
            else:
                ok = np.ones(len(U), dtype=bool)
            if ok.any():
                centre = U[np.argmax(ok)]
                break
            R0 *= self.params.taboo_shrink ** (1.0 / problem.dim)
        state.radius_used = R0
        state.merge_index, state.merge_count, state.merge_after, state.max_criticality = [], [], 0.0, []
        sigma = min(MAX_INITIAL_SIGMA, INITIAL_SIGMA_COEFF * R0)
        return Subpopulation.start(problem.lower + centre * width, sigma, width)

    def _sample(self, task: Task, sub: Subpopulation, strategy: Strategy, T: np.ndarray, delta: np.ndarray):
        """``lambda`` taboo-acceptable samples, infeasible ones repaired first ([RS22])."""
        problem, lam = task.problem, strategy.lam
        shrink = self.params.taboo_shrink ** (1.0 / problem.dim)
        factor, S, Xs, n = 1.0, [], [], 0
        while n < lam:
            s, X = sub.draw(task.rng, lam - n, strategy.tau_sigma)
            X = taboo.repair(X, sub.mean, problem.lower, problem.upper, task.rng)
            accepted, factor = taboo.accept_in_order(taboo.taboo_ratios(sub, X, T, delta), factor, shrink)
            S.append(s[accepted]), Xs.append(X[accepted])
            n += int(accepted.sum())
        return np.concatenate(S), np.vstack(Xs)

    def _track_merge(self, state: ESIIState, L: np.ndarray) -> None:
        """The archived solution most likely to share the subpopulation's basin:
        mergeability ``(delta + 1) / L`` with ``L`` the normalised distances to the mean."""
        arch = state.archive
        if len(arch.f) == 0:
            state.merge_index.append(-1), state.merge_count.append(0)
            return
        with np.errstate(divide="ignore"):
            m = (arch.delta + MERGE_CONST) / L
        state.merge_index.append(int(np.argmax(m))), state.merge_count.append(int((m > MERGE_THRESHOLD).sum()))

    # -- termination of the subpopulation ([RS22]) -----------------------------------------
    def _termination(self, task: Task, state: ESIIState, sub: Subpopulation, tol_hist: int, stag: int) -> int:
        if sub.condition() > MAX_CONDITION:
            return -2
        if sub.stagnated(stag, STAGNATION_BLOCK):
            return -1
        if sub.flat(tol_hist, TOL_HIST_FUN):
            return 1
        if sub.stretch.max() * sub.sigma < TOL_X:
            return 2
        if self._merges(task, state, sub, tol_hist):
            return 3
        if self._local(state, sub, tol_hist):
            return 4
        return 0

    def _merges(self, task: Task, state: ESIIState, sub: Subpopulation, tol_hist: int) -> bool:
        """One archived solution has been the only mergeable one for the last
        ``ceil(0.1 tolHistSize)`` generations and 10 points between it and the best show no
        hill: the subpopulation takes the archived solution as its result."""
        window = int(np.ceil(MERGE_WINDOW * tol_hist))
        if sub.iteration < MERGE_WINDOW * tol_hist or sub.iteration <= state.merge_after or not np.isfinite(sub.best_f):
            return False
        if not all(c == 1 for c in state.merge_count[-window:]):
            return False
        j = state.merge_index[-1]
        arch = state.archive
        same, _ = taboo.same_basin(task.evaluate, sub.best_X, sub.best_f, arch.X[j], arch.f[j], MERGE_FRACTIONS, TOL_HIST_FUN)
        if same:
            sub.best_X, sub.best_f = arch.X[j].copy(), float(arch.f[j])
            return True
        state.merge_after = sub.iteration + MERGE_INTERVAL * tol_hist
        return False

    def _local(self, state: ESIIState, sub: Subpopulation, tol_hist: int) -> bool:
        """Predicted local convergence: no critical taboo region for ``ws`` generations and
        a mean change of the best value below 4 % of its gap to the archive's values."""
        ws = int(2 + LOCAL_WINDOW * tol_hist)
        arch = state.archive
        if sub.iteration <= 2 + max(LOCAL_WINDOW * tol_hist, ws) or len(arch.f) == 0 or not np.isfinite(sub.best_f):
            return False
        if max(state.max_criticality[-ws:]) >= LOCAL_CRITICAL:
            return False
        change = np.mean(np.abs(np.diff(sub.best_history[-ws:])))
        return bool(change < LOCAL_COEFF * (sub.best_f - arch.f.max() - self.params.tolerance))

    # -- a restart's end: archive and taboo distances ([RS22]) -----------------------------
    def _end_restart(self, task: Task, state: ESIIState) -> None:
        sub, arch, p = state.sub, state.archive, self.params
        best = min(sub.best_f, state.best)
        arch.keep(arch.f - p.tolerance < best)  # archived minima no longer global are dropped
        found, hits = "local", np.zeros(len(arch.f))
        if sub.iteration > 1 and sub.best_f - p.tolerance <= best:
            j = self._match(task, arch, sub.best_X, sub.best_f)
            if j is None:
                found = "new"
                arch.append(sub.best_X, sub.best_f, state.default_delta)
            else:
                found, hits[j] = "old", 1
                if sub.best_f < arch.f[j] - TOL_HIST_FUN:
                    arch.X[j], arch.f[j] = sub.best_X, sub.best_f
        tau = np.sqrt(1.0 / task.problem.dim)
        arch.delta = taboo.adapt_esii(arch.delta, hits if found == "old" else np.zeros(len(arch.f)), found, tau, p.target_global_fraction, p.target_new_fraction)
        state.default_delta = taboo.percentile(arch.delta, DEFAULT_DELTA_PERCENTILE, state.default_delta)
        state.best = best
        state.radius = min(state.radius_used * R0_GROWTH, 0.5 * np.sqrt(task.problem.dim))
        state.restarts += 1
        state.sub = None

    def _match(self, task: Task, arch: taboo.Archive, x: np.ndarray, fx: float) -> int | None:
        """The archived solution (of the 5 nearest) sharing ``x``'s basin, or None: up to 10
        random points in the middle 80 % of each segment ([RS22])."""
        if len(arch.f) == 0:
            return None
        for j in np.argsort(np.linalg.norm(arch.X - x, axis=1), kind="stable")[:NEIGHBOURS]:
            fractions = 0.1 + 0.8 * task.rng.random(HILL_VALLEY_TRIALS)
            if taboo.same_basin(task.evaluate, x, fx, arch.X[j], arch.f[j], fractions, TOL_HIST_FUN)[0]:
                return int(j)
        return None


@functools.cache
def _strategy(population_factor: float, d: int) -> Strategy:
    """[RS22]'s subpopulation constants for dimension ``d`` (cached: asked every generation)."""
    lam = max(2, int(population_factor * np.sqrt(d)))
    mu = max(1, int(0.5 + lam * MU_RATIO))
    return Strategy.build(lam, mu, d, np.sqrt(TAU_SIGMA_COEFF / (2.0 * d)), int(np.ceil(ELITE_RATIO * lam)), effective=True)
