"""Which code produced a run: a digest of the source files of its algorithm and of its
problem (docs/results.md, "Code").

An algorithm's code is the module of its class and every module it imports, read from the
source (``import`` statements, those inside functions included), transitively, within its
scope: for rlns's own algorithms the modules of ``rlns.algorithms`` and ``rlns.operators``,
for rlns's own problems those of ``rlns.problems``; for any other class the modules of its
top-level package (a single file: that file). :func:`algorithm_code` and :func:`problem_code`
give each module's sha256 and one digest over all of them. The digest of rlns's own class
is computed once per process (the code a process runs is what it imported; ~50 ms saved per
run); a user's class is read again at every call, so that a run planned before an edit of
its code is refused (rlns.run.experiment.execute_run).

The rule (:func:`cell_part`):

- a user's algorithm or problem class (any class outside rlns): the digest is part of the
  cell's identity, so a rerun after editing its code never reuses a row of the old code (a
  user's *function*, ``problem=function``, enters by its source file's digest, which is its
  instance: rlns.problems.function);
- rlns's own algorithms and problems: the digest is recorded in every row (columns
  ``algorithm_code``, ``problem_code``) but is not part of the cell's identity, so that a
  change of rlns that leaves the numbers alone (the regression baseline guards them) keeps
  resuming its cells; ``rlns-analyze`` names the code versions a cell pools and the league
  refuses such a cell (:func:`rlns.report.analysis.code_versions`).
"""

from __future__ import annotations

import ast
import hashlib
import importlib.util
import inspect
import sys
from pathlib import Path

ALGORITHM_SCOPES = ("rlns.algorithms", "rlns.operators")
PROBLEM_SCOPES = ("rlns.problems",)


def _scopes(module: str, own: tuple[str, ...]) -> tuple[str, ...]:
    top = module.split(".")[0]
    return own if top == "rlns" else (top,)


def _in_scope(name: str, scopes: tuple[str, ...]) -> bool:
    return any(name == s or name.startswith(s + ".") for s in scopes)


def _source(name: str) -> Path | None:
    """The ``.py`` file of module ``name``, or None (not a module, or not from source)."""
    module = sys.modules.get(name)
    spec = getattr(module, "__spec__", None) if module is not None else None
    if spec is None:
        try:
            spec = importlib.util.find_spec(name)
        except (ImportError, ValueError, AttributeError):
            return None
    origin = getattr(spec, "origin", None)
    return Path(origin) if origin and origin.endswith(".py") and Path(origin).is_file() else None


def _imported(name: str, path: Path, tree: ast.AST) -> set[str]:
    """Every module name an import statement of ``tree`` may refer to (a ``from m import x``
    gives ``m`` and ``m.x``: ``x`` may be a submodule)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                try:
                    base = importlib.util.resolve_name("." * node.level + base, package)
                except (ImportError, ValueError):
                    continue
            found.add(base)
            found.update(f"{base}.{alias.name}" for alias in node.names)
    return found


def module_files(module: str, own: tuple[str, ...] = ALGORITHM_SCOPES) -> dict[str, Path]:
    """The source files of ``module`` and of what it imports within its scope (``own`` for a
    module of rlns), by module name."""
    scopes = _scopes(module, own)
    files: dict[str, Path] = {}
    todo = [module]
    while todo:
        name = todo.pop()
        if name in files:
            continue
        path = _source(name)
        if path is None:
            continue
        files[name] = path
        tree = ast.parse(path.read_bytes(), filename=str(path))
        todo += [m for m in _imported(name, path, tree) if m not in files and (m == module or _in_scope(m, scopes))]
    return dict(sorted(files.items()))


_OWN: dict[tuple, dict] = {}  # (class, scopes) -> code of rlns's own classes, once per process


def _class_files(cls: type, own: tuple[str, ...]) -> dict[str, Path]:
    files = module_files(cls.__module__, own)
    if cls.__module__ not in files:  # e.g. a class of a script (__main__): its source file
        try:
            source = inspect.getsourcefile(cls)
        except TypeError:
            source = None
        if source and Path(source).is_file():
            files[cls.__module__] = Path(source)
    return files


def class_code(cls: type, own: tuple[str, ...]) -> dict:
    """``{"digest": sha256 over the modules, "own": a class of rlns?, "modules": {name:
    sha256}}`` of a class, its modules found within ``own`` (rlns) or its package."""
    key = (cls, own)
    if key in _OWN:
        return _OWN[key]
    files = _class_files(cls, own)
    modules = {name: hashlib.sha256(path.read_bytes()).hexdigest() for name, path in files.items()}
    # a module loaded from a file (algorithm.target=path.py:Class) is named after its path:
    # its digest is its content's alone
    text = "\n".join(f"{name if not name.startswith('rlns_user_') else 'file'} {sha}" for name, sha in modules.items())
    code = {
        "digest": hashlib.sha256(text.encode()).hexdigest(),
        "own": cls.__module__.split(".")[0] == "rlns",
        "modules": modules,
    }
    if code["own"]:
        _OWN[key] = code
    return code


def algorithm_code(algorithm) -> dict:
    """The code of an algorithm (instance or class): :func:`class_code`."""
    return class_code(algorithm if isinstance(algorithm, type) else type(algorithm), ALGORITHM_SCOPES)


def problem_code(problem) -> dict:
    """The code of a problem (instance or class): :func:`class_code`."""
    return class_code(problem if isinstance(problem, type) else type(problem), PROBLEM_SCOPES)


def cell_part(code: dict) -> dict | None:
    """What of ``code`` enters the cell hash: the digest of a user's class, nothing for
    rlns's own (see the module docstring)."""
    return None if code["own"] else {"digest": code["digest"]}


def short(digest: str | None) -> str:
    """The first 12 hex digits of a digest (``unknown`` for rows written before the column)."""
    return digest[:12] if digest else "unknown"
