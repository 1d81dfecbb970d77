"""Which platforms (rlns.run.platform) the rows of a table or a cell come from.

Rows of one cell made on two platforms are pooled (a resume on another machine reuses the
finished runs: they are statistically the same experiment), but never presented as one
bit-reproducible cell without saying so: every table states its platforms, and
:func:`platform_mixes` names each cell that pools several (docs/reproducibility.md).
Rows written before the platform was recorded count as the platform ``unrecorded``.
"""

from __future__ import annotations

import pandas as pd

UNRECORDED = "unrecorded"
COLUMNS = ["platform", "platform_cpu", "platform_simd", "platform_blas", "platform_portable"]


def platform_ids(runs: pd.DataFrame) -> pd.Series:
    """Each row's platform digest, ``unrecorded`` for rows without one."""
    if "platform" not in runs:
        return pd.Series(UNRECORDED, index=runs.index)
    return runs["platform"].fillna(UNRECORDED).astype(str)


def describe_platforms(runs: pd.DataFrame) -> str:
    """``platforms: 1c345ead01 (AMD EPYC (x86_64), numpy X86_V2+X86_V3, OpenBLAS ... ; 40 runs)``."""
    ids = platform_ids(runs)
    parts = []
    for pid, rows in runs.groupby(ids, sort=True):
        if pid == UNRECORDED:
            parts.append(f"{UNRECORDED} ({len(rows)} runs written, or exported, before the platform was kept)")
            continue
        first = rows.iloc[0]
        mode = "portable" if bool(first.get("platform_portable")) else "native"
        parts.append(
            f"{pid} ({first.get('platform_cpu')}, {mode}, numpy {first.get('platform_simd')}, "
            f"{first.get('platform_blas')}; {len(rows)} runs)"
        )
    several = " -- rows of several platforms: statistically comparable, not bit-reproducible as one" if len(parts) > 1 else ""
    return "platforms: " + "; ".join(parts) + several


def cell_platforms(g: pd.DataFrame) -> str:
    """The platform digests of one cell's rows, ``;``-joined (a summary column)."""
    return ";".join(sorted(set(platform_ids(g))))


def platform_mixes(runs: pd.DataFrame, cell: list[str]) -> list[str]:
    """One line per cell (grouped by ``cell``) whose rows come from several platforms."""
    ids = platform_ids(runs)
    messages = []
    for key, g in runs.assign(_platform=ids).groupby(cell, sort=False):
        counts = g["_platform"].value_counts().sort_index()
        if len(counts) > 1:
            name = " ".join(f"{k}={v}" for k, v in zip(cell, key if isinstance(key, tuple) else (key,)))
            messages.append(f"{name} pools runs of {len(counts)} platforms: " + ", ".join(f"{p} ({n} runs)" for p, n in counts.items()))
    return messages


def platform_table(runs: pd.DataFrame, by: str = "entry") -> list[str]:
    """A markdown table of the platforms each ``by`` group's rows come from: digest, numpy's
    SIMD level and the number of runs (``unrecorded``: rows without the platform)."""
    ids = platform_ids(runs)
    simd = runs["platform_simd"] if "platform_simd" in runs else pd.Series(None, index=runs.index)
    lines = [f"| {by} | platform | numpy SIMD level | runs |", "|---|---|---|---|"]
    for (group, pid), g in runs.assign(_platform=ids).groupby([by, "_platform"], sort=False):
        level = "" if pid == UNRECORDED else str(simd[g.index].dropna().iloc[0]) if simd[g.index].notna().any() else ""
        lines.append(f"| {group} | {pid} | {level} | {len(g)} |")
    return lines
