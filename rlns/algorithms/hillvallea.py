"""HillVallEA: hill-valley clustering, one core search per cluster, elitist archive, restarts.

Maree, Alderliesten, Thierens, Bosman, GECCO 2018 ([HV18]) with the GECCO 2019
competition changes ([HV19], arXiv 1907.10988: scattered sampling, force-accepted short
edges). Every rule with its source and the readings where the papers leave a detail open:
docs/algorithms/hillvallea.md. The pieces live in :mod:`rlns.algorithms.hillvalley` (test,
clustering, archive, sampling) and :mod:`rlns.algorithms.amalgam` (core search).

One ``step`` is either a clustering phase (a new restart: sample, select, cluster, start a
core search per new cluster) or one generation of every active core search, evaluated in
one call. A restart ends when every core search has stopped; its candidates then enter
the archive, and if none was a new optimum the sample size doubles and the core-search
size grows by 10 % ([HV18]). The answer (:meth:`solutions`) is the archive.
HillVallEA sizes its own populations: ``task.population`` is not used.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from rlns.algorithms import hillvalley as hv
from rlns.algorithms.amalgam import TAU, AMaLGaMUnivariate, CoreSearches
from rlns.algorithms.base import Algorithm, State, Task
from rlns.params import in_range, param

INITIAL_SAMPLE = 2**6  # [HV18]: N starts at 64
SAMPLE_GROWTH = 2.0  # N doubles after a restart without a new optimum
CORE_SIZE_FACTOR = 0.8  # core-search size starts at 0.8 x the core search's recommended size
CORE_SIZE_GROWTH = 1.1  # and grows by 10 % with N
APPROACH_EVERY = 5  # [HV18]: check every 5 generations whether a search walks into an elite
LOCAL_LOOKBACK = 5  # generations of mean-value history of the local-optimum prediction
LOCAL_HORIZON = 50  # a search predicted to need 50x the slowest elite's generations is stopped
EMPTY_RESTARTS = 3  # stop after three clusterings in a row that leave nothing to search


@dataclasses.dataclass(frozen=True)
class HillVallEAParams:
    tolerance: float = param(1e-5, in_range(0.0, lo_open=True), "TargetTolFun: values within this of the best are global ([HV18])")
    stop_at_known_optima: bool = param(
        False, None, "benchmark shortcut of the authors' code: stop restarting once the archive holds as many optima as the problem lists (off: the league table does not use it)"
    )


@dataclasses.dataclass
class HillVallEAState(State):
    archive: hv.EliteArchive = None
    searches: CoreSearches | None = None
    active: np.ndarray = None
    candidates_X: list = dataclasses.field(default_factory=list)
    candidates_f: list = dataclasses.field(default_factory=list)
    candidates_gen: list = dataclasses.field(default_factory=list)
    sample_size: float = INITIAL_SAMPLE
    core_size: float = 0.0
    previous_X: np.ndarray = None
    previous_labels: np.ndarray = None
    empty_restarts: int = 0
    slowest: int = 0  # most generations any archived optimum's search took
    restarts: int = 0
    done: bool = False


def _remaining(task: Task) -> float:
    r = getattr(task.evaluate, "remaining", None)
    return np.inf if r is None else r


class HillVallEA(Algorithm):
    name = "hillvallea"
    Params = HillVallEAParams
    core = AMaLGaMUnivariate()

    def min_population(self) -> int:
        return 1

    def finished(self, state: HillVallEAState) -> bool:
        """The restart scheme has ended (R15, R16) before the budget was spent."""
        return state.done

    def solutions(self, state: HillVallEAState) -> tuple[np.ndarray, np.ndarray]:
        return state.archive.X, state.archive.f

    def init(self, task: Task) -> HillVallEAState:
        return self._cluster(task, self._new_state(task, HillVallEAState))

    def _new_state(self, task: Task, cls: type) -> HillVallEAState:
        d = task.problem.dim
        return cls(
            X=np.empty((0, d)),
            f=np.empty(0),
            archive=hv.EliteArchive.empty(d, self.params.tolerance),
            core_size=CORE_SIZE_FACTOR * self.core.recommended_size(d),
            previous_X=np.empty((0, d)),
            previous_labels=np.empty(0, dtype=int),
        )

    def step(self, task: Task, state: HillVallEAState) -> HillVallEAState:
        if state.done:
            return state
        if state.searches is None or not state.active.any():
            return self._cluster(task, state)
        return self._generation(task, state)

    # -- a restart: sample, select, cluster, start the core searches ([HV18]) --------
    def _cluster(self, task: Task, state: HillVallEAState) -> HillVallEAState:
        problem, n = task.problem, int(state.sample_size)
        known = len(getattr(problem, "global_optima", ()))
        if n > _remaining(task) or (self.params.stop_at_known_optima and known and len(state.archive.f) >= known):
            return self._finish(state)
        X = hv.scattered_sample(problem, n, state.previous_X, state.previous_labels, task.rng)
        return self._cluster_sample(task, state, X, task.evaluate(X))

    def _cluster_sample(
        self, task: Task, state: HillVallEAState, X: np.ndarray, f: np.ndarray, keep: int | None = None
    ) -> HillVallEAState:
        """Select the best ``keep`` (default ``floor(tau n)``), cluster them with the archive
        and start a core search per new cluster (one restart's start)."""
        problem, n = task.problem, len(f)
        order = np.argsort(f, kind="stable")
        X, f = X[order], f[order]
        m = int(TAU * n) if keep is None else keep
        sel_X = np.vstack([X[:m], state.archive.X])
        sel_f = np.concatenate([f[:m], state.archive.f])
        elite = np.arange(len(sel_f)) >= m
        order = np.argsort(sel_f, kind="stable")
        sel_X, sel_f, elite = sel_X[order], sel_f[order], elite[order]
        clustering = hv.hill_valley_clustering(sel_X, sel_f, elite, task.evaluate, hv.edge_length(problem, len(sel_f)))
        labels = np.full(n, -1)
        from_sample = np.flatnonzero(~elite)
        labels[order[from_sample]] = clustering.labels[from_sample]
        state.previous_X, state.previous_labels = X, labels
        clusters = hv.clusters_of(clustering, sel_X, sel_f, elite)
        state.restarts += 1
        if not clusters:
            state.sample_size *= SAMPLE_GROWTH**2
            state.empty_restarts += 1
            if state.empty_restarts == EMPTY_RESTARTS:
                return self._finish(state)
            state.searches, state.active = None, None
            return self._publish(state, X, f)
        state.empty_restarts = 0
        state.searches = self.core.start(clusters, hv.edge_length(problem, len(sel_f)))
        state.active = np.ones(len(clusters), dtype=bool)
        return self._publish(state, X, f)

    # -- one generation of every active core search ---------------------------------------
    def _generation(self, task: Task, state: HillVallEAState) -> HillVallEAState:
        s, size = state.searches, int(state.core_size)
        C, A = len(state.candidates_f), len(state.archive.f)
        reserve = 1 + C * hv.ARCHIVE_TRIALS * (A + 0.5 * C)
        rows = np.flatnonzero(state.active)
        if _remaining(task) <= reserve + size * len(rows):
            for r in rows:  # out of budget: every running search offers its best
                self._offer(state, r)
            state.active[:] = False
            self._end_restart(task, state)
            return self._finish(state)
        rows = self._checks(task, state, rows)
        if len(rows):
            new = self.core.sample(s, rows, size, task.problem, task.rng)
            f_new = task.evaluate(new.reshape(-1, task.problem.dim)).reshape(new.shape[:2])
            self.core.update(s, rows, new, f_new, size)
        if not state.active.any():
            self._end_restart(task, state)
        return self._publish(state, s.best_X[state.active], s.best_f[state.active])

    def _checks(self, task: Task, state: HillVallEAState, rows: np.ndarray) -> np.ndarray:
        """The stopping rules checked before a generation, in the authors' order: walking
        into an elite (every 5th generation), converging to a local optimum, the core
        search's own termination (its best becomes a candidate if it is good enough)."""
        s = state.searches
        due = rows[(1 + s.generation[rows]) % APPROACH_EVERY == 0]
        if len(due):
            state.active[due[self._approaching(task, state, due)]] = False
            rows = rows[state.active[rows]]
        if state.candidates_f or len(state.archive.f):  # else no search can be predicted local
            local = self._local(state, rows)
            state.active[rows[local]] = False
            rows = rows[~local]
        stop = self.core.terminated(s, rows)
        if stop.any():
            for r in rows[stop]:
                if len(state.archive.f) == 0 or s.best_f[r] < state.archive.best + self.params.tolerance:
                    self._offer(state, r)
            state.active[rows[stop]] = False
            rows = rows[~stop]
        return rows

    def _approaching(self, task: Task, state: HillVallEAState, rows: np.ndarray) -> np.ndarray:
        """[HV18]: a search whose best joins (5-point test) its nearest archived or
        candidate optimum that is no worse than it (within the tolerance) is stopped."""
        s, tol, arch = state.searches, self.params.tolerance, state.archive
        cand_X = np.array(state.candidates_X).reshape(-1, s.mean.shape[1])
        cand_f = np.array(state.candidates_f, dtype=float)
        fb, xb = s.best_f[rows], s.best_X[rows]
        ok_a = arch.f[None, :] < fb[:, None] + tol
        best_a = np.minimum(fb, np.where(ok_a, arch.f[None, :], np.inf).min(axis=1, initial=np.inf))
        ok = np.hstack([ok_a, cand_f[None, :] < best_a[:, None] + tol])  # (rows, archive + candidates)
        P, pf = np.vstack([arch.X, cand_X]), np.concatenate([arch.f, cand_f])
        out = np.zeros(len(rows), dtype=bool)
        which = np.flatnonzero(ok.any(axis=1))
        if len(which):
            dist = np.where(ok[which], ((P[None, :, :] - xb[which, None, :]) ** 2).sum(axis=2), np.inf)
            j = dist.argmin(axis=1)  # the nearest of the no-worse archived and candidate optima
            r_ = rows[which]
            same, _ = hv.hill_valley_test(task.evaluate, P[j], pf[j], s.best_X[r_], s.best_f[r_], np.full(len(r_), hv.ARCHIVE_TRIALS))
            out[which] = same
        return out

    def _local(self, state: HillVallEAState, rows: np.ndarray) -> np.ndarray:
        """HillVallEA's code: a search clearly worse than the best optimum whose mean value
        has fallen for 5 generations is stopped when extrapolating that fall to within 1e-12
        of the best takes more than 50x the generations the slowest optimum took. Called
        once an optimum is known (archived or a candidate)."""
        out = np.zeros(len(rows), dtype=bool)
        s = state.searches
        best = min([state.archive.best] + list(state.candidates_f))
        slowest = max(state.candidates_gen + [state.slowest])
        for n, r in enumerate(rows):
            h = s.history[r]
            if s.best_f[r] <= best + self.params.tolerance or len(h) < LOCAL_LOOKBACK:
                continue
            w = h[-LOCAL_LOOKBACK:]
            if any(w[i] < w[i + 1] for i in range(LOCAL_LOOKBACK - 1)):
                continue
            cur, prev = w[-1] - best, w[0] - best
            if cur <= 0.0 or prev <= 0.0:
                continue
            rate = (cur - prev) / prev
            if rate <= -1.0 or rate >= 0.0:
                continue
            tto = LOCAL_LOOKBACK * np.log(1e-12 / cur) / np.log1p(rate)
            out[n] = s.generation[r] + tto > LOCAL_HORIZON * slowest
        return out

    def _offer(self, state: HillVallEAState, r: int) -> None:
        s = state.searches
        state.candidates_X.append(s.best_X[r].copy())
        state.candidates_f.append(float(s.best_f[r]))
        state.candidates_gen.append(int(s.generation[r]))

    def _end_restart(self, task: Task, state: HillVallEAState) -> None:
        """End of a restart ([HV18]): candidates into the archive; no new optimum ->
        larger sample and core searches."""
        X = np.array(state.candidates_X).reshape(-1, task.problem.dim)
        f = np.array(state.candidates_f, dtype=float)
        if len(f):
            state.slowest = max(state.slowest, max(state.candidates_gen))
        new = state.archive.add(task.evaluate, X, f)
        state.candidates_X, state.candidates_f, state.candidates_gen = [], [], []
        if new == 0:
            state.core_size *= CORE_SIZE_GROWTH
            state.sample_size *= SAMPLE_GROWTH

    def _publish(self, state: HillVallEAState, X: np.ndarray, f: np.ndarray) -> HillVallEAState:
        """``state.X, state.f``: the archive plus what is being searched (never empty)."""
        state.X = np.vstack([state.archive.X, X]) if len(X) else state.archive.X
        state.f = np.concatenate([state.archive.f, f]) if len(f) else state.archive.f
        if len(state.f) == 0:
            state.X, state.f = np.zeros((1, state.X.shape[1])), np.array([np.inf])
        return state

    def _finish(self, state: HillVallEAState) -> HillVallEAState:
        state.done = True
        state.searches, state.active = None, None
        return self._publish(state, np.empty((0, state.X.shape[1])), np.empty(0))
