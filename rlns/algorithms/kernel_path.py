"""Which formulation of the hot loops a run takes: the compiled numba kernels (HillVallEA's,
:mod:`rlns.algorithms.hillvallea_kernels`; the nearest-neighbour searches of crowding and
CDE's neighbourhoods, :mod:`rlns.algorithms.neighbour_kernels`) once this process has compiled them or loaded
them from numba's cache (:func:`use_compiled`; :func:`rlns.warmup.warm_up` calls it, and
``rlns-run`` calls that before each run's clock), else the numpy formulation
(:mod:`rlns.algorithms.hillvallea_numpy`; scipy's k-d tree for crowding). Both give the same
numbers bit for bit (tests/test_hillvallea_kernels.py, tests/test_neighbour_kernels.py), so
the choice changes only the time: a process that never warms up never imports the kernels
nor compiles (issue 21: the first ``find_optima`` call in a fresh install spent 27 s CPU
compiling; the numpy path takes about as long as the compiled one on ``find_optima``'s
runs, docs/find_optima.md), while the CEC 2013 suites' cheap functions keep the compiled
speed.
"""

from __future__ import annotations

from types import ModuleType

from rlns.algorithms import hillvallea_numpy

_compiled: ModuleType | None = None
_neighbour: ModuleType | None = None


def kernels() -> ModuleType:
    """The module whose ``estimate_and_sample``, ``select_and_adapt``,
    ``farthest_points`` and ``nearest_samples`` a run calls now."""
    return hillvallea_numpy if _compiled is None else _compiled


def neighbour_kernels() -> ModuleType | None:
    """The compiled nearest-neighbour searches (CDE's and CrowdingDE's), or None on the
    numpy path (scipy's k-d tree)."""
    return _neighbour


def use_compiled() -> None:
    """Compile (or load from numba's cache) the kernels and take them from now on."""
    global _compiled, _neighbour
    from rlns.algorithms import neighbour_kernels, hillvallea_kernels

    hillvallea_kernels.compile_all()
    neighbour_kernels.compile_all()
    _compiled, _neighbour = hillvallea_kernels, neighbour_kernels


def use_numpy() -> None:
    """Take the numpy formulation from now on (tests compare the two paths)."""
    global _compiled, _neighbour
    _compiled = _neighbour = None
