"""Algorithms and problems from outside rlns, selectable by name (docs/extending.md, "Plug-ins").

Three routes, each giving ``rlns-run algorithm=<name>``, ``catalogue.get_algorithm(name)``
and ``find_optima(..., algorithm=name)``:

1. **A config folder of your own**: ``$RLNS_CONFIG_PATH`` (folders separated by
   ``os.pathsep``) or ``rlns-run hydra.searchpath=[file:///path]``; each folder holds
   ``algorithm/<name>.yaml`` (and ``problem/<name>.yaml``) laid out as rlns's ``conf/``.
2. **A target on the command line**: ``algorithm=custom algorithm.target=pkg.mod:Class``
   (or ``path/to/file.py:Class``); the parameters are those of the class's ``Params``
   (:func:`custom_algorithm`; a class without ``Params`` takes none), as ``problem=function problem.target=`` takes a function.
3. **An installed package** declaring an entry point in the group ``rlns.algorithms``
   (or ``rlns.problems``): ``<name> = "pkg.mod:Class"`` (examples/crowd_de_plugin).

A plug-in name may not be one of rlns's own (:func:`check` says which and where from).
Nothing here imports a plug-in until its entry is used: a broken plug-in fails the runs
that select it, with its name (:func:`describe`), never the others.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib.metadata
import os
import sys
from pathlib import Path
from typing import Any

from rlns.conf import CONF_DIR
from rlns.errors import ConfigError

ENV = "RLNS_CONFIG_PATH"
ENTRY_POINT_GROUPS = {"algorithm": "rlns.algorithms", "problem": "rlns.problems"}
CUSTOM = "custom"  # algorithm=custom algorithm.target=...: stored in Hydra's ConfigStore, no YAML
CUSTOM_TARGET = "rlns.plugins.custom_algorithm"


def config_dirs(strict: bool = True) -> list[Path]:
    """The folders of ``$RLNS_CONFIG_PATH``, in order; ``strict``: a folder that does not
    exist is a ConfigError naming it (else it is left out)."""
    dirs = []
    for part in os.environ.get(ENV, "").split(os.pathsep):
        if not part.strip():
            continue
        path = Path(part).expanduser().resolve()
        if path.is_dir():
            dirs.append(path)
        elif strict:
            raise ConfigError(ENV, f"{part!r} is not a folder (expected folders holding algorithm/<name>.yaml)")
    return list(dict.fromkeys(dirs))


def config_files(group: str) -> dict[str, Path]:
    """``name -> <folder>/<group>/<name>.yaml`` over :func:`config_dirs` (the first folder wins)."""
    files: dict[str, Path] = {}
    for folder in config_dirs(strict=False):
        for path in sorted((folder / group).glob("*.yaml")):
            files.setdefault(path.stem, path)
    return files


def entry_points(group: str) -> dict[str, importlib.metadata.EntryPoint]:
    """The installed entry points of ``rlns.algorithms`` / ``rlns.problems`` by name."""
    return {ep.name: ep for ep in _installed(ENTRY_POINT_GROUPS[group])}


@functools.cache  # one scan of the installed packages per process (~10 ms each)
def _installed(group: str) -> tuple:
    return tuple(importlib.metadata.entry_points(group=group))


def dotted(value: str) -> str:
    """An entry point's ``pkg.mod:Class`` as the ``_target_`` ``pkg.mod.Class``."""
    module, _, attribute = value.partition(":")
    return f"{module.strip()}.{attribute.strip()}" if attribute else module.strip()


def own_names(group: str) -> list[str]:
    """rlns's own entries: ``conf/<group>/`` (and ``custom`` for algorithms)."""
    names = [p.stem for p in (CONF_DIR / group).glob("*.yaml")]
    return sorted([*names, CUSTOM] if group == "algorithm" else names)


def sources(group: str) -> dict[str, str]:
    """Every plug-in entry of ``group`` and where it comes from (a YAML file, an entry point)."""
    found = {name: str(path) for name, path in config_files(group).items()}
    for name, ep in entry_points(group).items():
        found.setdefault(name, f"entry point {name!r} of {_distribution(ep)} ({ep.value})")
    return found


def _distribution(ep: importlib.metadata.EntryPoint) -> str:
    dist = getattr(ep, "dist", None)
    return f"package {dist.metadata['Name']}" if dist is not None else "an installed package"


def check(group: str) -> None:
    """ConfigError for a bad ``$RLNS_CONFIG_PATH`` or a plug-in named like one of rlns's entries."""
    config_dirs(strict=True)
    own = set(own_names(group))
    for name, source in sources(group).items():
        if name in own:
            raise ConfigError(group, f"plug-in {name!r} ({source}) has the name of rlns's own {group}; rename it")


def plugin_names(group: str) -> list[str]:
    """Plug-in entries of ``group`` that do not clash with rlns's own (sorted)."""
    own = set(own_names(group))
    return sorted(n for n in sources(group) if n not in own)


