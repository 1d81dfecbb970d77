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
