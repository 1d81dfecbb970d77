"""Executors: where the runs of a cell are carried out.

:func:`execute` picks the executor of ``runner.backend``. Each executor takes the function
doing one run, ``work(cell, seed, path)``, the cell, the list of ``(seed, path)`` jobs still
to do and a callback called with each run's summary as it completes. The work is
:func:`rlns.run.experiment.execute_run` (passed in by :func:`rlns.run.experiment.run_cell`, so this
module imports nothing of it), which writes its own file (atomically, exclusively), so
every executor gives the same files, seed for seed.

- ``local``: in-process when ``workers == 1``, else a spawn-context process pool whose
  workers ignore the stop signals and end by themselves if their parent disappears
  (:mod:`rlns.run.interrupts`): on Ctrl-C, SIGTERM or SIGHUP the runner alone stops, killing
  the workers (their unfinished runs write nothing: a file appears only complete), and
  says what was saved.
  The pool outlives one cell: the next cell of a multirun (Hydra runs them one after the
  other in this process) reuses its workers, their imports and their built problems,
  as long as the pool size, environment, working directory and ``sys.path`` are the same;
- ``ray``: one Ray task per run on the cluster at ``address`` (``pip install .[ray]``);
  a task whose worker dies is retried (``max_retries``); a retry that finds its file
  already written by the dead attempt writes nothing, so nothing is duplicated. A stop
  signal cancels the tasks still going (``ray.cancel(force=True)``); a driver killed
  outright leaves them to Ray, which ends the tasks of a dead driver's job.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from typing import Any

from rlns.run import progress
from rlns.run import interrupts

Done = Callable[[dict[str, Any]], None]
Work = Callable[[Any, int, str], dict[str, Any]]  # (cell, seed, path) -> summary; module-level, picklable


def execute(work: Work, cell, jobs: list[tuple[int, str]], runner, on_done: Done) -> None:
    """Carry out ``jobs`` on the backend ``runner.backend`` (a validated rlns.config.validation.Runner)."""
    if runner.backend == "ray":
        run_ray(work, cell, jobs, runner.address, runner.max_retries, on_done)
    else:
        run_local(work, cell, jobs, runner.workers, on_done)


def run_local(work: Work, cell, jobs: list[tuple[int, str]], workers: int, on_done: Done) -> None:
    if workers == 1 or len(jobs) <= 1:
        for seed, path in jobs:
            on_done(work(cell, seed, path))
        return
    run_tasks(work, ((cell, seed, path) for seed, path in jobs), min(workers, len(jobs)), on_done)


def run_tasks(work: Work, tasks: Iterable[tuple[Any, int, str]], workers: int, on_done: Done) -> None:
    """Carry out ``(cell, seed, path)`` tasks of any cells on the shared pool of ``workers``
    processes, each submitted as soon as ``tasks`` yields it (a lazy planner keeps the
    pool busy while it plans the next cell); ``on_done`` as the runs complete."""
    pool = _shared_pool(workers)
    try:
        futures = set()
        for cell, seed, path in tasks:
            futures.add(pool.submit(work, cell, seed, path))
            finished = {fut for fut in futures if fut.done()}
            for fut in finished:
                on_done(fut.result())
            futures -= finished
        for fut in as_completed(futures):
            on_done(fut.result())
    except KeyboardInterrupt:  # Ctrl-C, SIGTERM, SIGHUP (rlns.run.interrupts): stop the runs still going
        processes = list((getattr(pool, "_processes", None) or {}).values())  # no public way to stop them
        manager = getattr(pool, "_executor_manager_thread", None)  # shutdown() forgets it
        _close_pool(cancel=True)
        for proc in processes:
            proc.kill()  # they ignore SIGTERM
        for proc in processes:
            proc.join()
        _join_manager(manager)
        raise
    except BaseException:  # a failed run: no worker of unknown state is reused
        _close_pool(cancel=True)
        raise


_POOL: dict = {}  # the one live pool: {"key": (size, environment, cwd, sys.path), "pool": executor}


def _shared_pool(size: int) -> ProcessPoolExecutor:
    """The live pool of ``size`` workers started in this environment, else a new one (the
    previous pool shut down): spawned workers read the environment and paths only once."""
    key = (size, tuple(sorted(os.environ.items())), os.getcwd(), tuple(sys.path))
    if _POOL.get("key") != key:
        _close_pool()
        pool = ProcessPoolExecutor(max_workers=size, mp_context=get_context("spawn"), initializer=_worker_init, initargs=(os.getpid(), progress.counter()))
        _POOL.update(key=key, pool=pool)
    return _POOL["pool"]


def _worker_init(parent: int, evaluations) -> None:
    """A pool worker's start: the stop signals left to the runner, an end of its own if the
    runner disappears (rlns.run.interrupts), its evaluations counted into the runner's bar
    (rlns.run.progress)."""
    interrupts.pool_worker_init(parent)
    progress.attach(evaluations)


def _close_pool(cancel: bool = False) -> None:
    pool = _POOL.pop("pool", None)
    _POOL.pop("key", None)
    if pool is not None:
        pool.shutdown(wait=not cancel, cancel_futures=cancel)


def _join_manager(thread, timeout: float = 10.0) -> None:
    """Wait for the pool's manager thread (taken before ``shutdown``, which drops it) to
    finish once its workers are gone: it closes its wake-up pipe as it ends, and a thread
    still ending at interpreter exit races ``concurrent.futures``' exit hook, which then
    writes to that pipe as it closes (Python 3.11: ``OSError: [Errno 9] Bad file descriptor``
    after the interrupted message, 1 Ctrl-C in 20 under load, tests/reliability/test_messages.py)."""
    if thread is not None:
        thread.join(timeout)


def run_ray(work: Work, cell, jobs: list[tuple[int, str]], address: str | None, max_retries: int, on_done: Done) -> None:
    try:
        import ray
    except ImportError:  # pragma: no cover - depends on the installed extras
        raise RuntimeError("runner=ray needs Ray: pip install -e '.[ray]'") from None

    if not ray.is_initialized():
        with interrupts.handlers_kept():  # ray.init makes SIGTERM exit at once (sys.exit), cancelling nothing
            ray.init(address=address, log_to_driver=False, include_dashboard=False)
    remote = ray.remote(num_cpus=1, max_retries=max_retries, retry_exceptions=False)(work)
    pending = [remote.remote(cell, seed, path) for seed, path in jobs]
    try:
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            for ref in ready:
                on_done(ray.get(ref))
    except KeyboardInterrupt:  # Ctrl-C, SIGTERM, SIGHUP: cancel (kill) the tasks still going
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
