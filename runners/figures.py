"""The paper's figures regenerated with matplotlib (written by ``make reproduce-tables``):

- ``fig4_convergence.png``: best value minus f* (log scale, accuracy 0.1 dashed, values below
  1e-8 drawn on a labelled 1e-8 floor) and optima found against iteration (mean over seeds)
  on F1, F3, F8, F9, per algorithm (paper Fig. 4);
- ``fig5_boxplots.png`` / ``fig6_boxplots.png``: global optima found per run on F1-F6 /
  F7-F10 (paper Figs. 5-6);
- ``fig7_snapshots.png``: SSA-RLNS positions on the 2-D F4 at several iterations (Fig. 7).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from rlns import catalogue  # noqa: E402
from rlns.report.analysis import load_runs  # noqa: E402
from rlns.optimize import minimize  # noqa: E402
from rlns.catalogue import get_problem  # noqa: E402
from runners.paper import CEC, HYBRIDS_AND_RIVALS, cell_hash  # noqa: E402

SNAPSHOT_ITERATIONS = (1, 5, 10, 20, 40, 80)
FLOOR = 1e-8  # fig. 4 plots max(best - f*, FLOOR): a log axis cannot show 0


def _default_cells(scale: str) -> dict[tuple[str, str], str]:
    return {
        (label, problem): cell_hash("tables5_6", scale, [f"problem={problem}", f"algorithm={algorithm}"])[0]
        for label, algorithm in HYBRIDS_AND_RIVALS.items()
        for problem in CEC
    }


def boxplots(runs, cells, out: Path) -> list[Path]:
    paths = []
    for name, problems in (("fig5_boxplots.png", [f"cec2015_f{i}" for i in range(1, 7)]), ("fig6_boxplots.png", [f"cec2015_f{i}" for i in range(7, 11)])):
        fig, axes = plt.subplots(2, (len(problems) + 1) // 2, figsize=(4 * ((len(problems) + 1) // 2), 7), squeeze=False)
        for ax, problem in zip(axes.ravel(), problems):
            labels = sorted({label for label, p in cells if p == problem}, key=list(dict.fromkeys(lab for lab, _ in cells)).index)
            data = [runs[(runs.problem == problem) & (runs.cfg_hash == cells[(label, problem)])].found.to_numpy(float) for label in labels]
            ax.boxplot([d if len(d) else [np.nan] for d in data], tick_labels=labels)
            ax.set_title("F" + problem.rsplit("f", 1)[1])
            ax.set_ylabel("global optima found")
            ax.yaxis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1))  # a count
            ax.tick_params(axis="x", rotation=60)
        fig.tight_layout()
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
        paths.append(out / name)
    return paths


def convergence(results: Path, cells, out: Path) -> Path:
    runs, _ = load_runs(results, ["problem", "cfg_hash", "history_best", "history_found"])
    problems = ["cec2015_f1", "cec2015_f3", "cec2015_f8", "cec2015_f9"]
    fig, axes = plt.subplots(2, 4, figsize=(18, 7))
    for j, problem in enumerate(problems):
        f_star = get_problem(problem).f_star
        for (label, p), h in cells.items():
            if p != problem:
                continue
            g = runs[(runs.problem == problem) & (runs.cfg_hash == h)]
            if not len(g):
                continue
            best = np.maximum(np.mean(np.stack(g.history_best.to_list()), axis=0) - f_star, FLOOR)
            found = np.mean(np.stack(g.history_found.to_list()), axis=0)
            axes[0, j].plot(np.arange(1, len(best) + 1), best, label=label)
            axes[1, j].plot(np.arange(1, len(found) + 1), found, label=label)
        axes[0, j].set_title("F" + problem.rsplit("f", 1)[1])
        axes[0, j].set_yscale("log")
        axes[0, j].axhline(0.1, color="grey", lw=0.8, ls="--")  # the accuracy level
        axes[0, j].axhline(FLOOR, color="grey", lw=0.8, ls=":")
        axes[0, j].annotate(f"floor {FLOOR:g}: at or below", (0.98, FLOOR), xycoords=("axes fraction", "data"),
                            ha="right", va="bottom", fontsize=7, color="grey")
        axes[0, j].annotate("accuracy 0.1", (0.98, 0.1), xycoords=("axes fraction", "data"), ha="right", va="bottom", fontsize=7, color="grey")
        axes[0, j].set_ylim(bottom=FLOOR / 3)
        axes[0, j].set_ylabel(f"best value - f* (mean over seeds, floor {FLOOR:g})")
        axes[1, j].set_ylabel("global optima found (mean)")
        lo, hi = axes[1, j].get_ylim()
        axes[1, j].set_ylim(lo, max(hi, 1.05))  # a count: show at least the ticks 0 and 1
        axes[1, j].yaxis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1))
        axes[1, j].set_xlabel("iteration")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "fig4_convergence.png", dpi=110)
    plt.close(fig)
    return out / "fig4_convergence.png"


def snapshots(out: Path, population: int, seed: int = 0) -> Path:
    problem = get_problem("cec2015_f4")
    frames = {}

    def observe(state):
        if state.iteration in SNAPSHOT_ITERATIONS:
            frames[state.iteration] = state.X.copy()
        return {}

    minimize(catalogue.get_algorithm("ssa_rlns"), problem, population=population, iterations=max(SNAPSHOT_ITERATIONS), seed=seed, observe=observe)
    fig, axes = plt.subplots(2, 3, figsize=(13, 8.5))
    for ax, (it, X) in zip(axes.ravel(), sorted(frames.items())):
        ax.scatter(X[:, 0], X[:, 1], s=3, alpha=0.6, label=f"population ({len(X)})")
        ax.scatter(*problem.global_optima.T, marker="x", color="red", s=25, label="global optima")
        if it == SNAPSHOT_ITERATIONS[0]:  # the whole box first, then a zoom on the optima
            lo, hi = problem.lower, problem.upper
        else:
            pad = 0.25 * np.ptp(problem.global_optima, axis=0)
            lo, hi = problem.global_optima.min(0) - pad, problem.global_optima.max(0) + pad
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_title(f"SSA-RLNS on F4, iteration {it}" + ("" if it == SNAPSHOT_ITERATIONS[0] else " (zoom)"))
    axes[0, 0].legend(loc="upper right", fontsize=8, markerscale=3, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(out / "fig7_snapshots.png", dpi=110)
    plt.close(fig)
    return out / "fig7_snapshots.png"


def make_figures(results: Path, out: Path, scale: str, console) -> None:
    out.mkdir(parents=True, exist_ok=True)
    runs, _ = load_runs(results, ["problem", "cfg_hash", "found"])
    cells = _default_cells(scale)
    written = [*boxplots(runs, cells, out), convergence(results, cells, out)]
    written.append(snapshots(out, population=1000 if scale == "paper" else 200))
    for path in written:
        console.print(f"wrote {path}")
