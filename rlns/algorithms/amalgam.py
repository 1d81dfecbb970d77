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
is one evaluation call. The arithmetic of a generation after the first runs in compiled
loops (:mod:`rlns.algorithms.hillvallea_kernels`) once compiled, else in their array form,
bit-identical (:mod:`rlns.algorithms.kernel_path`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from rlns.algorithms.kernel_path import kernels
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

    def sample(self, s: CoreSearches, rows: np.ndarray, size: int, problem: Problem, rng: np.random.Generator) -> np.ndarray:
        """Estimate and sample one generation of searches ``rows``: (len(rows), size - 1, d).

        A first generation (a cluster of any size) is estimated row by row here; searches
        past it hold equal-sized selections and are estimated in the compiled kernel
        (:func:`~rlns.algorithms.hillvallea_kernels.estimate_and_sample`), which also samples,
        clips and applies the anticipated mean shift."""
        old_mean = s.mean[rows]
        first_gen = s.generation[rows] == 0
        if first_gen.any():
            self._estimate_first(s, rows[first_gen])
        d = problem.dim
        Z = rng.standard_normal((len(rows), size - 1, d))
        sel_X = np.empty((0, 1, d)) if s.sel_X is None else s.sel_X
        n_ams = min(int(0.5 * TAU * size), size - 1)
        return kernels().estimate_and_sample(
            sel_X, s.best_X, s.mean, s.var, s.mult, rows[~first_gen], rows, old_mean, Z,
            problem.lower, problem.upper, n_ams, s.edge, DELTA_AMS, AMS_STEPS,
        )  # fmt: skip

    @staticmethod
    def _estimate_first(s: CoreSearches, rows: np.ndarray) -> None:
        """Mean and variances of searches ``rows`` from their clusters (any size)."""
        for r in rows:
            X = s.cluster_X[r]
            s.mean[r] = s.best_X[r] if s.mult[r] < 1.0 else X.mean(axis=0)
            s.var[r] = np.full(X.shape[1], 0.01 * s.edge) if len(X) == 1 else ((X - s.mean[r]) ** 2).mean(axis=0)

    def update(self, s: CoreSearches, rows: np.ndarray, new: np.ndarray, f_new: np.ndarray, size: int) -> None:
        """Elitist truncation selection, the [AM13] multiplier update (``NIS_MAX = 25 + d``)
        and the termination test of searches ``rows``, all in the compiled kernel
        (:func:`~rlns.algorithms.hillvallea_kernels.select_and_adapt`): every population here
        has ``size`` members."""
        keep = max(int(TAU * size), 1)
        if s.sel_X is None:
            s.sel_X, s.sel_f = np.empty((s.size, keep, new.shape[2])), np.empty((s.size, keep))
        mean_f = kernels().select_and_adapt(
            s.best_X, s.best_f, s.mean, s.var, s.mult, s.nis, s.generation, s.sel_X, s.sel_f, s.converged,
            rows, new, f_new, keep, 25 + s.mean.shape[1], ETA_DEC, THETA_SDR, PARAM_STD_TOL, FITNESS_STD_TOL, MULTIPLIER_TOL,
        )  # fmt: skip
        for r, value in zip(rows.tolist(), mean_f.tolist()):
            s.history[r].append(value)
