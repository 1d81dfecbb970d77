"""CDE: crowding differential evolution with neighbourhood mutation (NCDE).

Source: B. Y. Qu, P. N. Suganthan, J. J. Liang, "Differential evolution with
neighborhood mutation for multimodal optimization", IEEE TEVC 16(5):601-614, 2012
(section II: DE and crowding DE; section III: neighbourhood mutation and the NCDE
procedure). The RLNS paper (Hong, Shen, Pan) calls it CDE and sets CR = 0.9, F = 0.9
(its Table 4). The equations carry our labels (NC1)-(NC5), because the printed equation
numbers could not be checked (docs/algorithms/cde.md, which states every choice).

One iteration (one generation, ``n`` evaluations) is NCDE Steps 1-2:

1. *Neighbourhood mutation* (Step 1). (NC1) the subpopulation of target ``i`` is its
   ``m`` nearest individuals by Euclidean distance, ``i`` itself included; (NC2) the
   mutant is DE/rand/1, ``v_i = x_r1 + F (x_r2 - x_r3)``, with ``r1, r2, r3`` distinct
   members of that subpopulation other than ``i``; (NC3) binomial crossover makes the
   trial ``u_i``; (NC5) ``m`` decreases linearly over the run
   (:meth:`CDE.neighbourhood_size`).
2. *Crowding* (Step 2, the replacement of crowding DE). (NC4) each trial is compared with
   the individual of the current population nearest to it -- not with its parent -- and
   replaces it if strictly fitter. The trials of a generation are matched in rounds: when
   several are nearest the same individual only the best competes, and the others try
   again against the updated population (:func:`crowding_replace`), a vectorised stand-in
   for the one-trial-at-a-time loop of the authors' code.

The neighbourhoods and the first crowding round share one ``cKDTree`` of the population;
each further crowding round rebuilds it on the updated population (n log n, no n x n).
Once the compiled kernels are taken (``rlns-run`` warms them), a round's nearest
individuals, and from 8 dimensions the neighbourhoods, come from compiled all-pairs loops
instead, the tree answering only (near) ties, so the answers are the tree's
(:func:`nearest_individuals`, :func:`nearest_others`; :mod:`rlns.algorithms.neighbour_kernels`).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.spatial import cKDTree

from rlns.algorithms.base import Algorithm, State, Task, clip_to_bounds
from rlns.algorithms.kernel_path import neighbour_kernels
from rlns.errors import ConfigError
from rlns.params import in_range, param

DONORS = 3  # r1, r2, r3 of DE/rand/1, (NC2)


@dataclasses.dataclass
class CDEParams:
    scale_factor: float = param(
        0.9, in_range(0.0, 2.0, lo_open=True), "F of DE/rand/1 (NC2); RLNS paper Table 4 (F = 0.9)"
    )
    crossover_rate: float = param(
        0.9, in_range(0.0, 1.0), "CR of binomial crossover (NC3); RLNS paper Table 4 (CR = 0.9)"
    )
    neighbourhood_start: int | None = param(
        None,
        in_range(DONORS + 1),
        "m of (NC1) in the first generation (NC5); null = authors' code: 10 if population <= 200 else 50",
    )
    neighbourhood_end: int | None = param(
        None,
        in_range(DONORS + 1),
        "m of (NC1) in the last generation (NC5); null = authors' code: 5 if population <= 200 else 20",
    )
    crowding_rounds: int = param(
        10,
        in_range(1),
        "rounds of the crowding replacement (NC4) per generation (1 = generational crowding); more "
        "rounds approach the authors' one-trial-at-a-time loop (docs/algorithms/cde.md)",
    )


class CDE(Algorithm):
    name = "cde"
    label = "CDE"
    Params = CDEParams

    def __init__(self, **params):
        super().__init__(**params)
        p = self.params
        if (p.neighbourhood_start is None) != (p.neighbourhood_end is None):
            raise ConfigError("algorithm.neighbourhood_end", "set both neighbourhood_start and _end, or neither")
        if p.neighbourhood_start is not None and p.neighbourhood_end > p.neighbourhood_start:
            raise ConfigError(
                "algorithm.neighbourhood_end",
                f"must be <= neighbourhood_start={p.neighbourhood_start} (got {p.neighbourhood_end})",
            )

    def min_population(self) -> int:
        return DONORS + 1

    def neighbourhood_size(self, iteration: int, iterations: int, population: int) -> int:
        """(NC5) m for the generation after ``iteration`` completed ones (section III).

        ``m = floor(m_end + (m_start - m_end) (W - w) / W)``: from ``m_start`` down towards
        ``m_end`` (the paper: "from a relatively large value to a small value"; the
        schedule and the defaults 10 -> 5 for n <= 200, 50 -> 20 otherwise are those of
        the authors' code, whose FES / MaxFES equals w / W here). Capped at ``n``; ``w / W``
        capped at 1 (a run on an evaluation budget may outlast its planned iterations).
        """
        p = self.params
        if p.neighbourhood_start is None:
            start, end = (10, 5) if population <= 200 else (50, 20)
        else:
            start, end = p.neighbourhood_start, p.neighbourhood_end
        remaining = max((iterations - iteration) / iterations, 0.0)
        return min(population, int(np.floor(end + (start - end) * remaining)))

    def init(self, task: Task) -> State:
        X = task.problem.sample_uniform(task.population, task.rng)
        return State(X=X, f=task.evaluate(X))

    def step(self, task: Task, state: State) -> State:
        X, f = state.X, state.f
        m = self.neighbourhood_size(state.iteration, task.iterations, len(X))
        tree = cKDTree(X)
        donors = neighbourhood_donors(tree, X, m, task.rng)
        U = binomial_crossover(X, mutate(X, donors, self.params.scale_factor), self.params.crossover_rate, task.rng)
        U = clip_to_bounds(U, task.problem)
        X, f = crowding_replace(tree, X, f, U, task.evaluate(U), self.params.crowding_rounds)
        return State(X=X, f=f, iteration=state.iteration)


def nearest_others(tree: cKDTree, X: np.ndarray, m: int) -> np.ndarray:
    """(NC1) (n, m-1) indices: the subpopulation of each target (its m nearest) minus itself.

    NCDE Step 1: "select m smallest Euclidean distance individuals to form a
    subpopulation". The target is dropped from its own row; where duplicates hide it from
    the ``m`` returned, the farthest of the row is dropped instead.
    """
    n = len(X)
    compiled = neighbour_kernels()
    if compiled is None or X.shape[1] < compiled.NEAREST_MIN_DIM:
        idx = tree.query(X, k=m)[1].reshape(n, m)
    else:  # the tree's rows in the tree's order, the tree asked only where ties could reorder them
        idx, clear = compiled.nearest_all_pairs(X, X, m, True)
        if not clear.all():
            idx[~clear] = tree.query(X[~clear], k=m)[1].reshape(-1, m)
    is_self = idx == np.arange(n)[:, None]
    is_self[~is_self.any(axis=1), -1] = True
    return idx[~is_self].reshape(n, m - 1)


def neighbourhood_donors(tree: cKDTree, X: np.ndarray, m: int, rng: np.random.Generator) -> np.ndarray:
    """(NC2) (n, 3) distinct donors r1, r2, r3 per target, uniform over its (NC1) neighbours."""
    others = nearest_others(tree, X, m)
    picks = np.argsort(rng.random(others.shape), axis=1)[:, :DONORS]
    return np.take_along_axis(others, picks, axis=1)


def mutate(X: np.ndarray, donors: np.ndarray, scale_factor: float) -> np.ndarray:
    """(NC2) DE/rand/1 mutants: ``v_i = x_r1 + F (x_r2 - x_r3)``."""
    return X[donors[:, 0]] + scale_factor * (X[donors[:, 1]] - X[donors[:, 2]])


def binomial_crossover(X: np.ndarray, V: np.ndarray, crossover_rate: float, rng: np.random.Generator) -> np.ndarray:
    """(NC3) trials: ``u_ij = v_ij`` if ``rand_ij <= CR`` or ``j = j_rand(i)``, else ``x_ij``."""
    n, dim = X.shape
    take = rng.random((n, dim)) <= crossover_rate
    take[np.arange(n), rng.integers(dim, size=n)] = True
    return np.where(take, V, X)


def crowding_replace(tree: cKDTree | None, X: np.ndarray, f: np.ndarray, U: np.ndarray, fu: np.ndarray, rounds: int = 1):
    """(NC4) crowding (NCDE Step 2): each trial competes with its nearest individual of ``X``.

    ``tree`` indexes ``X`` (None: built if needed). A trial replaces its nearest individual when strictly fitter
    (``fu < f``). In each round, the trials nearest the same individual are resolved best
    first (the lowest trial index on equal values): only that one competes. The others --
    tie losers -- compete again in the next round against the updated population, where
    the individual they chose now holds the winner (as in the authors' sequential loop,
    where later trials see earlier replacements). ``rounds=1`` is plain generational
    crowding. Returns the new ``(X, f)``; the inputs are not modified.
    """
    X, f = X.copy(), f.copy()
    pending = np.arange(len(U))
    for round_ in range(rounds):
        nearest = nearest_individuals(X, U[pending], tree if round_ == 0 else None)
        order = np.lexsort((fu[pending], nearest))  # by slot, then by value; stable on ties
        slot_sorted = nearest[order]
        first = np.r_[True, slot_sorted[1:] != slot_sorted[:-1]]
        best, slots = pending[order[first]], slot_sorted[first]
        wins = fu[best] < f[slots]
        X[slots[wins]] = U[best[wins]]
        f[slots[wins]] = fu[best[wins]]
        pending = pending[order[~first]]
        if not len(pending):
            break
    return X, f


def nearest_individuals(X: np.ndarray, V: np.ndarray, tree: cKDTree | None = None) -> np.ndarray:
    """The row of ``X`` nearest each row of ``V``, as ``cKDTree(X).query(V, k=1)`` answers
    (``tree``: that tree, if built). Once the compiled kernels are taken
    (:mod:`rlns.algorithms.kernel_path`), every pair is compared in a compiled loop and the
    tree is asked only for the trials with a (near) tie (:mod:`rlns.algorithms.neighbour_kernels`)."""
    compiled = neighbour_kernels()
    if compiled is None:
        return (tree or cKDTree(X)).query(V, k=1)[1]
    nearest, clear = compiled.nearest_rows(X, V)
    if not clear.all():
        nearest[~clear] = (tree or cKDTree(X)).query(V[~clear], k=1)[1]
    return nearest
