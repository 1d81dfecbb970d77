"""RS-CMSA-ES / RS-CMSA-ESII fidelity: per-function peak ratio of our runs beside the published.

Reads the run files of ``+experiment=cec2013`` under a results folder (any code version: the
speed changes are bit-identical, runners/benchmarks/identity.py) and prints a markdown
table: per function, each algorithm's PR (the mean over runs and the five accuracy levels of
found / optima), its number of runs, and RS-CMSA-ESII's published PR
(``competition/2020/RS-CMSA-ESII_PR.dat``, 50 runs, mean of the five levels).

    python -m runners.rs_cmsa_fidelity results/fid_v3 [results/fid_v1 ...]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import numpy as np
import pandas as pd

LEVELS = ("1e-1", "1e-2", "1e-3", "1e-4", "1e-5")
ALGORITHMS = ("rs_cmsa_esii", "rs_cmsa")


def published(competition: Path) -> np.ndarray:
    """RS-CMSA-ESII's PR per function (20,), the mean of its five accuracy levels."""
    return np.loadtxt(competition / "2020" / "RS-CMSA-ESII_PR.dat").mean(axis=1)


def our_runs(folders: list[Path]) -> pd.DataFrame:
    columns = ["problem", "algorithm", "seed", "n_global", *(f"cec2013_found_{lv}" for lv in LEVELS)]
    frames = [pd.read_parquet(p, columns=columns) for folder in folders for p in sorted(Path(folder).glob("cec2013/problem=*/algorithm=*/cfg=*/seed=*.parquet"))]
    runs = pd.concat(frames, ignore_index=True).drop_duplicates(["problem", "algorithm", "seed"])
    runs["function"] = runs["problem"].str.removeprefix("cec2013_f").astype(int)
    runs["pr"] = runs[[f"cec2013_found_{lv}" for lv in LEVELS]].mean(axis=1) / runs["n_global"]
    return runs


def table(runs: pd.DataFrame, reference: np.ndarray) -> str:
    lines = ["| F | rs_cmsa_esii PR (runs) | published RS-CMSA-ESII | difference | rs_cmsa PR (runs) |", "|---|---|---|---|---|"]
    for fn in range(1, 21):
        cells = {}
        for name in ALGORITHMS:
            g = runs[(runs["function"] == fn) & (runs["algorithm"] == name)]
            cells[name] = (g["pr"].mean(), len(g)) if len(g) else (np.nan, 0)
        ours, n = cells["rs_cmsa_esii"]
        diff = f"{ours - reference[fn - 1]:+.3f}" if n else "-"
        fmt = lambda c: f"{c[0]:.3f} ({c[1]})" if c[1] else "-"  # noqa: E731
        lines.append(f"| {fn} | {fmt(cells['rs_cmsa_esii'])} | {reference[fn - 1]:.3f} | {diff} | {fmt(cells['rs_cmsa'])} |")
    means = {name: runs[runs["algorithm"] == name].groupby("function")["pr"].mean() for name in ALGORITHMS}
    esii = means["rs_cmsa_esii"]
    lines.append(f"\nMean over the {len(esii)} functions run: rs_cmsa_esii {esii.mean():.3f} "
                 f"(published on the same functions {reference[esii.index - 1].mean():.3f}; all 20: {reference.mean():.4f}); "
                 f"rs_cmsa {means['rs_cmsa'].mean():.3f} on {len(means['rs_cmsa'])} functions.")  # fmt: skip
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folders", nargs="+", type=Path)
    default = Path(os.environ.get("RLNS_CEC2013_DATA", "../shared/cec2013_niching/data")).parent / "competition"
    ap.add_argument("--competition", type=Path, default=default)
    args = ap.parse_args()
    if not any(next(Path(f).glob("cec2013/problem=*/algorithm=*/cfg=*/seed=*.parquet"), None) for f in args.folders):
        ap.error(f"folders: no cec2013 run files under {', '.join(map(str, args.folders))}")
    if not (args.competition / "2020" / "RS-CMSA-ESII_PR.dat").is_file():
        ap.error(f"--competition: {args.competition}/2020/RS-CMSA-ESII_PR.dat not found")
    print(table(our_runs(args.folders), published(args.competition)))


if __name__ == "__main__":
    main()
