"""A user's own objective as a :class:`~rlns.problems.base.Problem`: ``fun`` plus box bounds.

- :class:`FunctionProblem` wraps a Python callable: *scalar* (``fun(x) -> float`` for one
  point ``x`` of shape ``(d,)``, called once per point, or through ``map(fun, points)``:
  parallel workers, :mod:`rlns.find.workers`) or *vectorised*
  (``fun(X) -> (n,)`` for ``X`` of shape ``(n, d)``). Every value is checked: a ``fun``
  that raises, returns the wrong shape or something that is not a number stops with a
  :class:`~rlns.errors.ConfigError` naming the argument and the point. NaN and +-inf are
  allowed: the counting objective (:mod:`rlns.objective`) turns them into +inf and counts
  them.
- :func:`parse_bounds` reads ``[(low, high), ...]`` or a ``scipy.optimize.Bounds``.
- :func:`make` is the factory of ``conf/problem/function.yaml`` (``rlns-run
  problem=function problem.target=package.module:attribute problem.bounds=[[-5,5],[-5,5]]``):
  the target is imported by module name, or from a file (``path/to/file.py:attribute``)
  that need not be on ``sys.path``; ``instance`` records the target and the sha256 of the
  source file, which is also the problem's identity in a result cell's hash.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import inspect
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from rlns.errors import ConfigError
from rlns.problems.base import Problem


def parse_bounds(bounds: Any, field: str = "bounds") -> tuple[np.ndarray, np.ndarray]:
    """``(lower, upper)`` arrays from a list of (low, high) pairs or a ``scipy.optimize.Bounds``;
    every pair finite with low < high, else ConfigError naming ``field``."""
    if hasattr(bounds, "lb") and hasattr(bounds, "ub"):
        lower, upper = np.atleast_1d(np.asarray(bounds.lb, dtype=float)), np.atleast_1d(np.asarray(bounds.ub, dtype=float))
        if lower.shape != upper.shape or lower.ndim != 1:
            raise ConfigError(field, f"Bounds.lb and Bounds.ub must be 1-D of one length (got {lower.shape} and {upper.shape})")
        if lower.size == 1 and np.ndim(bounds.lb) == 0:
            raise ConfigError(field, "a scipy.optimize.Bounds with scalar lb and ub gives no dimension; pass arrays")
        pairs = np.stack([lower, upper], axis=1)
    else:
        try:
            pairs = np.asarray(bounds, dtype=float)
        except (TypeError, ValueError):
            pairs = None
        if pairs is None or pairs.ndim != 2 or pairs.shape[1] != 2 or len(pairs) == 0:
            raise ConfigError(field, f"expected a list of (low, high) pairs, one per coordinate (got {bounds!r})")
    for i, (low, high) in enumerate(pairs):
        if not (np.isfinite(low) and np.isfinite(high)):
            raise ConfigError(f"{field}[{i}]", f"bounds must be finite (got ({low}, {high}))")
        if not low < high:
            raise ConfigError(f"{field}[{i}]", f"low must be below high (got ({low}, {high}))")
    return pairs[:, 0].copy(), pairs[:, 1].copy()


class FunctionProblem(Problem):
    """``fun`` on the box ``bounds``; optional known global optima, ``f_star`` and radius."""

    def __init__(
        self,
        fun: Callable,
        bounds: Any,
        *,
        vectorized: bool = False,
        name: str | None = None,
        f_star: float | None = None,
        optima: Any = None,
        niche_radius: float | None = None,
        instance: dict | None = None,
        field: str = "fun",
        bounds_field: str = "bounds",
        map: Callable | None = None,
    ):
        if not callable(fun):
            raise ConfigError(field, f"must be callable (got {fun!r})")
        self.fun, self.vectorized, self.field, self.map = fun, bool(vectorized), field, map
        self.lower, self.upper = parse_bounds(bounds, bounds_field)
        self.dim = len(self.lower)
        self.name = name or getattr(fun, "__name__", "function")
        prefix = field.rpartition(".")[0] + "." if "." in field else ""
        self.f_star = _finite(f_star, f"{prefix}f_star")
        self.global_optima = _optima(optima, self.dim, f"{prefix}optima")
        self.niche_radius = _finite(niche_radius, f"{prefix}niche_radius")
        if self.niche_radius is not None and self.niche_radius <= 0:
            raise ConfigError(f"{prefix}niche_radius", f"must be positive (got {niche_radius!r})")
        self.instance = instance or {"kind": "function", "name": self.name}

    def identity(self) -> dict | None:
        """The source file's digest (when known): editing the function changes the cell."""
        if "sha256" in self.instance:
            return {"kind": "function", "sha256": self.instance["sha256"]}
        return None

    def evaluate(self, X: np.ndarray) -> np.ndarray:
        X = np.asarray(X, dtype=float)
        if self.vectorized:
            try:
                out = self.fun(X)
            except Exception as err:
                self._raise_at(X, err)
            return self._values(out, X)
        if self.map is not None:  # a batch on the workers, values in the order of the points
            try:
                values = list(self.map(self.fun, [x.copy() for x in X]))
            except Exception as err:
                for x in X:  # in this process: an error of fun itself names its point
                    self._one(x)
                raise ConfigError("workers", f"the workers could not evaluate fun ({type(err).__name__}: {err}); "
                                  "processes need a fun and args that pickle (a module-level function, not a "
                                  "lambda)") from err
            return np.array([self._scalar(v, x) for v, x in zip(values, X)], dtype=float)
        return np.array([self._scalar(self._one(x), x) for x in X], dtype=float).reshape(len(X))

    def _one(self, x: np.ndarray) -> Any:
        try:
            return self.fun(x.copy())
        except Exception as err:
            raise ConfigError(self.field, f"raised {type(err).__name__}: {err} at x = {x.tolist()}") from err

    def _raise_at(self, X: np.ndarray, err: Exception):
        """Find the row that makes a vectorised ``fun`` raise, to name it in the error."""
        for x in X:
            try:
                self.fun(x[None, :].copy())
            except Exception as row_err:
                raise ConfigError(self.field, f"raised {type(row_err).__name__}: {row_err} at x = {x.tolist()}") from row_err
        raise ConfigError(self.field, f"raised {type(err).__name__}: {err} on {len(X)} points (each alone succeeds)") from err

    def _scalar(self, value: Any, x: np.ndarray) -> float:
        a = np.asarray(value)
        if a.dtype.kind not in "iuf" or a.size != 1:
            raise ConfigError(self.field, f"must return one number per point, got {value!r} at x = {x.tolist()}")
        return float(a.reshape(()))

    def _values(self, out: Any, X: np.ndarray) -> np.ndarray:
        a = np.asarray(out)
        n = len(X)
        if a.dtype.kind not in "iuf":
            raise ConfigError(self.field, f"must return numbers, got {type(out).__name__} of {a.dtype} for {n} points")
        if a.shape not in ((n,), (n, 1)):
            raise ConfigError(self.field, f"vectorised: must return shape ({n},) for X of shape {X.shape}, got {a.shape}")
        return a.reshape(n).astype(float)


