"""``workers=`` and ``args=`` of :func:`rlns.find_optima`, as
``scipy.optimize.differential_evolution`` reads them.

``workers``: 1 (default) calls ``fun`` point by point in this process; an int ``n > 1``
evaluates each batch of points (a generation, a gradient's stencil) on ``n`` processes
(``-1``: one per core) with a :class:`concurrent.futures.ProcessPoolExecutor`, so ``fun``
and its ``args`` must pickle (a module-level function, not a lambda); a map-like callable
(``multiprocessing.Pool.map``, ``concurrent.futures.Executor.map``...) is used as it is.
The values come back in the order of the points, so the answer (``x``, ``fun``, ``nfev``)
is the one ``workers=1`` gives. ``vectorized=True`` already hands every batch to ``fun``
in one call, so it takes ``workers=1`` only.

``args``: a tuple of extra positional arguments, ``fun(x, *args)``.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from typing import Any

from rlns.errors import ConfigError


class WithArgs:
    """``fun(x, *args)`` as a function of ``x`` alone; picklable when ``fun`` and ``args`` are."""

    def __init__(self, fun: Callable, args: tuple):
        self.fun, self.args = fun, args
        self.__name__ = getattr(fun, "__name__", "function")

    def __call__(self, x):
        return self.fun(x, *self.args)


def with_args(fun: Callable, args: Any) -> Callable:
    """``fun`` itself when ``args`` is empty, else :class:`WithArgs`; ``args`` must be a tuple."""
    if not isinstance(args, tuple):
        raise ConfigError("args", f"must be a tuple of extra arguments of fun, as in scipy.optimize (got {args!r})")
    return WithArgs(fun, args) if args else fun


def check_workers(workers: Any, vectorized: bool) -> None:
    """Refuse, before any evaluation, what :func:`mapper` could not use."""
    if callable(workers):
        if vectorized:
            raise ConfigError("workers", "vectorized=True evaluates each batch in one call of fun; give workers=1")
        return
    if isinstance(workers, bool) or not isinstance(workers, int) or not (workers >= 1 or workers == -1):
        raise ConfigError("workers", f"must be an int >= 1, -1 (one process per core) or a map-like callable (got {workers!r})")
    if vectorized and workers != 1:
        raise ConfigError("workers", "vectorized=True evaluates each batch in one call of fun; give workers=1")


@contextlib.contextmanager
def mapper(workers: Any) -> Iterator[Callable | None]:
    """The map-like callable ``workers`` gives (None: in this process, point by point);
    a pool this opens is shut down on the way out, also after an error."""
    if callable(workers):
        yield workers
        return
    count = (os.cpu_count() or 1) if workers == -1 else workers
    if count == 1:
        yield None
        return
    with ProcessPoolExecutor(max_workers=count) as pool:
        def pooled(fun, points):
            points = list(points)
            return pool.map(fun, points, chunksize=max(1, -(-len(points) // count)))
        yield pooled
