"""Command-line overrides checked before Hydra composes them, so that a typo gets the
project's message (a :class:`~rlns.errors.ConfigError`, exit status 2) instead of Hydra's:

- a config group option that does not exist (``algorithm=ssa_rnls``): the options of the
  group and the closest ones ("did you mean");
- a key that does not exist (``seedz=3``, ``budget.popsize=10``): the allowed keys;
- ``algorithm.<key>=`` and ``problem.<key>=`` (whose allowed keys depend on the option
  chosen) are passed on as ``++`` (set, or add): an unknown key then reaches validation,
  which names the allowed ones, instead of Hydra's "use +algorithm.key" advice; except a
  key the chosen experiment sweeps (``hydra.sweeper.params`` of ``conf/experiment/*.yaml``):
  it keeps its plain form, so that Hydra's sweeper sees one key and the command line's
  values REPLACE the experiment's (``++key`` would be a second key, crossed with it);
- a group option that needs an optional extra (the submitit launcher): the install hint;
- a value of the wrong type for a typed setting (``seeds=abc``, ``budget.population=abc``):
  the field and the type expected (Hydra's structured-config error would exit 1); an
  integral float for an integer (``budget.evaluations=1e5``) is passed on as the integer.

Used by ``rlns-run`` and ``rlns-ik``. Sweeps (``a,b``) are checked value by value.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from pathlib import Path

from rlns import plugins
from rlns.errors import ConfigError
from rlns.params import did_you_mean

OPEN = "*"  # a section whose keys depend on the chosen option: checked at validation
# group options served by a Hydra plugin from an optional extra: option -> (module, extra)
PLUGIN_OPTIONS = {
    ("hydra/launcher", "slurm"): ("hydra_plugins.hydra_submitit_launcher", "slurm"),
    ("hydra/launcher", "submitit_slurm"): ("hydra_plugins.hydra_submitit_launcher", "slurm"),
    ("hydra/launcher", "submitit_local"): ("hydra_plugins.hydra_submitit_launcher", "slurm"),
}



def _groups(conf_dir: Path) -> dict[str, list[str]]:
    """Config groups of ``conf_dir`` (``problem/robot`` for nested ones) and their options."""
    return {
        str(d.relative_to(conf_dir)): sorted(p.stem for p in d.glob("*.yaml"))
        for d in sorted(conf_dir.rglob("*"))
        if d.is_dir() and any(d.glob("*.yaml"))
    }


def _values(override) -> list[str]:
    if not override.is_sweep_override():
        return [override.get_value_element_as_str()]
    if override.value_type.name in ("CHOICE_SWEEP", "SIMPLE_CHOICE_SWEEP"):
        return [str(v) for v in override.sweep_string_iterator()]
    return []  # range/glob/interval sweeps: left to Hydra


def _check_option(group: str, value: str, options: list[str]) -> None:
    plugin = PLUGIN_OPTIONS.get((group, value))
    if plugin is not None:
        module, extra = plugin
        try:
            importlib.import_module(module)
        except ImportError:
            raise ConfigError(
                group, f"{value} needs Hydra's submitit launcher plugin, which is not installed: pip install -e '.[{extra}]'"
            ) from None
        return
    if group.startswith("hydra/") or value in options:
        return  # Hydra's own groups also hold options from plugins: Hydra checks those
    raise ConfigError(
        group,
        f"no option {value!r}: conf/{group}/{value}.yaml does not exist, nor a plug-in of that name"
        f"{did_you_mean(value, options)}; "
        f"Available options in '{group}': {', '.join(options)}",
    )


def _check_key(key: str, keys: Mapping[str, object]) -> bool:
    """Raise ConfigError for an unknown key; True when the key is in an OPEN section."""
    top, _, rest = key.partition(".")
    if top == "hydra":
        return False
    if top not in keys:
        allowed = ", ".join(f"{k}.*" if keys[k] is not None else k for k in keys)
        raise ConfigError(key, f"unknown key{did_you_mean(top, keys)}; allowed: {allowed}")
    sub = keys[top]
    if sub == OPEN:
        return True
    if sub is None and rest:
        raise ConfigError(key, f"{top} is a single value, not a section")
    if sub is not None:
        name = rest.split(".")[0]
        if name not in sub:
            raise ConfigError(key, f"unknown key{did_you_mean(name, sub)}; allowed in {top}: {', '.join(sub)}")
    return False


def _experiment_sweeps(overrides, conf_dir: Path) -> set[str]:
    """The keys swept by the experiments selected among ``overrides`` (``+experiment=x``)."""
    from omegaconf import OmegaConf

    swept = set()
    for override in overrides:
        if override.key_or_group == "experiment" and not override.is_sweep_override():
            path = Path(conf_dir) / "experiment" / f"{override.get_value_element_as_str()}.yaml"
            if path.is_file():
                params = OmegaConf.select(OmegaConf.load(path), "hydra.sweeper.params", default=None) or {}
                swept.update(str(k) for k in params)
    return swept


def _typed(override, annotation) -> str | None:
    """The override with its value(s) checked against ``annotation`` (rlns.params) and
    written in that type; None when it is a range/interval sweep (integers: left to Hydra)."""
    from rlns.params import coerce

    key = override.get_key_element()
    if not override.is_sweep_override():
        raw = [override.value()]
    elif override.is_discrete_sweep() and override.value_type.name in ("CHOICE_SWEEP", "SIMPLE_CHOICE_SWEEP"):
        raw = list(override.sweep_iterator())
    else:
        return None
    values = []
    for value in raw:
        if isinstance(value, str) and annotation is not str:  # OmegaConf converts '3' too
            try:
                value = float(value) if "." in value or "e" in value.lower() else int(value)
            except ValueError:
                pass
        values.append(coerce(value, annotation, override.key_or_group))
    return f"{key}=" + ",".join("null" if v is None else str(v).lower() if isinstance(v, bool) else str(v) for v in values)


def prepare(args: list[str], conf_dir: Path, keys: Mapping[str, object], types: Mapping[str, object] | None = None) -> list[str]:
    """Check the ``key=value`` arguments of ``args`` (others, e.g. ``-m``, pass through) and
    return them with ``algorithm.`` / ``problem.`` changes turned into ``++``.

    ``keys`` maps each top-level key to ``None`` (a value), a collection of allowed
    sub-keys, or :data:`OPEN`; ``types`` maps a full key (``budget.population``) to its
    annotation (``int | None``). Raises ConfigError naming the first bad argument."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    positions = [i for i, a in enumerate(args) if "=" in a and not a.startswith("-")]
    try:
        overrides = OverridesParser.create().parse_overrides([args[i] for i in positions])
    except Exception:  # a syntax error: Hydra reports it with its own pointer into the text
        return list(args)
    groups = _groups(Path(conf_dir))
    swept = _experiment_sweeps(overrides, conf_dir)
    for group in plugins.ENTRY_POINT_GROUPS:  # plug-ins and custom (rlns.plugins) are options too
        plugins.check(group)
        groups[group] = sorted({*groups.get(group, []), *plugins.own_names(group), *plugins.plugin_names(group)})
    out = list(args)
    for i, override in zip(positions, overrides):
        key = override.key_or_group
        if override.is_delete():
            continue
        if key == "algorithm._target_":  # the chosen entry's parameters would be merged into another class's
            raise ConfigError(key, "to run a class of your own: algorithm=custom algorithm.target=package.module:Class "
                              "(docs/extending.md, Plug-ins)")
        if key in groups and "." not in key:
            for value in _values(override):
                _check_option(key, value, groups[key])
        elif "/" in key and not key.startswith("hydra/"):
            raise ConfigError(key, f"no config group {key!r}{did_you_mean(key, groups)}; groups: {', '.join(groups)}")
        elif "/" not in key and _check_key(key, keys) and override.type.name == "CHANGE" and key not in swept:
            out[i] = "++" + override.input_line
        elif types and key in types and override.type.name != "DEL":
            out[i] = _typed(override, types[key]) or args[i]
    return out
