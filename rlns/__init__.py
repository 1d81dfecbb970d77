"""rlns: multimodal (niching) optimisation around the RLNS operator of Hong, Shen and Pan.

``rlns.find_optima(fun, bounds)`` finds every distinct minimum of your own function
(:mod:`rlns.find.optima`); ``rlns.solve_ik(robot, T)`` every inverse kinematics solution of an arm
(:mod:`rlns.ik`); ``rlns-run`` runs experiments; ``rlns.load_results`` reads them (README).
"""

from __future__ import annotations

from rlns.version import __version__ as __version__  # re-exported: rlns.__version__

_LAZY = {"find_optima": "rlns.find.optima", "OptimaResult": "rlns.find.optima", "solve_ik": "rlns.ik", "IKResult": "rlns.ik", "self_motion": "rlns.ik"}


def __getattr__(name: str):
    # lazy: ``import rlns`` stays light (no numpy/scipy) for the command-line tools
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'rlns' has no attribute {name!r}")


def load_results(path, columns: list[str] | None = None):
    """Every run row under ``path`` (an experiment folder, or a results folder holding
    several) as a pandas DataFrame, one row per run: ``rlns.load_results("results/default")``.

    ``columns=None`` reads every column (a problem's own, e.g. the IK counts, included).
    Files of any rlns version are read alike; an invalid file (truncated, foreign) raises
    :class:`rlns.run.results.ResultFileError` naming every such file. See docs/results.md.
    """
    from pathlib import Path

    from rlns.run.results import ResultFileError, read_results

    table, bad = read_results(Path(path), columns)
    if bad:
        raise ResultFileError(bad[0].path, f"{len(bad)} invalid result file(s):\n  " + "\n  ".join(map(str, bad)))
    return table.to_pandas()
