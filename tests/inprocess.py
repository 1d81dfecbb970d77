"""Call a command-line tool's ``main()`` in this process, as its installed script does
(``sys.exit(main())`` with ``sys.argv`` set), and return what a
``subprocess.run(..., capture_output=True, text=True)`` of it would: the exit status, the
standard output and the standard error. A fresh interpreter costs 2-3 s per call (numpy,
Hydra, the algorithm's modules); in-process, the tests whose subject is not the process
itself (its messages, its exit status, the files it writes) pay that once per test
worker. Signals, the portable restart, missing extras, the wheel and the entry points keep
real processes.

Everything the call changes in the process is put back: ``sys.argv``, the environment,
the working folder, Hydra's global state, the kernel path a run warmed up
(:mod:`rlns.algorithms.kernel_path`) and the problems its runs built (``rlns.run.experiment``
keeps them per config, and a problem reads its data folder from the environment when it is
built). The worker pool of ``runner.workers > 1`` stays, as between the cells of a multirun:
it is made anew when the environment, the working folder or ``sys.path`` differ
(:mod:`rlns.run.executors`).
"""

from __future__ import annotations

import contextlib
import importlib
import io
import os
import subprocess
import sys
import traceback
from pathlib import Path

PROGRAMS = {
    "rlns.cli.run": "rlns-run",
    "rlns.cli.analyze": "rlns-analyze",
    "rlns.league.table": "rlns-league",
    "rlns.cli.ik": "rlns-ik",
    "rlns.cli.data": "rlns-data",
}


def _status(code) -> tuple[int, str]:
    """The exit status of ``sys.exit(code)`` and what the interpreter prints for it."""
    if code is None:
        return 0, ""
    if isinstance(code, int):
        return code, ""
    return 1, f"{code}\n"


@contextlib.contextmanager
def _restored(env: dict | None, cwd):
    from hydra.core.global_hydra import GlobalHydra

    from rlns.algorithms import kernel_path

    argv, environ, folder = sys.argv[:], os.environ.copy(), os.getcwd()
    kernels = (kernel_path._compiled, kernel_path._neighbour)
    try:
        if env is not None:
            os.environ.clear()
            os.environ.update(env)
        if cwd is not None:
            os.chdir(cwd)
        yield
    finally:
        sys.argv[:] = argv
        os.environ.clear()
        os.environ.update(environ)
        os.chdir(folder)
        kernel_path._compiled, kernel_path._neighbour = kernels
        if "rlns.run.experiment" in sys.modules:
            sys.modules["rlns.run.experiment"]._build.cache_clear()
        GlobalHydra.instance().clear()


def call(module: str, args, *, env: dict | None = None, cwd: str | Path | None = None) -> subprocess.CompletedProcess:
    """``python -m module *args`` in this process: a CompletedProcess with ``returncode``,
    ``stdout`` and ``stderr`` (text); an uncaught exception is printed as a traceback with
    status 1, as the interpreter would."""
    args = [str(a) for a in args]
    out, err = io.StringIO(), io.StringIO()
    with _restored(env, cwd):
        sys.argv[:] = [PROGRAMS.get(module, module), *args]
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code, text = _status(importlib.import_module(module).main())
            except SystemExit as exc:
                code, text = _status(exc.code)
            except Exception:
                code, text = 1, traceback.format_exc()
            err.write(text)
    return subprocess.CompletedProcess([sys.executable, "-m", module, *args], code, out.getvalue(), err.getvalue())
