"""rs_cmsa_esii's restart end (rlns/algorithms/rs_cmsa_esii.py ``_end_restart``, [RS22]):
the bookkeeping its mutation check (issue 41) found untested -- the restart count, the
initialisation radius's growth and cap, a one-iteration subpopulation, and the tolerance
boundaries of the archive."""

from __future__ import annotations

import numpy as np
import pytest

from rlns.algorithms import taboo
from rlns.algorithms.cmsa import Subpopulation
from rlns.algorithms.rs_cmsa_esii import R0_GROWTH, TOL_HIST_FUN, ESIIState, RSCMSAESII
from tests.test_rs_cmsa import Basins, task_for

PROBLEM = Basins([[-3.0, -3.0], [3.0, 3.0]])
TOL = RSCMSAESII().params.tolerance


def _end(best_f, iteration=50, archived_f=None, best=np.inf, radius_used=0.5):
    """The state after one restart end whose subpopulation ends at (3, 3) with ``best_f``,
    the archive holding (-3, -3) with ``archived_f`` (empty when None)."""
    state = ESIIState(X=np.empty((0, 2)), f=np.empty(0), radius=0.0, radius_used=radius_used, default_delta=0.7,
                      best=best, restarts=4)
    X = PROBLEM.centres[:1].copy() if archived_f is not None else np.empty((0, 2))
    f = np.array([archived_f]) if archived_f is not None else np.empty(0)
    state.archive = taboo.Archive(X, f, np.full(len(f), 1.5))
    state.sub = Subpopulation.start(np.array([3.0, 3.0]), 0.1, np.ones(2))
    state.sub.best_X, state.sub.best_f, state.sub.iteration = np.array([3.0, 3.0]), best_f, iteration
    RSCMSAESII()._end_restart(task_for(PROBLEM), state)
    return state


def test_a_restart_end_counts_one_restart_and_grows_the_radius_to_its_cap():
    state = _end(0.0)
    assert state.restarts == 5 and state.radius == pytest.approx(0.5 * R0_GROWTH, rel=1e-15)
    assert _end(0.0, radius_used=0.7).radius == pytest.approx(0.5 * np.sqrt(2), rel=1e-15)  # 0.728 > 0.707


def test_a_subpopulation_of_one_iteration_is_not_archived():
    assert len(_end(0.0, iteration=1).archive.f) == 0
    assert len(_end(0.0, iteration=2).archive.f) == 1


def test_a_minimum_exactly_tolerance_above_the_best_is_archived_and_one_that_far_below_dropped():
    # the subpopulation's best exactly TOL above the best of the earlier restarts: still global
    assert len(_end(1.0, best=1.0 - TOL).archive.f) == 1
    # an archived minimum exactly TOL above the best is no longer global (kept only when less)
    state = _end(5.0, archived_f=1.0, best=1.0 - TOL)
    assert len(state.archive.f) == 0
    assert len(_end(5.0, archived_f=1.0, best=np.nextafter(1.0 - TOL, 2.0)).archive.f) == 1


def _refound(archived_f):
    """The archive after a subpopulation ends at value 0 next to the one archived minimum,
    at (3, 3) with ``archived_f``: the same basin."""
    state = ESIIState(X=np.empty((0, 2)), f=np.empty(0), radius=0.0, radius_used=0.5, best=0.0)
    state.archive = taboo.Archive(np.array([[3.0, 3.0]]), np.array([archived_f]), np.array([1.5]))
    state.sub = Subpopulation.start(np.array([3.0, 3.0]), 0.1, np.ones(2))
    state.sub.best_X, state.sub.best_f, state.sub.iteration = np.array([3.0001, 3.0]), 0.0, 50
    RSCMSAESII()._end_restart(task_for(PROBLEM), state)
    assert len(state.archive.f) == 1  # refound, not a new basin
    return state.archive


def test_a_refound_minimum_replaces_the_archived_one_only_when_better_by_more_than_tol_hist_fun():
    for archived_f in (0.5 * TOL_HIST_FUN, TOL_HIST_FUN):
        arch = _refound(archived_f)
        assert arch.f[0] == archived_f and np.array_equal(arch.X[0], [3.0, 3.0])
    arch = _refound(3 * TOL_HIST_FUN)
    assert arch.f[0] == 0.0 and np.array_equal(arch.X[0], [3.0001, 3.0])
