"""Stopping a command: SIGTERM and SIGHUP as Ctrl-C, and workers that end with their parent.

Schedulers, ``timeout``, systemd and container runtimes stop a process with SIGTERM; a
closed terminal sends SIGHUP. Within :func:`stopping_on_signals` (the commands that run
work: rlns-run, rlns-league, rlns-ik) either raises :class:`Interrupted`, a
``KeyboardInterrupt``, in the main thread, so the one path of a Ctrl-C stops the runs:
the executors (:mod:`rlns.run.executors`) stop their workers, the finished runs are in their
files (a file appears only complete), the command prints one line saying how to resume
and exits with :func:`exit_status`, 128 + the signal's number, as a shell reports it. A
second signal while the first is being handled is ignored: the stop under way completes.

A pool worker ignores those signals (its parent stops it) and watches its parent
(:func:`watch_parent`): when the parent disappears (``kill -9``), the worker is
reparented and ends itself within :data:`PARENT_POLL_S` seconds, never running on.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
import time

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
PARENT_POLL_S = 1.0  # an orphaned worker ends within about this (issue 40: <= 10 s)
EXIT_ORPHANED = 128 + signal.SIGHUP  # a worker that lost its parent ends as if hung up


_RECEIVED: list[int] = []  # the stop signal of the last stopping_on_signals block, once received


class Interrupted(KeyboardInterrupt):
    """A stop signal (SIGINT, SIGTERM, SIGHUP) received by a command that runs work."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)


def signal_of(err: BaseException) -> int:
    """The signal behind a ``KeyboardInterrupt``: its own, or the one received (a library
    such as Ray may re-raise a plain ``KeyboardInterrupt`` in its place), else SIGINT."""
    return getattr(err, "signum", None) or (_RECEIVED[0] if _RECEIVED else int(signal.SIGINT))


def interrupted(err: BaseException) -> str:
    """The first word of a command's last line: ``interrupted`` (Ctrl-C), or
    ``interrupted (SIGTERM)`` naming any other stop signal."""
    signum = signal_of(err)
    return "interrupted" if signum == signal.SIGINT else f"interrupted ({signal.Signals(signum).name})"


def exit_status(err: BaseException) -> int:
    """128 + the signal that stopped the command (a plain Ctrl-C: SIGINT, 130)."""
    return 128 + signal_of(err)


@contextlib.contextmanager
def stopping_on_signals():
    """Within: SIGTERM and SIGHUP (and SIGINT, unless it is ignored, as in a background
    job) raise :class:`Interrupted` once; later ones are ignored, also after the block
    (the command is then ending: a second signal during its exit must not kill it).
    Outside the main thread (nothing can be installed there) the block runs as it is."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _RECEIVED.clear()

    def handler(signum, frame):
        if not _RECEIVED:
            _RECEIVED.append(signum)
            raise Interrupted(signum)

    taken = [s for s in STOP_SIGNALS if signal.getsignal(s) is not signal.SIG_IGN]
    previous = {s: signal.signal(s, handler) for s in taken}
    try:
        yield
    finally:
        for s, old in previous.items():  # stopped by a signal, the command is ending: later ones are
            signal.signal(s, signal.SIG_IGN if _RECEIVED else old)  # ignored (a Python handler would be
            # reset to the default at the interpreter's exit, and a late second signal would kill it)


@contextlib.contextmanager
def handlers_kept():
    """Within: a library may install handlers (``ray.init`` makes SIGTERM exit at once);
    those of the stop signals are put back as they were when the block ends."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    kept = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    try:
        yield
    finally:
        for s, old in kept.items():
            if old is not None:
                signal.signal(s, old)


def ignore_stop_signals() -> None:
    """A worker's disposition: its parent alone handles the stop signals (and kills it)."""
    for s in STOP_SIGNALS:
        signal.signal(s, signal.SIG_IGN)


def watch_parent(parent: int, period: float = PARENT_POLL_S) -> None:
    """End this process (at once, as a kill would) once its parent, pid ``parent`` (given
    by the parent: it may be gone before this runs), is gone: a daemon thread compares
    ``os.getppid()`` with it every ``period`` seconds."""

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(period)
        os._exit(EXIT_ORPHANED)

    threading.Thread(target=watch, name="rlns-parent-watch", daemon=True).start()


def pool_worker_init(parent: int) -> None:
    """The initializer of a local pool's worker processes (:mod:`rlns.run.executors`), with
    the pid of the process that starts the pool."""
    ignore_stop_signals()
    watch_parent(parent)
