"""The paper's figure kinds, drawn from the rows of its experiments (``make reproduce-tables``
through runners/figures.py, and ``rlns-analyze`` where a folder holds those rows):

- ``fig4_convergence``: best value minus f* (log scale, accuracy 0.1 dashed, values below
  1e-8 drawn on a labelled 1e-8 floor) and optima found against iteration (mean over seeds)
  on F1, F3, F8, F9, per algorithm (paper Fig. 4);
- ``fig5_boxplots`` / ``fig6_boxplots``: global optima found per run on F1-F6 / F7-F10
  (paper Figs. 5-6);
- ``fig7_snapshots``: SSA-RLNS positions on the 2-D F4 at several iterations (Fig. 7), from a
  seeded run of its own (the rows keep no intermediate populations).

The cells drawn are ``cells``: ``{(column label, problem): cfg_hash}``, the columns of the
paper's Tables 5-6 (its three hybrids and four rivals on CEC 2015 F1-F10).
:func:`paper_cells` finds them among a folder's rows; the reproduction passes the hashes of
the cells it ran. matplotlib is imported inside the functions (``rlns-analyze --help`` stays
light).
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd

from rlns import catalogue
from rlns.report.analysis import run_parameters
from rlns.report.figures import _pyplot, _save

PAPER_ALGORITHMS = ("ssa_rlns", "pso_rlns", "eo_rlns", "cde", "clpso", "cnmm", "wsa_ic")  # Tables 5-6, in order
PAPER_PROBLEMS = [f"cec2015_f{i}" for i in range(1, 11)]
CONVERGENCE_PROBLEMS = ["cec2015_f1", "cec2015_f3", "cec2015_f8", "cec2015_f9"]
BOXPLOT_PROBLEMS = {"fig5_boxplots": PAPER_PROBLEMS[:6], "fig6_boxplots": PAPER_PROBLEMS[6:]}
SNAPSHOT_ITERATIONS = (1, 5, 10, 20, 40, 80)
FLOOR = 1e-8  # fig. 4 plots max(best - f*, FLOOR): a log axis cannot show 0


def _defaults(algorithm: str) -> dict[str, object]:
    """The algorithm's default parameters as a row's config flattens them (``algorithm.x``)."""
    return {f"algorithm.{k}": json.dumps(v) if isinstance(v, (list, dict)) else v
            for k, v in catalogue.defaults(catalogue.algorithm_class(algorithm)).items()}  # fmt: skip


def paper_cells(runs: pd.DataFrame) -> dict[tuple[str, str], str]:
    """The Tables 5-6 cells among ``runs`` (columns problem, algorithm, cfg_hash, config):
    for each of the paper's algorithms on each CEC 2015 problem, its one cell, or among
    several (Tables 7-9's variants share the folder) the one run at the algorithm's default
    parameters. Empty where the rows hold none of the paper's experiments."""
    cells = {}
    rows = runs[runs["algorithm"].isin(PAPER_ALGORITHMS) & runs["problem"].isin(PAPER_PROBLEMS)]
    for (algorithm, problem), g in rows.groupby(["algorithm", "problem"], sort=False):
        hashes = list(dict.fromkeys(g["cfg_hash"]))
        if len(hashes) > 1:
            defaults = _defaults(algorithm)
            configs = g.drop_duplicates("cfg_hash").set_index("cfg_hash")["config"]
            hashes = [h for h in hashes
                      if all(v == defaults[k] for k, v in run_parameters(configs[h]).items() if k in defaults)]  # fmt: skip
        if len(hashes) == 1:
            cells[(catalogue.display_name(algorithm), problem)] = hashes[0]
    order = [catalogue.display_name(a) for a in PAPER_ALGORITHMS]
    return dict(sorted(cells.items(), key=lambda item: (order.index(item[0][0]), PAPER_PROBLEMS.index(item[0][1]))))


def boxplots(runs: pd.DataFrame, cells: dict[tuple[str, str], str]) -> dict[str, object]:
    """Figs. 5-6 by name, each where ``cells`` has one on its problems (a panel without a
    cell says so): ``runs`` with problem, cfg_hash, found."""
    from matplotlib.ticker import MaxNLocator

    plt = _pyplot()
    figures = {}
    for name, problems in BOXPLOT_PROBLEMS.items():
        if not {p for _, p in cells} & set(problems):
            continue
        fig, axes = plt.subplots(2, (len(problems) + 1) // 2, figsize=(4 * ((len(problems) + 1) // 2), 7), squeeze=False)
        for ax, problem in zip(axes.ravel(), problems):
            labels = sorted({label for label, p in cells if p == problem}, key=list(dict.fromkeys(lab for lab, _ in cells)).index)
            data = [runs[(runs.problem == problem) & (runs.cfg_hash == cells[(label, problem)])].found.to_numpy(float) for label in labels]
            if not labels:
                ax.text(0.5, 0.5, "no runs", ha="center", va="center", transform=ax.transAxes, color="grey")
                ax.set_xticks([])
            else:
                ax.boxplot([d if len(d) else [np.nan] for d in data], tick_labels=labels)
            ax.set_title("F" + problem.rsplit("f", 1)[1])
            ax.set_ylabel("global optima found")
            ax.yaxis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1))  # a count
            ax.tick_params(axis="x", rotation=60)
        fig.tight_layout()
        figures[name] = fig
    return figures


