"""Layers point one way: every module of rlns/ and runners/ imports on its own, no two
modules import each other (directly or round a loop, counting imports inside functions),
and the operators import nothing from the algorithms."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

from conftest import ROOT

PACKAGES = ("rlns", "runners")


def modules() -> dict[str, Path]:
    out = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            out[".".join(parts)] = path
    return out


MODULES = modules()


def imports(path: Path, name: str) -> set[str]:
    """Our modules that ``path`` imports anywhere in its body (module level or in a function)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    tree = ast.parse(path.read_text())
    typing_only = {  # `if TYPE_CHECKING:` blocks are never executed
        id(n) for block in ast.walk(tree)
        if isinstance(block, ast.If) and ast.unparse(block.test).endswith("TYPE_CHECKING")
        for stmt in block.body for n in ast.walk(stmt)
    }
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1] + ([base] if base else []))
            targets = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in MODULES else base for alias in node.names]
        else:
            continue
        found |= {t for t in targets if t in MODULES and t != name}
    return found


def test_the_import_graph_has_no_cycle():
    graph = {name: imports(path, name) for name, path in MODULES.items()}
    state: dict[str, int] = {}  # 1 = on the current path, 2 = done
    cycles = []

    def visit(node, trail):
        state[node] = 1
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                cycles.append(trail[trail.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt, trail + [nxt])
        state[node] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
    assert not cycles, "import cycles:\n" + "\n".join(" -> ".join(c) for c in cycles)
    assert len(graph) > 40 and sum(map(len, graph.values())) > 80  # the walk saw the code


def test_operators_import_nothing_from_the_algorithms():
    for name, path in MODULES.items():
        if name.startswith("rlns.operators"):
            assert not {m for m in imports(path, name) if m.startswith("rlns.algorithms")}, name


# One interpreter (python -c) loads the third-party packages, then forks a child per module
# that imports that module alone: each child starts with none of rlns/ or runners/ loaded,
# so it sees the import order that module gets on its own, as a fresh interpreter would
# (about 0.2 s per module instead of 1-2 s for a cold start each).
ISOLATED_IMPORTS = """
import importlib, os, sys, traceback
import matplotlib; matplotlib.use("Agg")
for heavy in ("numpy", "scipy.spatial", "scipy.optimize", "scipy.stats", "numba", "pandas", "pyarrow.parquet",
              "pyarrow.dataset", "hydra", "omegaconf", "rich.console", "rich.progress", "matplotlib.pyplot", "pinocchio", "yaml"):
    importlib.import_module(heavy)
assert not [m for m in sys.modules if m.split(".")[0] in ("rlns", "runners")]
failed = 0
for name in sys.argv[1:]:
    pid = os.fork()
    if pid == 0:
        try:
            importlib.import_module(name)
        except BaseException:
            print(f"--- {name}", file=sys.stderr); traceback.print_exc(limit=-3)
            os._exit(1)
        os._exit(0)
    failed += os.waitpid(pid, 0)[1] != 0
sys.exit(1 if failed else 0)
"""


def test_every_module_imports_alone():
    out = subprocess.run(
        [sys.executable, "-c", ISOLATED_IMPORTS, *sorted(MODULES)], capture_output=True, text=True, cwd=ROOT
    )
    assert out.returncode == 0, "modules that fail to import on their own:\n" + out.stderr[-4000:]
