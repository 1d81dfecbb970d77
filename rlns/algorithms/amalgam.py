"""AMaLGaM-Univariate, HillVallEA's core search, batched over many independent searches.

Bosman, Grahl, Thierens, "Benchmarking parameter-free AMaLGaM on functions with and without
noise", Evolutionary Computation 21(3), 2013 ([AM13]), univariate (diagonal) variant, as
HillVallEA uses it ([HV18]). Each search ``r`` holds a selection (its
population), a mean, per-coordinate variances and the distribution multiplier ``c``:

- estimate ([AM13]): maximum-likelihood mean and variances of the selection
  (the mean is the best solution while ``c < 1``, the reading of HillVallEA's code for a
  shrinking distribution); a one-member cluster gets variance ``0.01 * edge`` ([HV18]);
- sample ``size - 1`` points from ``N(mean, c * var)`` clipped to the box, keep the best
  (elitism); anticipated mean shift ([AM13], AMS): the first ``floor(0.5 * tau * size)``
  are moved by ``delta_AMS * c * (mean - previous mean)``, ``delta_AMS = 2``, halving the
  move until it stays in the box;
- truncation selection of the best ``floor(tau * size)``, ``tau = 0.35``;
- adaptive variance scaling with the standard-deviation ratio ([AM13]):
  ``eta_DEC = 0.9``, ``theta_SDR = 1``, ``NIS_MAX = 25 + d``;
- termination: ``c < 1e-10``, relative spread of the selection's values ``< 1e-12``, or
  largest standard deviation ``< 1e-15`` relative to the mean's largest coordinate.

Population size ``max(floor(2 / tau + 1), 10 sqrt(d))`` ([AM13], univariate).
All searches of one batch share one sample size; every generation of every active search
is one evaluation call.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from rlns.problems.base import Problem

TAU = 0.35
ETA_DEC = 0.9
THETA_SDR = 1.0
DELTA_AMS = 2.0
PARAM_STD_TOL = 1e-15
FITNESS_STD_TOL = 1e-12
MULTIPLIER_TOL = 1e-10
AMS_HALVINGS = 12  # the AMS move is halved at most 11 times to stay in the box
AMS_STEPS = 0.5 ** np.arange(AMS_HALVINGS)  # the move's fractions 1, 1/2, ..., 1/2**11


def recommended_size(dim: int) -> int:
    """[AM13] univariate population size ``max(floor(2 / tau + 1), 10 sqrt(d))``."""
    return int(max(int(2.0 / TAU + 1.0), 10.0 * np.sqrt(dim)))


@dataclasses.dataclass
class CoreSearches:
    """Batched state of ``K`` searches; row ``r`` is one search."""

    cluster_X: list[np.ndarray]  # the starting clusters (any size), read by generation 0 only
    sel_X: np.ndarray | None  # (K, keep, d) selections after generation 0; None before any
    sel_f: np.ndarray | None  # (K, keep)
    mean: np.ndarray  # (K, d)
    var: np.ndarray  # (K, d) last estimated variances
    mult: np.ndarray  # (K,) distribution multiplier c
    nis: np.ndarray  # (K,) no-improvement stretch
    best_X: np.ndarray  # (K, d)
    best_f: np.ndarray  # (K,)
    generation: np.ndarray  # (K,)
    history: list[list[float]]  # mean selection value after each generation
    edge: float
    converged: np.ndarray  # (K,) [AM13] termination met by the latest selection

    @property
    def size(self) -> int:
        return len(self.best_f)


class AMaLGaMUnivariate:
    name = "amalgam_univariate"

    def recommended_size(self, dim: int) -> int:
        return recommended_size(dim)

    def start(self, clusters: list[tuple[np.ndarray, np.ndarray]], edge: float) -> CoreSearches:
        """One search per cluster (rows sorted best first), initialised from its members."""
        means = np.array([X.mean(axis=0) for X, _ in clusters])
        K, d = means.shape
        return CoreSearches(
            cluster_X=[X for X, _ in clusters],
            sel_X=None,
            sel_f=None,
            mean=means,
            var=np.zeros((K, d)),
            mult=np.ones(K),
            nis=np.zeros(K),
            best_X=np.array([X[0] for X, _ in clusters]),
            best_f=np.array([f[0] for _, f in clusters]),
            generation=np.zeros(K, dtype=int),
            history=[[float(f.mean())] for _, f in clusters],
            edge=edge,
            converged=np.zeros(K, dtype=bool),
        )

    def terminated(self, s: CoreSearches, rows: np.ndarray) -> np.ndarray:
        """[AM13] termination of searches ``rows`` (never before their first generation),
        as :meth:`update` found it for their latest selection."""
        return s.converged[rows]

    @staticmethod
    def _converged(S: np.ndarray, F: np.ndarray, mean_f: np.ndarray, var: np.ndarray, mult: np.ndarray) -> np.ndarray:
        """[AM13] termination of searches with selections ``S`` (m, k, d), values ``F``
        (m, k) of mean ``mean_f``, estimated variances ``var`` and multipliers ``mult``."""
        k = F.shape[1]
        m = np.abs(S.sum(axis=1) / k).max(axis=1)
        sd = np.sqrt(var.max(axis=1))
        fm = np.abs(mean_f)
        dev = F - mean_f[:, None]
        std_f = np.sqrt((dev * dev).sum(axis=1) / k)  # as np.std: deviations from the mean
        rel_f = np.divide(std_f, fm, out=np.zeros(len(F)), where=fm > 0)
        spread = np.divide(sd, m, out=sd.copy(), where=m > 0)
        return (spread < PARAM_STD_TOL) | ((k > 1) & (rel_f < FITNESS_STD_TOL)) | (mult < MULTIPLIER_TOL)

    def sample(self, s: CoreSearches, rows: np.ndarray, size: int, problem: Problem, rng: np.random.Generator) -> np.ndarray:
        """Estimate and sample one generation of searches ``rows``: (len(rows), size - 1, d).

        Searches past their first generation hold equal-sized selections and are estimated
        as one stacked array; a first generation (a cluster of any size) row by row."""
        old_mean, mult = s.mean[rows], s.mult[rows]
        first_gen = s.generation[rows] == 0
        later, later_mult = rows, mult
        if first_gen.any():
            self._estimate_first(s, rows[first_gen])
            later, later_mult = rows[~first_gen], mult[~first_gen]
        if len(later):
            S, k = s.sel_X[later], s.sel_X.shape[1]
            mu = np.where((later_mult < 1.0)[:, None], s.best_X[later], S.sum(axis=1) / k)
            s.mean[later] = mu
            s.var[later] = np.full_like(mu, 0.01 * s.edge) if k == 1 else ((S - mu[:, None, :]) ** 2).sum(axis=1) / k
        mean = s.mean[rows]
        scale = np.sqrt(mult[:, None] * s.var[rows])
        Z = rng.standard_normal((len(rows), size - 1, problem.dim))
        new = np.minimum(np.maximum(mean[:, None, :] + scale[:, None, :] * Z, problem.lower), problem.upper)
        n_ams = min(int(0.5 * TAU * size), size - 1)
        if n_ams > 0:
            shift = (DELTA_AMS * mult)[:, None] * (mean - old_mean)
            base = new[:, :n_ams, :]
            # halvings h = 0..11 of the move at once; the first that stays in the box is taken
            trials = base[None] + AMS_STEPS[:, None, None, None] * shift[None, :, None, :]
            ok = ((trials >= problem.lower) & (trials <= problem.upper)).all(axis=3)
            moved = base + AMS_STEPS[ok.argmax(axis=0)][:, :, None] * shift[:, None, :]
            new[:, :n_ams, :] = np.where(ok.any(axis=0)[:, :, None], moved, base)
        return new

    @staticmethod
    def _estimate_first(s: CoreSearches, rows: np.ndarray) -> None:
        """Mean and variances of searches ``rows`` from their clusters (any size)."""
        for r in rows:
            X = s.cluster_X[r]
            s.mean[r] = s.best_X[r] if s.mult[r] < 1.0 else X.mean(axis=0)
            s.var[r] = np.full(X.shape[1], 0.01 * s.edge) if len(X) == 1 else ((X - s.mean[r]) ** 2).mean(axis=0)

    def update(self, s: CoreSearches, rows: np.ndarray, new: np.ndarray, f_new: np.ndarray, size: int) -> None:
        """Elitist truncation selection and the [AM13] multiplier update of searches ``rows``
        (all at once: every population here has ``size`` members)."""
        keep = max(int(TAU * size), 1)
        old_best, var = s.best_f[rows], s.var[rows]
        X = np.concatenate([s.best_X[rows][:, None, :], new], axis=1)
        f = np.concatenate([old_best[:, None], f_new], axis=1)
        order = np.argsort(f, axis=1, kind="stable")
        by_row = np.arange(len(rows))[:, None]
        X, f = X[by_row, order], f[by_row, order]
        better = f < old_best[:, None]
        count = better.sum(axis=1)
        improved = count > 0  # the best of the generation beats the elite
        sd = np.sqrt(s.mult[rows, None] * var)
        total = np.where(better[:, :, None], X, 0.0).sum(axis=1)
        avg = np.divide(total, count[:, None], out=np.zeros_like(total), where=improved[:, None])
        z = np.divide(avg - s.mean[rows], sd, out=np.zeros_like(sd), where=sd > 0)
        sdr = np.where(improved, np.abs(z).max(axis=1), 0.0)
        mult = self._multiplier(s, rows, improved, sdr)
        s.best_X[rows], s.best_f[rows] = X[:, 0], f[:, 0]
        s.generation[rows] += 1
        if s.sel_X is None:
            s.sel_X, s.sel_f = np.empty((s.size, keep, X.shape[2])), np.empty((s.size, keep))
        S, F = X[:, :keep], f[:, :keep]
        s.sel_X[rows], s.sel_f[rows] = S, F
        mean_f = F.sum(axis=1) / keep
        s.converged[rows] = self._converged(S, F, mean_f, var, mult)
        for r, value in zip(rows.tolist(), mean_f.tolist()):
            s.history[r].append(value)

    @staticmethod
    def _multiplier(s: CoreSearches, rows: np.ndarray, improved: np.ndarray, sdr: np.ndarray) -> np.ndarray:
        """[AM13], with ``NIS_MAX = 25 + d``, for searches ``rows`` at once; returns their new
        multipliers."""
        nis_max = 25 + s.mean.shape[1]
        mult, nis = s.mult[rows], s.nis[rows]
        up = np.maximum(mult, 1.0)
        up = np.where(sdr > THETA_SDR, up / ETA_DEC, up)
        nis_down = np.where(mult <= 1.0, nis + 1, nis)
        down = np.where((mult > 1.0) | (nis_down >= nis_max), mult * ETA_DEC, mult)
        down = np.where((down < 1.0) & (nis_down < nis_max), 1.0, down)
        new = np.where(improved, up, down)
        s.mult[rows] = new
        s.nis[rows] = np.where(improved, 0, nis_down)
        return new
