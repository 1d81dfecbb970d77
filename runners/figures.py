"""The paper's figures written by ``make reproduce-tables``: ``fig4_convergence.png``,
``fig5_boxplots.png``, ``fig6_boxplots.png``, ``fig7_snapshots.png``, drawn by
:mod:`rlns.report.paper_figures` (which ``rlns-analyze`` draws them with too) from the
cells the reproduction ran, found by hash.
"""

from __future__ import annotations

from pathlib import Path

from rlns.report.analysis import load_runs
from rlns.report.paper_figures import paper_figures, save_png
from runners.paper import CEC, HYBRIDS_AND_RIVALS, cell_hash


def _default_cells(scale: str) -> dict[tuple[str, str], str]:
    return {
        (label, problem): cell_hash("tables5_6", scale, [f"problem={problem}", f"algorithm={algorithm}"])[0]
        for label, algorithm in HYBRIDS_AND_RIVALS.items()
        for problem in CEC
    }


def make_figures(results: Path, out: Path, scale: str, console) -> None:
    out.mkdir(parents=True, exist_ok=True)
    runs, _ = load_runs(results, ["problem", "cfg_hash", "found", "history_best", "history_found"])
    figures = paper_figures(runs, _default_cells(scale), population=1000 if scale == "paper" else 200)
    for name in ("fig5_boxplots", "fig6_boxplots", "fig4_convergence", "fig7_snapshots"):
        save_png(figures[name], out / f"{name}.png")
        console.print(f"wrote {out / name}.png")
