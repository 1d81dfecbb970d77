"""The figures ``rlns-analyze RESULTS`` draws beside its tables (PNG and SVG, docs/results.md).

- ``<folder>.peak_ratio.{png,svg}``: the peak ratio (PR, found optima over the known
  global optima, averaged over the runs) per problem, one bar per algorithm (the table's
  column label), one panel per accuracy level: the five CEC 2013 levels (their counts,
  ``cec2013_found_*``) where the rows have them, else the run's own accuracy (``found``).
- ``<folder>.convergence.{png,svg}``: per problem, the best value and the optima found
  against the evaluations, median and quartiles over the seeds of each algorithm, from the
  history stored in every row (``history_best``, ``history_found``: one entry per
  iteration). A row keeps its total evaluations, not those of each iteration: iteration
  ``i`` of ``L`` is drawn at ``evaluations * (i + 1) / L``, exact for the algorithms of a
  constant population and the evaluation spread of the others' iterations otherwise.
"""

from __future__ import annotations

import io

import numpy as np
import pandas as pd

from rlns.report.analysis import LEVELS, _problem_key

GRID = np.linspace(0.0, 1.0, 101)  # the share of a run's evaluations the medians are taken at


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, plt) -> dict[str, bytes]:
    out = {}
    for kind in ("png", "svg"):
        buffer = io.BytesIO()
        with plt.rc_context({"svg.fonttype": "none"}):  # the SVG's text stays text (searchable, editable)
            fig.savefig(buffer, format=kind, dpi=110)
        out[kind] = buffer.getvalue()
    plt.close(fig)
    return out


def peak_ratio(runs: pd.DataFrame, labels: pd.Series) -> dict[str, bytes]:
    """The peak-ratio figure's bytes by format; ``labels``: each row's algorithm label."""
    plt = _pyplot()
    levels = [c for c in (f"cec2013_found_{level}" for level in LEVELS) if c in runs and runs[c].notna().any()]
    panels = [(f"accuracy {c.removeprefix('cec2013_found_')}", c) for c in levels] or [("at the runs' accuracy", "found")]
    problems = sorted(runs["problem"].unique(), key=_problem_key)
    algorithms = list(dict.fromkeys(labels))
    fig, axes = plt.subplots(len(panels), 1, figsize=(max(6, 0.5 * len(problems) * max(1, len(algorithms) / 2) + 2), 1.7 * len(panels) + 1),
                             squeeze=False, sharex=True, layout="constrained")  # fmt: skip
    width = 0.8 / len(algorithms)
    for ax, (title, column) in zip(axes[:, 0], panels):
        pr = (runs[column] / runs["n_global"]).groupby([labels, runs["problem"]]).mean()
        for j, algorithm in enumerate(algorithms):
            values = [pr.get((algorithm, p), np.nan) for p in problems]
            ax.bar(np.arange(len(problems)) + (j - (len(algorithms) - 1) / 2) * width, values, width, label=algorithm)
        ax.set_ylim(0, 1.05)
        ax.set_ylabel("peak ratio")
        ax.set_title(title, fontsize=9)
    axes[-1, 0].set_xticks(range(len(problems)), [p.removeprefix("cec2013_") for p in problems], rotation=45, ha="right", fontsize=8)
    axes[0, 0].legend(fontsize=7, ncols=min(4, len(algorithms)), loc="lower left")
    fig.suptitle("Peak ratio per problem (mean over runs)", fontsize=10)
    return _save(fig, plt)


def _quartiles(rows: pd.DataFrame, column: str) -> np.ndarray | None:
    """(3, len(GRID)): the 25/50/75 % quartiles over the rows of ``column``'s history, each
    run's history taken at the shares GRID of its evaluations (last value held)."""
    curves = []
    for history in rows[column]:
        h = np.asarray(history, dtype=float)
        if len(h) == 0:
            continue
        at = np.minimum((GRID * len(h)).astype(int), len(h) - 1)
        curves.append(h[at])
    return np.percentile(np.array(curves), [25, 50, 75], axis=0) if curves else None


def convergence(runs: pd.DataFrame, labels: pd.Series) -> dict[str, bytes]:
    """The convergence figure's bytes by format (``runs`` with ``history_best`` and
    ``history_found``; ``labels``: each row's algorithm label)."""
    plt = _pyplot()
    problems = sorted(runs["problem"].unique(), key=_problem_key)
    found = "history_found" in runs and any(len(h) for h in runs["history_found"])
    fig, axes = plt.subplots(2 if found else 1, len(problems), figsize=(3.2 * len(problems) + 1, 5.6 if found else 3.0),
                             squeeze=False, layout="constrained")  # fmt: skip
    for i, problem in enumerate(problems):
        rows = runs[runs["problem"] == problem]
        for algorithm, g in rows.groupby(labels[rows.index], sort=False):
            x = GRID * float(g["evaluations"].median())
            for row, column in enumerate(["history_best", "history_found"][: 2 if found else 1]):
                q = _quartiles(g, column)
                if q is None:
                    continue
                ax = axes[row, i]
                (line,) = ax.plot(x, q[1], label=f"{algorithm} ({len(g)} runs)", linewidth=1.2)
                ax.fill_between(x, q[0], q[2], color=line.get_color(), alpha=0.2, linewidth=0)
        axes[0, i].set_title(problem, fontsize=9)
        axes[0, i].set_ylabel("best value (minimised)")
        if found:
            axes[1, i].set_ylabel("optima found")
        axes[-1, i].set_xlabel("evaluations")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Convergence: median and quartiles over seeds", fontsize=10)
    return _save(fig, plt)


def figure_files(runs: pd.DataFrame, labels: pd.Series, stem: str) -> dict[str, bytes]:
    """``{stem}.peak_ratio.png`` ... : every figure's file name and bytes."""
    out = {}
    for name, draw in (("peak_ratio", peak_ratio), ("convergence", convergence)):
        for kind, content in draw(runs, labels).items():
            out[f"{stem}.{name}.{kind}"] = content
    return out
