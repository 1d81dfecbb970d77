"""Rendering of result tables for the terminal (rich), markdown and CSV."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from rich.markup import escape
from rich.table import Table

if TYPE_CHECKING:
    import pandas as pd


def cell_table(rows: list[dict], title: str) -> Table:
    """Per-seed rows of one cell (the summary line beside it: :func:`cell_summary`)."""
    table = Table(title=title)
    rows = sorted(rows, key=lambda r: r["seed"])
    ik = bool(rows) and rows[0].get("ik_raw_count") is not None
    for col in ("seed", *(("raw", "refined") if ik else ("found",)), "runtime [s]", "evaluations", "non-finite"):
        table.add_column(col, justify="right", no_wrap=True)
    for r in rows:
        found = (str(r["ik_raw_count"]), str(r["ik_refined_count"])) if ik else ("-" if r["found"] is None else f"{r['found']}/{r['n_global']}",)
        table.add_row(str(r["seed"]), *found, f"{r['runtime_s']:.2f}", str(r["evaluations"]), str(r["nonfinite_evaluations"]))
    return table


def cell_summary(rows: list[dict]) -> str:
    """The summary line of one cell (peak ratio, success rate, ANOF; for IK cells, which
    have no known optima, the raw and refined solution counts), or ``""``. Printed with
    ``soft_wrap``: a figure is never cut by a line break, whatever the terminal."""
    if not rows:
        return ""
    runtime = f"mean run time {np.mean([r['runtime_s'] for r in rows]):.2f} s"
    if rows[0].get("ik_raw_count") is not None:
        raw, refined = (np.array([r[k] for r in rows], dtype=float) for k in ("ik_raw_count", "ik_refined_count"))
        return (
            f"runs {len(rows)}  raw solutions {raw.mean():.2f} +- {raw.std():.2f}  "
            f"refined {refined.mean():.2f} +- {refined.std():.2f}  {runtime}"
        )
    if rows[0]["found"] is None:
        return f"runs {len(rows)}  {runtime}"
    found = np.array([r["found"] for r in rows], dtype=float)
    n_global = rows[0]["n_global"]
    return (
        f"runs {len(rows)}  PeakRatio {found.sum() / (n_global * len(rows)):.4f}  "
        f"SuccessRate {np.mean(found >= n_global):.4f}  ANOF {found.mean():.4f}  {runtime}"
    )


MINIMA_SHOWN = 10  # the best minima rlns-run lists for a problem without known optima
MINIMA_RADIUS_SHARE = 0.01  # two points closer than this x the box diagonal are one minimum (as find_optima's default)


def minima_lines(rows: list[dict], lower: np.ndarray, upper: np.ndarray) -> list[str]:
    """The minima the runs found, for a problem without known optima: the final populations
    of all ``rows`` pooled and merged best first (rlns.niches.seed_merge, radius 1 % of the
    box diagonal), the best MINIMA_SHOWN, each with its value and how many runs hold it."""
    from rlns.niches import seed_merge

    X = [np.asarray(r["final_X"], dtype=float).reshape(-1, int(r["dim"])) for r in rows]
    f = [np.asarray(r["final_f"], dtype=float) for r in rows]
    run = np.concatenate([np.full(len(fi), i) for i, fi in enumerate(f)]) if f else np.empty(0, int)
    X, f = (np.concatenate(X), np.concatenate(f)) if X else (np.empty((0, len(lower))), np.empty(0))
    finite = np.isfinite(f)
    X, f, run = X[finite], f[finite], run[finite]
    if not len(f):
        return []
    radius = MINIMA_RADIUS_SHARE * float(np.linalg.norm(np.asarray(upper, dtype=float) - np.asarray(lower, dtype=float)))
    seeds = seed_merge(X, f, radius)
    lines = [f"minima found: {len(seeds)} distinct in the final populations of {len(rows)} run{'s' if len(rows) > 1 else ''} "
             f"(merged within {radius:.3g}), best first" + (f"; the best {MINIMA_SHOWN}" if len(seeds) > MINIMA_SHOWN else "")]  # fmt: skip
    for i in seeds[:MINIMA_SHOWN]:
        holders = len(set(run[np.linalg.norm(X - X[i], axis=1) <= radius]))
        point = ", ".join(f"{v:.6g}" for v in X[i])
        lines.append(f"  f = {f[i]:.10g}  at [{point}]  ({holders} of {len(rows)} runs)")
    return lines


def frame_table(df: pd.DataFrame, title: str) -> Table:
    table = Table(title=title)
    flat = df.reset_index()
    for col in flat.columns:
        table.add_column(escape(str(col)), justify="left" if flat[col].dtype == object else "right")
    last = None
    for _, row in flat.iterrows():
        cells = []
        for col in flat.columns:
            v = row[col]
            if col == flat.columns[0]:
                cells.append("" if v == last else escape(str(v)))
                last = v
            elif isinstance(v, float):
                cells.append("" if np.isnan(v) else f"{v:.4f}")
            else:
                cells.append(escape(str(v)))
        table.add_row(*cells)
    return table


def to_markdown(df: pd.DataFrame, header: str = "") -> str:
    flat = df.reset_index()
    lines = [header, ""] if header else []
    lines.append("| " + " | ".join(map(str, flat.columns)) + " |")
    lines.append("|" + "---|" * len(flat.columns))
    for _, row in flat.iterrows():
        cells = [("" if np.isnan(v) else f"{v:.4f}") if isinstance(v, float) else str(v) for v in row]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