def _finite(value: Any, field: str) -> float | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)) or not np.isfinite(value):
        raise ConfigError(field, f"expected a finite number or null (got {value!r})")
    return float(value)


def _optima(optima: Any, dim: int, field: str) -> np.ndarray:
    if optima is None:
        return np.zeros((0, dim))
    try:
        a = np.asarray(optima, dtype=float).reshape(-1, dim)
    except (TypeError, ValueError):
        raise ConfigError(field, f"expected a list of points with {dim} coordinates each (got {optima!r})") from None
    if not np.all(np.isfinite(a)):
        raise ConfigError(field, "every coordinate must be finite")
    return a


def load_target(target: Any, field: str = "problem.target") -> tuple[Callable, dict]:
    """The callable named by ``package.module:attribute`` or ``path/to/file.py:attribute``
    (``attribute`` may be dotted), and what identifies it (target, file, sha256)."""
    if not isinstance(target, str) or target.count(":") < 1 or not target.rpartition(":")[2]:
        raise ConfigError(field, f"expected 'package.module:attribute' or 'path/to/file.py:attribute' (got {target!r})")
    where, _, attribute = target.rpartition(":")
    try:
        if where.endswith(".py") or "/" in where or "\\" in where:
            path = Path(where).expanduser().resolve()
            if not path.is_file():
                raise ConfigError(field, f"file {where!r} not found (from {Path.cwd()})")
            name = "rlns_user_" + hashlib.sha256(str(path).encode()).hexdigest()[:16]
            spec = importlib.util.spec_from_file_location(name, path)
            module = importlib.util.module_from_spec(spec)
            sys.modules[name] = module
            spec.loader.exec_module(module)
        else:
            module = importlib.import_module(where)
    except ConfigError:
        raise
    except Exception as err:
        raise ConfigError(field, f"cannot import {where!r} ({type(err).__name__}: {err})") from None
    obj = module
    for part in attribute.split("."):
        if not hasattr(obj, part):
            raise ConfigError(field, f"{where!r} has no attribute {attribute!r}")
        obj = getattr(obj, part)
    if not callable(obj):
        raise ConfigError(field, f"{target!r} is not callable (got {type(obj).__name__})")
    ident = {"kind": "function", "target": target}
    source = getattr(module, "__file__", None)
    try:
        source = inspect.getsourcefile(obj) or source
    except TypeError:
        pass
    if source and Path(source).is_file():
        ident["file"] = str(Path(source).resolve())
        ident["sha256"] = hashlib.sha256(Path(source).read_bytes()).hexdigest()
    return obj, ident


def make(
    target: str | None = None,
    bounds: Any = None,
    vectorized: bool = False,
    f_star: float | None = None,
    optima: Any = None,
    niche_radius: float | None = None,
) -> FunctionProblem:
    """The problem of ``conf/problem/function.yaml``; checks ``fun`` once at the box centre
    so that a broken target fails before any run starts (that evaluation is not counted)."""
    if target is None:
        raise ConfigError("problem.target", "required: package.module:attribute or path/to/file.py:attribute")
    if bounds is None:
        raise ConfigError("problem.bounds", "required: one [low, high] pair per coordinate, e.g. [[-5,5],[-5,5]]")
    if not isinstance(vectorized, bool):
        raise ConfigError("problem.vectorized", f"expected true or false (got {vectorized!r})")
    fun, instance = load_target(target)
    name = "function_" + target.rpartition(":")[2].replace(".", "_")  # apart from built-in names
    problem = FunctionProblem(
        fun,
        bounds,
        vectorized=vectorized,
        name=name,
        f_star=f_star,
        optima=optima,
        niche_radius=niche_radius,
        instance=instance,
        field="problem.target",
        bounds_field="problem.bounds",
    )
    if len(problem.global_optima) and problem.f_star is None:
        raise ConfigError("problem.f_star", "needed with problem.optima (the metrics compare values with it)")
    if len(problem.global_optima) and problem.niche_radius is None:
        raise ConfigError("problem.niche_radius", "needed with problem.optima (the radius around an optimum that counts)")
    problem.evaluate(0.5 * (problem.lower + problem.upper)[None, :])
    return problem
