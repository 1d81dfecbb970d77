"""``rlns-analyze RESULTS --export ioh``: the runs in the IOHprofiler format, the layout the
``ioh`` package's ``Analyzer`` logger writes (ioh 0.4.2) and IOHanalyzer reads.

Under ``<folder>.ioh/``, one folder per algorithm (its table label) holding, per problem, the
meta-file ``IOHprofiler_f<id>_<name>.json`` (suite, function id and name, ``maximization``
false, the algorithm, and per dimension its ``.dat`` file and runs: instance, evaluations,
best value) and ``data_f<id>_<name>/IOHprofiler_f<id>_DIM<dim>.dat``: per run a header line
``evaluations raw_y``, then one line per improvement of the best value.

Values are the raw best value (the problems are minimised, as the rows store them) from the
row's ``history_best`` (one entry per iteration). A row keeps its total evaluations, not
those of each iteration: iteration ``i`` of ``L`` is put at ``evaluations * (i + 1) // L``
(as rlns.report.figures draws it), and the last line is at the run's total evaluations. A
row without a finite history value gets one line, its total evaluations and its best
finite final value; a row with neither is left out (counted). Function ids: the problem's number (``cec2013_f6`` -> 6),
else its 1-based place among the folder's problems in sorted order; suite: the name's prefix
(``cec2013``) or ``rlns``; instance 1 (each problem here has one data instance).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd

from rlns.report.analysis import _problem_key
from rlns.run.results import write_atomic

COLUMNS = ["problem", "dim", "seed", "evaluations", "history_best", "final_X", "final_f"]
IOH_VERSION = "0.4.2"  # the ioh logger whose layout is written


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._=-]+", "_", name).strip("_") or "algorithm"


def function_ids(problems) -> dict[str, tuple[int, str]]:
    """Each problem's (function id, suite): its number where its name ends in one, else its
    1-based place in sorted order."""
    ordered = sorted(set(problems), key=_problem_key)
    out = {}
    for place, problem in enumerate(ordered, start=1):
        match = re.fullmatch(r"([A-Za-z0-9]+?)_?f(\d+)", problem)
        out[problem] = (int(match.group(2)), match.group(1)) if match else (place, "rlns")
    return out


def trajectory(evaluations: int, history, final_f) -> list[tuple[int, float]]:
    """A run's (evaluation, best value) lines: iteration ``i`` of ``L`` at
    ``evaluations * (i + 1) // L``, one line per strict improvement, the last at
    ``evaluations``. Without a finite history value: one line, ``evaluations`` and the best
finite final value; empty if there is none either."""
    h = np.asarray(history if history is not None else [], dtype=float)
    at = (int(evaluations) * np.arange(1, len(h) + 1)) // max(len(h), 1)
    lines, best = [], np.inf
    for e, y in zip(at, h):
        if y < best:  # finite improvements only (a NaN or inf entry is no value)
            lines.append((max(int(e), 1), float(y)))
            best = y
    if not lines:
        f = np.asarray(final_f if final_f is not None else [], dtype=float)
        f = f[np.isfinite(f)]
        return [(int(evaluations), float(f.min()))] if len(f) else []
    if lines[-1][0] != int(evaluations):
        lines.append((int(evaluations), float(best)))
    return lines


def _best_x(row, best: float, dim: int) -> list[float] | None:
    """The point of the row's final population whose value is ``best``, if it holds one."""
    f = np.asarray(row["final_f"] if row["final_f"] is not None else [], dtype=float)
    X = np.asarray(row["final_X"] if row["final_X"] is not None else [], dtype=float)
    if len(f) == 0 or X.size != len(f) * dim or not np.any(f == best):
        return None
    return X.reshape(len(f), dim)[int(np.argmax(f == best))].tolist()


def export_files(runs: pd.DataFrame, labels: pd.Series) -> tuple[dict[str, str], int]:
    """The export's files (path relative to the export folder -> text) and the number of
    rows left out (no history, no finite final value). ``runs``: :data:`COLUMNS`;
    ``labels``: each row's algorithm label."""
    ids = function_ids(runs["problem"])
    files, left_out = {}, 0
    for (label, problem), g in runs.groupby([labels, runs["problem"]], sort=True):
        fid, suite = ids[problem]
        folder, stem = _safe(str(label)), f"f{fid}_{_safe(problem)}"
        scenarios = []
        for dim, rows in g.sort_values("seed").groupby("dim", sort=True):
            dat = f"data_{stem}/IOHprofiler_f{fid}_DIM{int(dim)}.dat"
            text, meta = [], []
            for _, row in rows.iterrows():
                lines = trajectory(row["evaluations"], row["history_best"], row["final_f"])
                if not lines:
                    left_out += 1
                    continue
                text += ["evaluations raw_y", *(f"{e} {y:.10g}" for e, y in lines)]
                best_e, best_y = min(lines, key=lambda line: (line[1], line[0]))
                best = {"evals": best_e, "y": best_y}
                x = _best_x(row, best_y, int(dim))
                if x is not None:
                    best["x"] = x
                meta.append({"instance": 1, "evals": int(row["evaluations"]), "best": best})
            if meta:
                files[f"{folder}/{dat}"] = "\n".join(text) + "\n"
                scenarios.append({"dimension": int(dim), "path": dat, "runs": meta})
        if scenarios:
            files[f"{folder}/IOHprofiler_{stem}.json"] = json.dumps({
                "version": IOH_VERSION, "suite": suite, "function_id": fid, "function_name": problem,
                "maximization": False, "algorithm": {"name": str(label), "info": "rlns"},
                "attributes": ["evaluations", "raw_y"], "scenarios": scenarios}, indent=1)  # fmt: skip
    return files, left_out


def export_ioh(runs: pd.DataFrame, labels: pd.Series, out: Path) -> tuple[list[Path], int]:
    """Write :func:`export_files` under ``out`` (each file atomically); the paths written
    and the number of rows left out."""
    files, left_out = export_files(runs, labels)
    written = []
    for name, text in files.items():
        write_atomic(out / name, text)
        written.append(out / name)
    return written, left_out
