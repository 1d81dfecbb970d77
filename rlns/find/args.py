"""The arguments of :func:`rlns.find_optima` read the way a ``scipy.optimize`` user writes
them: ``seed`` (or ``rng``) as an int, ``numpy.random.Generator`` or ``RandomState``; an
integral float budget (``1e4``); ``algorithm`` as a name, an :class:`Algorithm` class or
instance; an unknown keyword, scipy's own names (``maxiter``, ``popsize``, ...) among
them, refused as a ``TypeError`` (:class:`ArgumentError`) naming the closest allowed one
or the rlns argument that plays its part. Every refusal is a
:class:`~rlns.errors.ConfigError` naming the argument.
"""

from __future__ import annotations

from typing import Any

import numpy as np

import dataclasses

from rlns import catalogue
from rlns.algorithms.base import Algorithm
from rlns.errors import ConfigError
from rlns.params import did_you_mean

# scipy.optimize arguments find_optima has no use for, and the argument that does their job
SCIPY_NAMES = {
    "maxiter": "max_evaluations (the budget counts evaluations of fun, every point, polishing included)",
    "maxfun": "max_evaluations (the budget counts evaluations of fun, every point, polishing included)",
    "maxfev": "max_evaluations (the budget counts evaluations of fun, every point, polishing included)",
    "popsize": "population (individuals, not a multiple of the dimension)",
    "tol": "accuracy (a share of the spread of fun's values) or atol (absolute)",
}


class ArgumentError(ConfigError, TypeError):
    """An argument :func:`rlns.find_optima` does not take: a ``TypeError``, as Python raises
    for any function called with an unknown keyword, and a ``ConfigError`` naming it."""


def check_keywords(params: dict[str, Any], algorithm: Any, default: str, own: list[str]) -> None:
    """Every keyword beyond find_optima's ``own`` ones must be a parameter of the algorithm
    (a name of ``conf/algorithm/`` or an Algorithm subclass; an instance takes none); else
    :class:`ArgumentError` with the closest allowed keyword."""
    if not params:
        return
    allowed = _parameters(default if algorithm is None else algorithm)
    for name in params:
        if name in SCIPY_NAMES:
            raise ArgumentError(name, f"not an argument of find_optima; use {SCIPY_NAMES[name]}")
        if allowed is not None and name not in allowed:
            label = algorithm if isinstance(algorithm, str) else getattr(algorithm, "name", default)
            raise ArgumentError(name, f"find_optima() got an unexpected keyword argument {name!r}"
                                      f"{did_you_mean(name, [*own, *allowed])}; its own: {', '.join(own)}; "
                                      f"{label}'s parameters: {', '.join(allowed) or 'none'}")


def _parameters(algorithm: Any) -> list[str] | None:
    """The parameter names of the algorithm, or None when ``algorithm_of`` judges (an
    unknown name, an instance, anything else)."""
    if isinstance(algorithm, str):
        try:
            return [k for k in catalogue.resolve(catalogue.entry("algorithm", algorithm), "algorithm") if k != "_target_"]
        except ConfigError:
            return None
    if isinstance(algorithm, type) and issubclass(algorithm, Algorithm) and dataclasses.is_dataclass(algorithm.Params):
        return [f.name for f in dataclasses.fields(algorithm.Params)]
    return None


def seed_of(seed: Any, rng: Any) -> int:
    """The int seed of the run from ``seed`` or ``rng`` (scipy >= 1.15): None (fresh
    entropy), an int >= 0, a ``numpy.random.Generator`` / ``RandomState`` /
    ``SeedSequence`` (one int is drawn from it, so ``res.seed`` replays the run)."""
    if rng is not None and seed is not None:
        raise ConfigError("rng", "give seed or rng, not both")
    field, value = ("rng", rng) if rng is not None else ("seed", seed)
    if value is None:
        return int(np.random.SeedSequence().generate_state(1)[0])
    if isinstance(value, np.random.Generator):
        return int(value.integers(2**63))
    if isinstance(value, np.random.RandomState):
        return int(value.randint(2**62, dtype=np.int64))
    if isinstance(value, np.random.SeedSequence):
        return int(value.generate_state(1)[0])
    if not isinstance(value, bool) and isinstance(value, (int, np.integer)) and value >= 0:
        return int(value)
    raise ConfigError(field, f"must be None, an int >= 0, a numpy.random.Generator or RandomState (got {value!r})")


def budget_of(max_evaluations: Any, default: int) -> int:
    """``max_evaluations`` as an int: an int, or a float with an integral value (``1e4``)."""
    value = default if max_evaluations is None else max_evaluations
    if isinstance(value, (float, np.floating)) and np.isfinite(value) and float(value).is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ConfigError("max_evaluations", f"must be a positive integer (got {max_evaluations!r})")
    return int(value)


def algorithm_of(algorithm: Any, default: str, params: dict[str, Any]) -> Algorithm:
    """The algorithm: a name of ``conf/algorithm/`` (with ``params``), an Algorithm
    subclass (built with ``params``) or an instance (used as it is: no ``params``)."""
    if algorithm is None or isinstance(algorithm, str):
        return catalogue.get_algorithm(default if algorithm is None else algorithm, **params)
    if isinstance(algorithm, type) and issubclass(algorithm, Algorithm):
        return algorithm(**params)
    if isinstance(algorithm, Algorithm):
        if params:
            raise ConfigError(f"algorithm.{next(iter(params))}", "an Algorithm instance takes no parameters here: build it with them")
        return algorithm
    raise ConfigError("algorithm", f"must be a name (rlns-run --help), an Algorithm subclass or instance (got {algorithm!r})")


def plural(count: int, word: str, words: str | None = None) -> str:
    """``1 global minimum``, ``4 global minima``."""
    return f"{count} {word if count == 1 else (words or word + 's')}"
