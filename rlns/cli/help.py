"""``rlns-run --help``: the config groups and every parameter with its default and its doc.

The defaults are those the configs compose to (an entry's ``_target_`` defaults, then its
``conf/algorithm/<name>.yaml`` values, as :mod:`rlns.catalogue` merges them), the texts those
of the parameter dataclasses (``param(default, check, doc)``, :func:`rlns.params.describe`),
so the help cannot drift from what a run uses.

Listing every algorithm's parameters imports every algorithm (numpy, scipy, numba: about
1.5 s of CPU); the text is therefore kept in the user's cache folder
(``$XDG_CACHE_HOME/rlns``, else ``~/.cache/rlns``), keyed by the size and time of every file
under ``rlns/`` and ``conf/`` and by the arguments, so a later ``--help`` answers at once
and a changed file makes it anew.
"""

from __future__ import annotations

import hashlib
import os
import textwrap
from pathlib import Path

WIDTH = 80

USAGE = """\
rlns-run: run one experiment cell (an algorithm on a problem over seeds), print
its table; results go to <runner.results_dir>/<experiment_name>/ (README).

usage:
  rlns-run [key=value ...]     e.g. rlns-run algorithm=pso problem=cec2015_f2
  rlns-run -m algorithm=ssa,pso problem=cec2015_f1,cec2015_f2    (a Hydra sweep)
  rlns-run problem=function problem.target=package.module:attribute \\
           problem.bounds=[[-5,5],[-5,5]]   (your own; or path/to/file.py:name)
           without budget.*: find_optima's budget, 10 000 evaluations per
           coordinate, population evaluations // 200 (rlns.find.optima)
  rlns-run --help algorithm=cde     (only that algorithm's parameters)
  rlns-run --hydra-help             (Hydra's own options)
"""


def _fmt(name: str, value, doc: str, indent: int = 2) -> list[str]:
    head = f"{' ' * indent}{name} = {_value(value)}"
    lines = textwrap.wrap(doc, WIDTH - indent - 4) if doc else []
    return [head, *(" " * (indent + 4) + line for line in lines)]


def _value(value) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(_value(v) for v in value) + "]"
    return str(value)


def _groups(conf_dir: Path) -> dict[str, list[str]]:
    return {
        str(d.relative_to(conf_dir)): sorted(p.stem for p in d.glob("*.yaml"))
        for d in sorted(conf_dir.rglob("*"))
        if d.is_dir() and any(d.glob("*.yaml"))
    }


def _cache_path(conf_dir: Path, overrides: list[str]) -> Path:
    """Where the help for ``overrides`` is kept, named by the files it is made from."""
    from rlns import plugins  # light: no algorithm is imported

    package = Path(__file__).resolve().parents[1]  # rlns/ (this module is rlns/cli/help.py)
    stamp = hashlib.sha256(repr(sorted(overrides)).encode())
    for group in plugins.ENTRY_POINT_GROUPS:  # installed plug-ins (their package versions) change the help too
        stamp.update(repr(sorted((n, ep.value, _version(ep)) for n, ep in plugins.entry_points(group).items())).encode())
    user_dirs = [(d, "*.yaml") for d in plugins.config_dirs(strict=False)]  # RLNS_CONFIG_PATH folders
    for root, pattern in ((package, "*.py"), (Path(conf_dir), "*.yaml"), *user_dirs):
        for path in sorted(root.rglob(pattern)):
            st = path.stat()
            stamp.update(f"{path}:{st.st_size}:{st.st_mtime_ns}".encode())
    cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "rlns"
    return cache / f"run-help-{stamp.hexdigest()[:16]}.txt"


def _version(ep) -> str:
    return getattr(ep.dist, "version", "") if getattr(ep, "dist", None) else ""


def run_help(conf_dir: Path, overrides: list[str]) -> str:
    """The text of ``rlns-run --help`` (``algorithm=X`` among ``overrides``: only X), from
    the cache when the files it is made from are unchanged."""
    overrides = [o for o in overrides if o.startswith("algorithm=")]
    path = _cache_path(conf_dir, overrides)
    try:
        return path.read_text()
    except OSError:
        pass
    text = make_run_help(conf_dir, overrides)
    try:  # atomically: a concurrent --help reads the old text or the new, never half
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}")
        tmp.write_text(text)
        os.replace(tmp, path)
    except OSError:
        pass  # a read-only home: no cache, the same text
    return text


def make_run_help(conf_dir: Path, overrides: list[str]) -> str:
    """The text of ``rlns-run --help``, made anew."""
    from omegaconf import OmegaConf

    from hydra import compose, initialize_config_dir

    from rlns import catalogue, plugins
    from rlns.config import validation as config  # noqa: F401 (imported for its side effect: registers run_schema, which compose needs)
    from rlns.params import describe
    from rlns.config.settings import Budget, Metrics, Runner, RunConfig

    groups = _groups(Path(conf_dir))
    chosen = [o.split("=", 1)[1] for o in overrides if o.startswith("algorithm=")]
    names = chosen or groups.get("algorithm", [])
    defaults = {}
    for item in OmegaConf.to_container(OmegaConf.load(Path(conf_dir) / "config.yaml"), resolve=False).get("defaults", []):
        if isinstance(item, dict):
            defaults.update({str(k): v for k, v in item.items()})
    out = [USAGE, "config groups (group=option; the files conf/<group>/<option>.yaml):"]
    for group, options in groups.items():
        default = defaults.get(group)
        line = f"{group}: {', '.join(options)}" + (f"  (default {default})" if default else "")
        out += textwrap.wrap(line, WIDTH - 2, initial_indent="  ", subsequent_indent="      ")
    for title, cls, prefix in (
        ("run", RunConfig, ""),
        ("budget", Budget, "budget."),
        ("runner", Runner, "runner."),
        ("metrics", Metrics, "metrics."),
    ):
        out += ["", f"{title} settings:"]
        for name, default, doc in describe(cls):
            if doc:  # RunConfig's sections (budget, runner, ...) follow on their own
                out += _fmt(prefix + name, default, doc)
    out += ["", "algorithm parameters (algorithm.<name>=value; defaults: conf/algorithm/*.yaml):"]
    known = catalogue.algorithm_names()  # plug-ins too (rlns.plugins)
    searchpath = catalogue.searchpath_override(plugins.config_dirs(strict=False))
    with initialize_config_dir(config_dir=str(conf_dir), version_base="1.3"):
        for name in names:
            if name not in known:
                line = f"no algorithm {name!r}; options: {', '.join(known)}"
                out += textwrap.wrap(line, WIDTH - 2, initial_indent="  ", subsequent_indent="      ")
                continue
            try:
                node = OmegaConf.to_container(compose("config", overrides=[f"algorithm={name}", *searchpath]).algorithm)
                cfg = catalogue.resolve(node, "algorithm")  # a plug-in's defaults are filled in here
                cls = catalogue.locate(cfg["_target_"], "algorithm._target_")
                cls = cls.target_class(cfg) if hasattr(cls, "target_class") else cls  # algorithm=custom
                docs = {n: d for n, _, d in describe(cls.Params)}
            except Exception as err:  # an unknown option: say so, list the others
                out.append(f"  {name}: {err}")
                continue
            out.append(f" {name} ({cfg.get('_target_')})")
            for key, value in cfg.items():
                if key != "_target_":
                    out += _fmt(key, value, docs.get(key, ""), indent=3)
    out += [
        "",
        "problem fields (problem.<name>=value): documented in each conf/problem/*.yaml;",
        "problem=function takes target, bounds, vectorized, f_star, optima, niche_radius.",
    ]
    return "\n".join(out) + "\n"

