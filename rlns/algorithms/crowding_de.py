"""CrowdingDE: differential evolution with crowding replacement (Thomsen 2004).

Source: R. Thomsen, "Multimodal optimization using crowding-based differential
evolution", Proc. 2004 IEEE Congress on Evolutionary Computation (CEC 2004), pp.
1382-1389; summarised in B. Y. Qu, P. N. Suganthan, J. J. Liang, IEEE TEVC 16(5), 2012,
section II-B. It is the "CDE" baseline entry of the CEC 2013 niching competition. The
equations carry our labels (CD1)-(CD3) (docs/algorithms/crowding_de.md states every choice).

One iteration (one generation, ``n`` evaluations):

1. (CD1) DE/rand/1 mutant ``v_i = x_r1 + F (x_r2 - x_r3)``, with ``r1, r2, r3`` distinct,
   other than ``i``, drawn uniformly from the *whole* population
   (:func:`population_donors`) -- the one difference from NCDE
   (:mod:`rlns.algorithms.cde`), which draws them from the ``m`` nearest;
2. (CD2) binomial crossover into the trial ``u_i`` (:func:`rlns.algorithms.cde.binomial_crossover`);
3. (CD3) crowding with crowding factor CF = n: the trial competes with the individual of
   the whole population nearest to it and replaces it if strictly fitter
   (:func:`rlns.algorithms.cde.crowding_replace`, the same rounds that stand in for the
   one-trial-at-a-time loop).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from rlns.algorithms.base import Algorithm, State, Task, clip_to_bounds
from rlns.algorithms.cde import DONORS, binomial_crossover, crowding_replace, mutate
from rlns.params import in_range, param

OWN_POPULATION = 100  # budget.population=null on an evaluation budget (docs/league_settings.md)


@dataclasses.dataclass
class CrowdingDEParams:
    scale_factor: float = param(0.5, in_range(0.0, 2.0, lo_open=True), "F of DE/rand/1 (CD1); Thomsen 2004: 0.5")
    crossover_rate: float = param(0.9, in_range(0.0, 1.0), "CR of binomial crossover (CD2); Thomsen 2004: 0.9")
    crowding_rounds: int = param(
        10,
        in_range(1),
        "rounds of the crowding replacement (CD3) per generation (1 = generational crowding); more "
        "rounds approach the sequential loop of the paper (docs/algorithms/crowding_de.md)",
    )


class CrowdingDE(Algorithm):
    name = "crowding_de"
    Params = CrowdingDEParams

    def min_population(self) -> int:
        return DONORS + 1

    def own_population(self, max_evaluations: int) -> int:
        """A fixed population on every budget (docs/league_settings.md: the CEC 2013 CDE
        baseline's profile is reproduced by a fixed n = 100, not by the suite rule's n = 1000)."""
        return OWN_POPULATION

    def init(self, task: Task) -> State:
        X = task.problem.sample_uniform(task.population, task.rng)
        return State(X=X, f=task.evaluate(X))

    def step(self, task: Task, state: State) -> State:
        X, f = state.X, state.f
        donors = population_donors(len(X), task.rng)
        U = binomial_crossover(X, mutate(X, donors, self.params.scale_factor), self.params.crossover_rate, task.rng)
        U = clip_to_bounds(U, task.problem)
        X, f = crowding_replace(None, X, f, U, task.evaluate(U), self.params.crowding_rounds)
        return State(X=X, f=f, iteration=state.iteration)


def population_donors(n: int, rng: np.random.Generator) -> np.ndarray:
    """(CD1) (n, 3) donors per target: distinct, other than the target, uniform over the
    population. Donor ``j`` is drawn from the ``n - 1 - j`` indices left and shifted past
    the excluded ones (the target and the earlier donors), in increasing order."""
    excluded = np.arange(n)[:, None]
    for j in range(DONORS):
        r = rng.integers(n - 1 - j, size=n)
        for column in np.sort(excluded, axis=1).T:  # shift past each excluded index, smallest first
            r += r >= column
        excluded = np.column_stack([excluded, r])
    return excluded[:, 1:]