def convergence(runs: pd.DataFrame, cells: dict[tuple[str, str], str]):
    """Fig. 4: ``runs`` with problem, cfg_hash, history_best, history_found."""
    from matplotlib.ticker import MaxNLocator

    plt = _pyplot()
    fig, axes = plt.subplots(2, 4, figsize=(18, 7))
    for j, problem in enumerate(CONVERGENCE_PROBLEMS):
        f_star = catalogue.get_problem(problem).f_star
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
    return fig


def snapshots(population: int, seed: int = 0):
    """Fig. 7: a seeded SSA-RLNS run of ``population`` on F4, its positions at SNAPSHOT_ITERATIONS."""
    from rlns.optimize import minimize

    plt = _pyplot()
    problem = catalogue.get_problem("cec2015_f4")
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
    return fig


def paper_figures(runs: pd.DataFrame, cells: dict[tuple[str, str], str], population: int | None) -> dict[str, object]:
    """Every paper figure ``cells`` has rows for, by name: Figs. 5-6 and 4 (a cell on their
    problems), Fig. 7 (``population`` not None)."""
    figures = boxplots(runs, cells)
    if {p for _, p in cells} & set(CONVERGENCE_PROBLEMS):
        figures["fig4_convergence"] = convergence(runs, cells)
    if population is not None:
        figures["fig7_snapshots"] = snapshots(population)
    return figures


def save_png(fig, path) -> None:
    """The reproduction's file: PNG at 110 dpi."""
    fig.savefig(path, dpi=110)
    _pyplot().close(fig)


def paper_figure_files(runs: pd.DataFrame, stem: str) -> dict[str, bytes]:
    """``{stem}.fig5_boxplots.png`` ... (PNG and SVG) of the Tables 5-6 cells among ``runs``
    (columns problem, algorithm, cfg_hash, config, population, found, history_best,
    history_found); Fig. 7 at the population of SSA-RLNS's F4 cell. Empty without such cells."""
    cells = paper_cells(runs)
    if not cells:
        return {}
    f4 = cells.get((catalogue.display_name("ssa_rlns"), "cec2015_f4"))
    population = int(runs.loc[runs.cfg_hash == f4, "population"].iloc[0]) if f4 else None
    out = {}
    for name, fig in paper_figures(runs, cells, population).items():
        for kind, content in _save(fig, _pyplot()).items():
            out[f"{stem}.{name}.{kind}"] = content
    return out
