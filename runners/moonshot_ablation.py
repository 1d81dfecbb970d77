"""Issue 23's moonshot: the ablation table of configurations on the CEC 2013 suite.

Reads the ``+experiment=cec2013`` rows of one or more results folders, keeps seeds
``0 .. N-1``, and gives one column per configuration (an algorithm and the parameters its
rows set apart from the other configurations of that algorithm, e.g. ``relay share=0.3``):
per function its peak ratio (the mean over runs and the five accuracy levels of found /
optima, the league's PR) and, beside them, the envelope (the per-function best of the
published 2013, 2015 and 2020 entrants, rlns-league's cells) whose mean is the moonshot's
target. The last rows: the mean PR and its standard error over runs, and the mean
difference to the first configuration, with the functions where it is above or below.

    python -m runners.moonshot_ablation results/cec2013 results/moonshot --seeds 10 --algorithms rs_cmsa_esii,relay
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from rlns.report.analysis import load_runs, run_parameters
from rlns.league.data import ROW_FOUND, published_cells
from rlns.problems.cec2013 import FUNCTIONS
from rlns.problems.cec2013_data import data_folder

COLUMNS = ["problem", "algorithm", "cfg_hash", "seed", "n_global", "config", *ROW_FOUND]


def arms(folders: list[Path], seeds: int, algorithms: list[str]) -> dict[str, pd.DataFrame]:
    """Per configuration (a label), its runs with columns function, seed, pr; the
    configurations of ``algorithms`` in that order."""
    frames = [load_runs(f, COLUMNS)[0] for f in folders]
    runs = pd.concat(frames, ignore_index=True)
    runs = runs[runs["problem"].str.fullmatch(r"cec2013_f\d+") & (runs["seed"] < seeds) & runs["algorithm"].isin(algorithms)].drop_duplicates(["problem", "algorithm", "cfg_hash", "seed"])
    runs["function"] = runs["problem"].str.removeprefix("cec2013_f").astype(int)
    runs["pr"] = runs[ROW_FOUND].astype(float).mean(axis=1) / runs["n_global"]
    out = {}
    missing = [a for a in algorithms if a not in set(runs["algorithm"])]
    if missing:
        raise SystemExit(f"--algorithms: no CEC 2013 rows of {', '.join(missing)} at seeds below {seeds} in {', '.join(map(str, folders))}")
    for algorithm in algorithms:
        g = runs[runs["algorithm"] == algorithm]
        params = {h: {k: v for k, v in run_parameters(c).items() if k.startswith("algorithm.")} for h, c in zip(g["cfg_hash"], g["config"])}
        keys = sorted({k for p in params.values() for k in p})
        varying = [k for k in keys if len({str(p.get(k)) for p in params.values()}) > 1]
        for h, arm in g.groupby("cfg_hash", sort=False):
            label = " ".join([algorithm, *(f"{k.removeprefix('algorithm.')}={params[h].get(k)}" for k in varying)])
            out[label] = pd.concat([out.get(label, pd.DataFrame()), arm[["function", "seed", "pr"]]], ignore_index=True)
    return out


def envelope(competition: Path) -> pd.Series:
    """The per-function best PR (mean of the five levels) of the published entrants."""
    cells, _ = published_cells(competition)
    return cells.groupby(["entry", "function"])["PR"].mean().groupby("function").max()


def table(configs: dict[str, pd.DataFrame], best: pd.Series, seeds: int) -> str:
    labels = list(configs)
    lines = ["| F | " + " | ".join(labels) + " | published envelope |", "|---" * (len(labels) + 2) + "|"]
    per_function = {}
    for label in labels:
        g = configs[label].groupby("function")
        per_function[label] = (g["pr"].mean(), g["pr"].size())
    for k in FUNCTIONS:
        cells = []
        for label in labels:
            mean, count = per_function[label]
            cells.append("" if k not in mean else f"{mean[k]:.3f}" + ("" if count[k] == seeds else f" ({count[k]} runs)"))
        lines.append(f"| {k} | " + " | ".join(cells) + f" | {best[k]:.3f} |")
    means, notes = [], []
    first = per_function[labels[0]][0]
    for label in labels:
        runs, (mean, _) = configs[label], per_function[label]
        complete = len(mean) == len(FUNCTIONS) and (per_function[label][1] == seeds).all()
        if not complete:
            means.append(f"{mean.mean():.4f} over {len(mean)} functions (incomplete)")
            notes.append("")
            continue
        by_seed = runs.groupby("seed")["pr"].mean()  # a seed's PR over the 20 functions
        means.append(f"{mean.mean():.4f} (s.e. {by_seed.std(ddof=1) / np.sqrt(len(by_seed)):.4f})")
        diff = (mean - first).dropna()
        up, down = [int(k) for k in diff.index[diff > 0.005]], [int(k) for k in diff.index[diff < -0.005]]
        notes.append(f"{diff.mean():+.4f}; above on {up or 'none'}, below on {down or 'none'}")
    lines.append("| mean PR | " + " | ".join(means) + f" | {best.mean():.4f} |")
    lines.append(f"| vs {labels[0]} | " + " | ".join(notes) + " | |")
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path, help="results folders with +experiment=cec2013 rows")
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0 .. N-1 of every configuration (default 10)")
    parser.add_argument("--algorithms", default="rs_cmsa_esii,relay", help="comma-separated, the first is the one compared against")
    args = parser.parse_args(argv)
    configs = arms(args.folders, args.seeds, args.algorithms.split(","))
    print(table(configs, envelope(data_folder(None).parent / "competition"), args.seeds))


if __name__ == "__main__":
    main()
