"""The local executor's process pool is shared by the cells of one process (a multirun's
jobs), and replaced when what its workers read at start-up changed."""

from __future__ import annotations

import os

from rlns.run import executors


def _pid(cell, seed, path):
    return {"seed": seed, "pid": os.getpid()}


def _pids(jobs=4, workers=2):
    out = []
    executors.run_local(_pid, None, [(seed, "") for seed in range(jobs)], workers, out.append)
    assert sorted(r["seed"] for r in out) == list(range(jobs))
    return {r["pid"] for r in out}


def test_consecutive_cells_reuse_the_workers(monkeypatch):
    first = _pids()
    assert os.getpid() not in first
    pool = executors._POOL["pool"]
    second = _pids()
    # the second cell ran in the same pool, on its (at most 2) workers; the pool starts its
    # workers on demand, so under load one worker may have run every job of the first cell
    assert executors._POOL["pool"] is pool and first | second <= set(pool._processes) and len(pool._processes) <= 2
    monkeypatch.setenv("RLNS_TEST_POOL_KEY", "changed")  # workers read the environment once
    assert not (_pids() & first)
    executors._close_pool()
