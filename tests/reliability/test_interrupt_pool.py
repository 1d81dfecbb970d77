"""A Ctrl-C in the local pool leaves no pool thread behind (rlns.run.executors.run_tasks): the
manager thread of ``concurrent.futures`` must have ended before the runner exits, else
Python 3.11's exit hook races it and prints ``OSError: [Errno 9] Bad file descriptor``
after the interrupted message (seen in CI, 1 Ctrl-C in 20 under load)."""

from __future__ import annotations

import threading

import pytest

from rlns.run import executors


def _interrupt(summary):
    raise KeyboardInterrupt


def test_a_ctrl_c_in_the_pool_ends_its_manager_thread_before_returning():
    tasks = [(0, seed, 0) for seed in range(4)]  # max(cell, seed, path): a picklable builtin as the work
    with pytest.raises(KeyboardInterrupt):
        executors.run_tasks(max, tasks, 2, _interrupt)
    left = [t for t in threading.enumerate() if type(t).__name__ == "_ExecutorManagerThread" and t.is_alive()]
    assert not left and not executors._POOL
