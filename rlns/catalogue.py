"""What ``conf/`` declares: the algorithms and problems a run can select, and their defaults.

The files ``conf/algorithm/<name>.yaml`` and ``conf/problem/<name>.yaml`` are the only lists
of names. Each holds the ``_target_`` of its class or factory and only the values that
differ from that target's defaults (e.g. ``paper_id: 4``). The defaults live once, in code:

- an algorithm's ``Params`` dataclass (:mod:`rlns.params`);
- a problem factory's ``Params`` dataclass when it has one (the IK factory), else its
  keyword defaults (``rlns.problems.cec2015.make(paper_id, instance="official", ...)``).

:func:`register` stores, for every entry, a node ``params/<group>/<name>`` with its
target's defaults in Hydra's ConfigStore; ``conf/config.yaml`` merges it under the
selected entry, so a composed config lists every parameter (``rlns-run --cfg job``) and
any of them can be overridden as ``algorithm.<key>=...``. :func:`build` turns a composed
config into the algorithm and the problem (the one place that instantiates them, for
``rlns-run``, its workers and ``rlns-ik``); :func:`get_algorithm` / :func:`get_problem`
build one entry by its name, for Python callers. Besides ``conf/``, an entry may come from a
plug-in (a config folder of the user's, an installed entry point: :mod:`rlns.plugins`);
:func:`selectable` lists them all.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib
import inspect
from typing import Any

from omegaconf import OmegaConf

from rlns import plugins
from rlns.conf import CONF_DIR  # the top-level conf/, installed as the package rlns.conf
from rlns.errors import ConfigError
from rlns.params import did_you_mean

GROUPS = ("algorithm", "problem")


def names(group: str) -> list[str]:
    """The entries of ``conf/<group>/`` (file stems, sorted)."""
    return sorted(p.stem for p in (CONF_DIR / group).glob("*.yaml"))


def selectable(group: str) -> list[str]:
    """Every name ``<group>=`` accepts: ``conf/<group>/``, ``custom`` (algorithms) and the
    plug-ins (:mod:`rlns.plugins`)."""
    return sorted({*plugins.own_names(group), *plugins.plugin_names(group)})


def algorithm_names() -> list[str]:
    """Every algorithm runnable by its name alone (rlns's own and the plug-ins; not ``custom``)."""
    return [n for n in selectable("algorithm") if n != plugins.CUSTOM]


def _own(group: str, name: str) -> dict:
    path = CONF_DIR / group / f"{name}.yaml"
    if not path.is_file():
        path = plugins.config_files(group).get(name)
    if path is not None:
        return OmegaConf.to_container(OmegaConf.load(path))
    if group == "algorithm" and name == plugins.CUSTOM:
        return {"_target_": plugins.CUSTOM_TARGET}
    node = plugins.entry_point_node(group, name)
    if node is None:
        raise ConfigError(group, f"unknown {group} {name!r}{did_you_mean(name, selectable(group))}; choices: {', '.join(selectable(group))}")
    return node


def target(group: str, name: str) -> str:
    """The ``_target_`` of an entry; an entry without one inherits it from the entry of the
    same group its defaults list names first (``ur5_ik`` from ``puma560_ik``)."""
    own = _own(group, name)
    if "_target_" in own:
        return own["_target_"]
    for item in own.get("defaults", []):
        if isinstance(item, str) and item != "_self_" and "/" not in item:
            return target(group, item)
    raise ConfigError(f"{group}._target_", f"conf/{group}/{name}.yaml names no _target_")


def locate(path: str, field: str) -> Any:
    """The object at the dotted ``path`` (``module.attribute``, or an entry point's
    ``module:attribute``); ConfigError naming ``field`` (and the entry point, if one)."""
    module, colon, attribute = str(path).partition(":")
    if not colon:
        module, _, attribute = str(path).rpartition(".")
    try:
        obj = importlib.import_module(module)
        for part in attribute.split("."):
            obj = getattr(obj, part)
        return obj
    except Exception as exc:  # a plug-in's module may raise anything while importing
        raise ConfigError(field, f"cannot import {path!r}{plugins.describe(path)}: {type(exc).__name__}: {exc}") from None


def _plain(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


def defaults(factory: Any) -> dict[str, Any]:
    """Every parameter of ``factory`` with its default: the fields of its ``Params``
    dataclass if it has one, else its keyword parameters that have a default."""
    params = getattr(factory, "Params", None)
    if params is not None:
        return {f.name: _plain(f.default) for f in dataclasses.fields(params)}
    return {
        name: _plain(p.default)
        for name, p in inspect.signature(factory).parameters.items()
        if p.default is not inspect.Parameter.empty and p.kind is not inspect.Parameter.VAR_KEYWORD
    }


def resolve(node: dict, group: str) -> dict[str, Any]:
    """``node`` with every default of its target filled in: ``_target_`` plus every parameter."""
    if not isinstance(node, dict) or "_target_" not in node:
        raise ConfigError(group, f"must select an entry of conf/{group}/ (e.g. {group}=...)")
    factory = locate(node["_target_"], f"{group}._target_")
    filled = {"_target_": node["_target_"], **defaults(factory), **node}
    inner = getattr(factory, "target_class", None)  # algorithm=custom: its class's Params too
    return {**defaults(inner(filled)), **filled} if inner is not None else filled


def instantiate(node: dict, group: str) -> Any:
    """Call ``node["_target_"]`` with the node's other values; a value the target does not
    take (``problem.functoin``) is a ConfigError naming the allowed ones, not a TypeError."""
    factory = locate(node["_target_"], f"{group}._target_") if isinstance(node, dict) and "_target_" in node else None
    if factory is None:
        raise ConfigError(group, f"must select an entry of conf/{group}/ (e.g. {group}=...)")
    if group == "algorithm" and getattr(factory, "target_class", None) is None:  # not algorithm=custom
        plugins.check_algorithm_class(factory, f"{group}._target_")
    values = {k: v for k, v in node.items() if k != "_target_"}
    params = inspect.signature(factory).parameters
    if not any(p.kind is p.VAR_KEYWORD for p in params.values()):  # else the target checks (rlns.params)
        for key in values:
            if key not in params:
                raise ConfigError(f"{group}.{key}", f"unknown parameter{did_you_mean(key, params)}; allowed: {', '.join(params)}")
    return factory(**values)


def build(cfg: dict) -> tuple[Any, Any]:
    """(algorithm, problem) of a composed config (its ``algorithm`` and ``problem`` nodes)."""
    return instantiate(cfg.get("algorithm"), "algorithm"), instantiate(cfg.get("problem"), "problem")


def register() -> None:
    """Store ``params/<group>/<name>`` (the defaults of every entry's target) in Hydra's
    ConfigStore, and the nodes of ``custom`` and of the entry points (once per process and
    set of config folders; importing :mod:`rlns.config.validation` does it). A plug-in's node is
    empty, so that no plug-in is imported before it is selected: validation fills in its
    defaults (:func:`resolve`)."""
    _register(tuple(plugins.config_dirs(strict=False)), *(tuple(plugins.plugin_names(g)) for g in GROUPS))


@functools.cache
def _register(config_dirs: tuple, *plugin_names: tuple) -> None:
    from hydra.core.config_store import ConfigStore

    store = ConfigStore.instance()
    for group in GROUPS:
        for name in names(group):
            factory = locate(target(group, name), f"{group}._target_")
            store.store(group=f"params/{group}", name=name, node=defaults(factory))
        for name in plugins.plugin_names(group):
            node = plugins.entry_point_node(group, name)
            if name not in plugins.config_files(group) and node is not None:
                store.store(group=group, name=name, node=node)
            store.store(group=f"params/{group}", name=name, node={})
    store.store(group="algorithm", name=plugins.CUSTOM, node={"_target_": plugins.CUSTOM_TARGET})
    store.store(group="params/algorithm", name=plugins.CUSTOM, node=defaults(plugins.custom_algorithm))


@functools.cache
def _register_entry(group: str, name: str) -> None:
    """Store ``params/<group>/<name>`` alone (what composing that one entry needs), so that
    a lookup by name (find_optima's default algorithm) imports no other module."""
    from hydra.core.config_store import ConfigStore

    factory = locate(target(group, name), f"{group}._target_")
    ConfigStore.instance().store(group=f"params/{group}", name=name, node=defaults(factory))


def searchpath_override(config_dirs) -> list[str]:
    """``hydra.searchpath=[file://...]`` for the config folders (none: nothing)."""
    return ["hydra.searchpath=[" + ",".join(f"file://{d}" for d in config_dirs) + "]"] if config_dirs else []


@functools.cache
def _composed(group: str, name: str, config_dirs: tuple) -> str:
    from hydra import compose, initialize_config_dir

    if name not in selectable(group):
        raise ConfigError(group, f"unknown {group} {name!r}{did_you_mean(name, selectable(group))}; choices: {', '.join(selectable(group))}")
    if name in names(group) and not config_dirs:
        _register_entry(group, name)  # one entry of rlns's own: import its module only
    else:
        register()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(overrides=[f"+params/{group}@{group}={name}", f"+{group}={name}", *searchpath_override(config_dirs)])
    return OmegaConf.to_yaml(cfg[group])


def entry(group: str, name: str, **values: Any) -> dict[str, Any]:
    """The composed config node of the entry ``name`` (``conf/<group>/<name>.yaml`` or a
    plug-in's), updated with ``values``."""
    plugins.check(group)
    node = _composed(group, name, tuple(plugins.config_dirs()))
    return {**OmegaConf.to_container(OmegaConf.create(node)), **values}


def get_algorithm(name: str, **params: Any):
    """The algorithm ``conf/algorithm/<name>.yaml`` (or the plug-in ``name``) selects, with
    ``params`` changed."""
    return instantiate(entry("algorithm", name, **params), "algorithm")


def get_problem(name: str, **options: Any):
    """The problem ``conf/problem/<name>.yaml`` selects, with ``options`` changed."""
    return instantiate(entry("problem", name, **options), "problem")


def algorithm_class(name: str) -> type:
    return locate(target("algorithm", name), "algorithm._target_")


def display_name(name: str) -> str:
    """How tables label the algorithm ``name``: its class's ``label`` (the paper's name), or
    ``name`` itself when it has none or is not in ``conf/algorithm/``."""
    try:
        return getattr(algorithm_class(name), "label", None) or name
    except ConfigError:
        return name
