"""Compile before the clock: the numba kernels a run will call, compiled (or loaded from
numba's cache) before :func:`rlns.run.experiment.execute_run` starts timing, so a row's
``runtime_s`` measures the run, not the compiler (issue 21: a cold cache wrote 18.6 s
for a 1.6 s run).

The kernels of :mod:`rlns.algorithms.kernel_path` (HillVallEA's, and crowding's nearest
individual for CDE and CrowdingDE) are compiled when the algorithm's class is built on
their users (its module, or a module it imported, imported ``kernel_path``, its ``kernels``
or its ``neighbour_kernels``), and from then on the process takes them instead of the numpy
formulation (same numbers; a process that never warms up, such as a ``find_optima`` call,
never compiles). The signatures are the ones the call sites pass (each kernel module's
``compile_all``); tests/test_warmup.py runs a cold cache with compiling switched off after
the warm-up, so a signature that drifts fails there.
"""

from __future__ import annotations

import sys
import types

KERNELS = "rlns.algorithms.kernel_path"


def uses_kernels(algorithm) -> bool:
    """Whether ``algorithm``'s class (or a base) lives in a module that imported the
    kernels, directly or through a module it imported, or imported a function from
    (HillVallEA: amalgam, hillvalley; CrowdingDE: cde's ``crowding_replace``)."""
    path = sys.modules.get(KERNELS)
    if path is None:
        return False
    users = (path, path.kernels, path.neighbour_kernels)
    for cls in type(algorithm).__mro__:
        module = sys.modules.get(cls.__module__)
        if module is None:
            continue
        near = [module] + [v for v in vars(module).values() if isinstance(v, types.ModuleType)]
        near += [sys.modules[v.__module__] for v in vars(module).values() if isinstance(v, types.FunctionType) and v.__module__ in sys.modules]
        if any(m is path or any(any(v is u for u in users) for v in vars(m).values()) for m in near):
            return True
    return False


def warm_up(algorithm) -> None:
    """Compile every kernel ``algorithm`` can call (no-op for the others)."""
    if uses_kernels(algorithm):
        sys.modules[KERNELS].use_compiled()