def entry_point_node(group: str, name: str) -> dict | None:
    """The config node ``{"_target_": ...}`` of an entry point (not imported), or None."""
    ep = entry_points(group).get(name)
    return None if ep is None else {"_target_": dotted(ep.value)}


def describe(target: str) -> str:
    """`` (entry point 'x' of package y)`` when ``target`` is an entry point's, else nothing."""
    for group in ENTRY_POINT_GROUPS:
        for name, ep in entry_points(group).items():
            if dotted(ep.value) == str(target).replace(":", "."):
                return f" (entry point {name!r} of {_distribution(ep)})"
    return ""


FILE_MODULE_PREFIX = "rlns_user_"  # the module of path/to/file.py (rlns.problems.function.load_target)


def written_as(obj: Any) -> str:
    """How the user names a class or function: ``path/to/file.py:Class`` for one loaded from
    a file (never its internal module ``rlns_user_<digest>``), else ``package.module.Class``."""
    module = str(getattr(obj, "__module__", "?"))
    qualname = str(getattr(obj, "__qualname__", obj))
    if module.startswith(FILE_MODULE_PREFIX):
        source = getattr(sys.modules.get(module), "__file__", None)
        if source:
            return f"{source}:{qualname}"
    return f"{module}.{qualname}"


def check_algorithm_class(obj: Any, field: str, where: str | None = None) -> type:
    """``obj`` if it is a usable algorithm class (a subclass of
    :class:`rlns.algorithms.base.Algorithm` with a ``name``; its ``Params``, if it declares
    one, a dataclass), else ConfigError naming ``field`` and the class as ``where`` (the
    target as the user wrote it; by default :func:`written_as`)."""
    from rlns.algorithms.base import Algorithm

    where = where or written_as(obj)
    if not (isinstance(obj, type) and issubclass(obj, Algorithm)):
        raise ConfigError(field, f"{where}{describe(where)} is not an Algorithm (a subclass of rlns.algorithms.base.Algorithm)")
    if not isinstance(getattr(obj, "name", None), str) or not obj.name:
        raise ConfigError(field, f"{where} sets no name (the class attribute that files its result rows)")
    if not dataclasses.is_dataclass(getattr(obj, "Params", None)):
        raise ConfigError(field, f"{where}: its Params must be a dataclass of its parameters (rlns.params.param), or left out for none")
    return obj


def load_algorithm(target: Any, field: str = "algorithm.target") -> type:
    """The algorithm class named by ``pkg.mod:Class`` or ``path/to/file.py:Class``."""
    from rlns.problems.function import load_target

    if target is None:
        raise ConfigError(field, "required: package.module:Class or path/to/file.py:Class (an Algorithm subclass)")
    cls = check_algorithm_class(load_target(target, field)[0], field, str(target))
    if cls.__module__.split(".")[0] != "rlns" and cls.name in own_names("algorithm"):
        raise ConfigError(field, f"{target} is named {cls.name!r}, as rlns's own algorithm (its rows would mix); rename it")
    return cls


def custom_algorithm(target: str | None = None, **params: Any):
    """The factory of ``algorithm=custom``: ``target``'s class built with ``params``, which
    its ``Params`` validates (an unknown one is named with the allowed ones)."""
    return load_algorithm(target)(**params)


custom_algorithm.target_class = lambda node: load_algorithm(node.get("target"))  # read by rlns.catalogue


def adopt_searchpath(args: list[str]) -> list[str]:
    """``args`` with one ``hydra.searchpath=[...]`` covering ``$RLNS_CONFIG_PATH``: the
    ``file://`` folders of a ``hydra.searchpath`` argument go first into ``$RLNS_CONFIG_PATH``
    (so that name checks, the catalogue and the workers see them), its other entries
    (``pkg://``) are kept. For ``rlns-run``, before :func:`rlns.cli.overrides.prepare`."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    kept, given = [], []
    for arg in args:
        if arg.split("=", 1)[0].lstrip("+") != "hydra.searchpath":
            kept.append(arg)
            continue
        try:
            (override,) = OverridesParser.create().parse_overrides([arg])
            value = override.value()
        except Exception:
            raise ConfigError("hydra.searchpath", f"expected a list such as [file:///path/to/conf] (got {arg!r})") from None
        given += [str(v) for v in (value if isinstance(value, list) else [value])]
    folders = [v.removeprefix("file://") for v in given if "://" not in v or v.startswith("file://")]
    if folders:
        os.environ[ENV] = os.pathsep.join([*folders, *filter(None, os.environ.get(ENV, "").split(os.pathsep))])
    dirs = config_dirs(strict=True)
    others = [v for v in given if "://" in v and not v.startswith("file://")]
    entries = [*(f"file://{d}" for d in dirs), *others]
    return [*kept, "hydra.searchpath=[" + ",".join(entries) + "]"] if entries else kept
