"""One-token mutants of a module, each run against the given test files; prints survivors
(issue 41's mutation check, outside CI; what survived is listed in the closing note).

python -m runners.mutants MODULE.py [--only FUNC ...] [--limit N] -- TEST ...
Mutations (ast): comparison flips (< <=, > >=, == !=, in / not in, is / is not), + -, * /,
and / or, integer constants +1 and -1, True / False. The module file is rewritten in place
for each mutant (restored in finally) and the tests run with -x -q -p no:cacheprovider.
"""
import argparse
import ast
import copy
import subprocess
import sys
import time
from pathlib import Path

SWAP = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt, ast.Eq: ast.NotEq, ast.NotEq: ast.Eq,
        ast.In: ast.NotIn, ast.NotIn: ast.In, ast.Is: ast.IsNot, ast.IsNot: ast.Is,
        ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult, ast.And: ast.Or, ast.Or: ast.And}


def sites(tree, only):
    """(node path index, kind, description) of every mutable token, in functions named ``only`` if given."""
    out = []
    funcs = [n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]
    scope = [f for f in funcs if not only or f.name in only] if only else [tree]
    seen = set()
    for root in scope:
        for node in ast.walk(root):
            if id(node) in seen:
                continue
            seen.add(id(node))
            if isinstance(node, ast.Compare):
                for i, op in enumerate(node.ops):
                    if type(op) in SWAP:
                        out.append((node, ("cmp", i)))
            elif isinstance(node, (ast.BinOp, ast.AugAssign)) and type(node.op) in SWAP:
                out.append((node, ("op",)))
            elif isinstance(node, ast.BoolOp):
                out.append((node, ("bool",)))
            elif isinstance(node, ast.Constant) and type(node.value) is int:
                out.extend([(node, ("int", 1)), (node, ("int", -1))])
            elif isinstance(node, ast.Constant) and type(node.value) is bool:
                out.append((node, ("not",)))
    return out


def apply(node, kind):
    saved = copy.copy(node.__dict__)
    if kind[0] == "cmp":
        node.ops = list(node.ops)
        node.ops[kind[1]] = SWAP[type(node.ops[kind[1]])]()
    elif kind[0] in ("op", "bool"):
        node.op = SWAP[type(node.op)]()
    elif kind[0] == "int":
        node.value = node.value + kind[1]
    elif kind[0] == "not":
        node.value = not node.value
    return saved


def main():
    argv = sys.argv[1:]
    split = argv.index("--")
    p = argparse.ArgumentParser()
    p.add_argument("module")
    p.add_argument("--only", nargs="*", default=())
    p.add_argument("--limit", type=int, default=0)
    p.add_argument("--timeout", type=int, default=300)
    a = p.parse_args(argv[:split])
    tests = argv[split + 1:]
    path = Path(a.module)
    original = path.read_text()
    tree = ast.parse(original)
    found = sites(tree, set(a.only))
    if a.limit:
        found = found[:a.limit]
    base_src = ast.unparse(tree)
    survivors = []
    try:
        for n, (node, kind) in enumerate(found):
            saved = apply(node, kind)
            src = ast.unparse(tree)
            node.__dict__.clear()
            node.__dict__.update(saved)
            if src == base_src:
                continue
            line = getattr(node, "lineno", "?")
            # the mutant is the unparsed tree: line numbers shift, the original line is reported
            path.write_text(src)
            t = time.time()
            try:
                r = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests],
                                   capture_output=True, text=True, timeout=a.timeout)
                killed = r.returncode != 0
            except subprocess.TimeoutExpired:
                killed = True
            seg = original.splitlines()[line - 1].strip() if isinstance(line, int) else ""
            status = "killed" if killed else "SURVIVED"
            print(f"{n + 1}/{len(found)} {status} line {line} {kind} ({time.time() - t:.0f} s): {seg}", flush=True)
            if not killed:
                survivors.append((line, kind, seg))
    finally:
        path.write_text(original)
    print(f"\n{len(survivors)} survivors of {len(found)}")
    for s in survivors:
        print("  line", *s)


if __name__ == "__main__":
    main()
