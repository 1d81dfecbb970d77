"""The README's quick-start example prints what the README shows (message, success,
saturation, probes, nfev): the front page stays true when find_optima's rules change."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"
FIELDS = ("message", "success", "confirmed", "saturated", "unpolished", "probe_found", "nfev", "nit", "probes", "runs", "algorithm", "reached", "best_reached", "replicates")


def _blocks(text: str, kind: str) -> list[str]:
    return re.findall(rf"```{kind}\n(.*?)```", text, flags=re.S)


def _fields(printed: str) -> dict[str, str]:
    pairs = (re.match(r"\s*(\w+): (.*)", line) for line in printed.splitlines())
    return {m.group(1): m.group(2).strip() for m in pairs if m and m.group(1) in FIELDS}


def test_the_quick_start_prints_what_the_readme_shows():
    text = README.read_text()
    code = next(b for b in _blocks(text, "python") if "find_optima(himmelblau" in b)
    shown = next(b for b in _blocks(text, "text") if "global minima found" in b)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    expected, got = _fields(shown), _fields(out.getvalue())
    assert set(expected) == set(FIELDS)
    assert got == expected
