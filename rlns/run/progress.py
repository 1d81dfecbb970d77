"""Progress within runs: the evaluations made so far, summed over the workers (issue 40).

Every evaluation of a run's objective (:class:`rlns.objective.Objective`) adds to this
process's counter (:func:`add`, which :func:`attach` hands to the objective). The runner and the workers
of its pool share one counter (:func:`counter`: a ``multiprocessing`` integer given to each
worker at its start, rlns.run.executors), so the runner reads the evaluations of the runs
still going. :class:`Watch` polls it every :data:`REFRESH` seconds: on a terminal it moves
the bar (the cell's pending runs x its evaluation budget, with rich's estimate of the time
left); without a terminal, or with ``runner.progress=false``, it prints a line every
:data:`LOG_EVERY` seconds. A run that ends short of its budget counts in full as it ends.
On Ray (tasks on other machines, nothing counted here) the bar counts runs, as before: with the
shared counter made in a Ray driver, tests/scale/test_ray.py saw SIGTERM kill the driver
(status -15) and a killed driver's tasks run on; the cause was not found.
"""

from __future__ import annotations

import threading
import time
from multiprocessing import get_context

from rlns import objective

REFRESH = 0.5  # seconds between two reads of the counter (the bar moves at least once a second)
LOG_EVERY = 30.0  # seconds between two log lines without a terminal or with runner.progress=false

_counter = None  # this process's shared counter (attach)
_shared = None  # the runner's one counter, shared with every pool it starts


def counter():
    """The runner's shared evaluation counter (made once per process, attached here too)."""
    global _shared
    if _shared is None:
        _shared = get_context("spawn").Value("q", 0)
        attach(_shared)
    return _shared


def attach(shared) -> None:
    """Count this process's evaluations into ``shared`` (a pool worker, at its start)."""
    global _counter
    _counter = shared
    objective.watch_evaluations(add)


def add(n: int) -> None:
    shared = _counter
    if shared is not None:
        with shared.get_lock():
            shared.value += n


class Watch:
    """Shows a cell's evaluations while its runs go: ``runs`` pending runs of ``per_run``
    evaluations each (the bar's total), on ``progress``'s task ``task`` (a rich Progress)
    or, when ``log`` is set, as a line every LOG_EVERY s on ``console``."""

    def __init__(self, progress, task, runs: int, per_run: int, label: str, console, log: bool):
        self.progress, self.task, self.per_run, self.label, self.console, self.log = progress, task, per_run, label, console, log
        self.total, self.runs, self.finished = runs * per_run, runs, 0
        self.start_value, self.credit, self.started = counter().value, 0, time.monotonic()
        self._first: tuple[float, int] | None = None  # (time, evaluations) when the first were seen
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="rlns-progress", daemon=True)

    def __enter__(self) -> Watch:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()

    def done(self, out: dict) -> None:
        """A run ended: its evaluations short of the budget count too."""
        self.finished += 1
        self.credit += self.per_run - int(out["evaluations"])

    def made(self) -> int:
        return max(0, min(self.total, counter().value - self.start_value + self.credit))

    def line(self) -> str:
        """The log line; the time left from the rate since the first evaluation was seen
        (the workers' start-up and warm-up before it are not extrapolated)."""
        now, made = time.monotonic(), self.made()
        if made and self._first is None:
            self._first = (now, made)
        left = ""
        if self._first is not None and made > self._first[1]:
            rate = (made - self._first[1]) / (now - self._first[0])
            left = f", about {_clock((self.total - made) / rate)} left"
        elapsed = now - self.started
        return (f"{self.label}: {self.finished}/{self.runs} runs, {made / self.total:.0%} of {self.total:,} evaluations, "
                f"{_clock(elapsed)} elapsed{left}")  # fmt: skip

    def _loop(self) -> None:
        last_log = time.monotonic()
        while not self._stop.wait(REFRESH):
            if not self.log:
                self.progress.update(self.task, completed=self.made())
            elif time.monotonic() - last_log >= LOG_EVERY:
                last_log = time.monotonic()
                self.console.print(self.line(), markup=False, highlight=False, soft_wrap=True)


def _clock(seconds: float) -> str:
    s = int(seconds)
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"
