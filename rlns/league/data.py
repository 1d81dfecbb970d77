"""The league's inputs, as one per-run frame and one per-cell frame (docs/cec2013.md).

Per-run frame (``RUN_COLUMNS``): one row per (entry, function, run) with the run's five
counts ``found_1e-1`` ... ``found_1e-5`` (the competition's procedure, ``cec2013_count``),
the suite's number of optima, the evaluations used and the code's commit. Its sources:
the rows of any results folder (:func:`folder_runs`, kind ``yours``), rlns's own league
runs shipped with the package (:func:`shipped_runs`, ``rlns/data/league_runs.csv.gz``, kind
``rlns``) and the 2020 entrants' per-run counts (:func:`published_runs`).

Per-cell frame (``CELL_COLUMNS``): PR and SR per (entry, function, accuracy level),
computed from runs by :func:`cells_from_runs` or read from the published 20 x 5 matrices
(:func:`published_cells`).

PR = found / (optima x runs), SR = share of runs that found all (report section 4).
"""

from __future__ import annotations

import gzip
import io
import json
from importlib import resources
from pathlib import Path

import numpy as np
import pandas as pd

from rlns.report.analysis import code_versions, instance_identity, load_runs
from rlns.report.platform import COLUMNS as PLATFORM_COLUMNS
from rlns.errors import DataError
from rlns.problems.cec2013 import ACCURACY_LEVELS, FUNCTIONS

LEVELS = list(ACCURACY_LEVELS)
FOUND = [f"found_{label}" for label in LEVELS]  # the per-run frame's count columns
ROW_FOUND = [f"cec2013_found_{label}" for label in LEVELS]  # the same in a run row (results folder)
RUN_COLUMNS = ["entry", "kind", "source", "function", "seed", *FOUND, "optima", "evaluations", "commit"]
CELL_COLUMNS = ["entry", "kind", "function", "accuracy", "PR", "SR", "runs", "run_se", "source"]
EXPORTED = ["budget", *PLATFORM_COLUMNS]  # beside RUN_COLUMNS in an exported table (runs_table_bytes)
SHIPPED_RUNS = "league_runs.csv.gz"
PUBLISHED_YEARS = ("2013", "2015", "2020")


class LeagueInputError(Exception):
    """Bad league input: one line naming it; ``status`` 2 (arguments) or 1 (data)."""

    def __init__(self, message: str, status: int = 1):
        self.status = status
        super().__init__(message)


def folder_runs(folders: list[Path], cells: dict[tuple[str, str], str] | None = None, versions: str = "latest",
                notes: list[str] | None = None) -> pd.DataFrame:  # fmt: skip
    """The CEC 2013 runs of the given results folders as a per-run frame (kind ``yours``),
    with each row's evaluation ``budget`` (rlns.league.fairness.row_budget), algorithm
    ``code`` digest and ``started_at`` beside ``RUN_COLUMNS`` and the platform columns.

    An entry is an algorithm (``algorithm`` of the rows); one that appears in several
    experiments is named ``algorithm (experiment)``. An entry run under several versions
    of its code keeps its latest, or ranks each (``versions``, rlns.league.fairness.
    select_versions; what was done is appended to ``notes``). Refused, naming the thing: a
    missing folder, invalid run files, no CEC 2013 rows, one entry's function run under
    several configs (variants: give one experiment per variant), rows of one function on
    several data instances or problem code versions. ``cells`` ((problem, algorithm) ->
    cfg hash): keep only those cells' rows (rlns's own league: the cells of the current
    config)."""
    from rlns.league.fairness import row_budget, row_code, select_versions

    frames = []
    columns = ["experiment", "problem", "algorithm", "cfg_hash", "seed", "n_global", "evaluations", "instance",
               "git_commit", "algorithm_code", "problem_code", "config", "started_at", *ROW_FOUND, *PLATFORM_COLUMNS]  # fmt: skip
    for folder in folders:
        if not Path(folder).is_dir():
            raise LeagueInputError(f"{folder}: results folder not found", status=2)
        runs, bad = load_runs(folder, columns)
        if bad:
            raise LeagueInputError(f"{folder}: {len(bad)} invalid result file(s), first: {bad[0]}")
        runs = runs[runs["problem"].str.fullmatch(r"cec2013_f\d+") & runs[ROW_FOUND].notna().all(axis=1)]
        if cells is not None:
            runs = runs[[cells.get((p, a)) == h for p, a, h in zip(runs["problem"], runs["algorithm"], runs["cfg_hash"])]]
        frames.append(runs.assign(source=str(folder)))
    runs = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=[*columns, "source"])
    if runs.empty:
        raise LeagueInputError(f"{', '.join(map(str, folders)) or 'no folder'}: no CEC 2013 rows "
                               "(runs of +experiment=cec2013, with the columns cec2013_found_1e-1 ...)")  # fmt: skip
    runs = runs.drop_duplicates(["experiment", "problem", "algorithm", "cfg_hash", "seed"])
    several = runs.groupby("algorithm")["experiment"].transform("nunique") > 1
    runs["entry"] = runs["algorithm"].where(~several, runs["algorithm"] + " (" + runs["experiment"] + ")")
    runs["setting"] = runs["config"].map(_setting)
    _refuse_variants(runs, "setting")  # other parameters or budget: not one entry
    runs["code"] = runs["algorithm_code"].map(row_code)
    runs, done = select_versions(runs, versions)  # an edited algorithm: another code digest (and, a plug-in's, cell)
    if notes is not None:
        notes.extend(done)
    _refuse_variants(runs, "cfg_hash")
    for line in code_versions(runs.drop(columns="algorithm_code")):  # the problem's code (rlns's own: in the row)
        raise LeagueInputError(f"{line}; one code version per cell: rerun at one commit (docs/results.md)")
    identities = runs["instance"].map(instance_identity)
    for problem, ids in identities.groupby(runs["problem"]).unique().items():
        if len(ids) > 1:
            raise LeagueInputError(f"{problem}: rows of {len(ids)} data instances ({'; '.join(ids)}); one instance per function")
    out = pd.DataFrame({
        "entry": runs["entry"], "kind": "yours", "source": runs["source"],
        "function": runs["problem"].str.removeprefix("cec2013_f").astype(int), "seed": runs["seed"].astype(int),
        **{f: runs[r].astype(int) for f, r in zip(FOUND, ROW_FOUND)},
        "optima": runs["n_global"].astype(int), "evaluations": runs["evaluations"].astype(int), "commit": runs["git_commit"],
        **{c: runs[c] for c in PLATFORM_COLUMNS if c in runs},  # rlns.report.platform: the platforms a cell pools
        "budget": runs["config"].map(row_budget), "code": runs["code"], "started_at": runs["started_at"],
    })  # fmt: skip
    return out.sort_values(["entry", "function", "seed"]).reset_index(drop=True)


def _setting(config) -> str:
    """A row's config without its seed: what its cell's runs share, the code aside."""
    if not isinstance(config, str):
        return ""
    parsed = json.loads(config)
    parsed.pop("seed", None)
    return json.dumps(parsed, sort_keys=True)


def _refuse_variants(runs: pd.DataFrame, column: str) -> None:
    """Refuses an entry's function run under several configs (``column``'s values differ)."""
    for (entry, problem), g in runs.groupby(["entry", "problem"]):
        if g[column].nunique() > 1:
            hashes = sorted(set(g["cfg_hash"]))
            raise LeagueInputError(f"{entry} on {problem}: runs of {len(hashes)} configs (cfg={', '.join(hashes)}); "
                                   "give one experiment folder per variant")  # fmt: skip


def cells_from_runs(runs: pd.DataFrame) -> pd.DataFrame:
    """PR and SR per (entry, function, level) from a per-run frame, with ``run_se``: the
    standard error over runs of a run's PR averaged over the five levels (the same on the
    function's five rows; NaN for a single run) and ``evaluations`` (mean per run)."""
    rows = []
    for (entry, kind, source, k), g in runs.groupby(["entry", "kind", "source", "function"], sort=False):
        optima = int(g["optima"].iloc[0])
        per_run = run_peak_ratio(g)
        run_se = float(per_run.std(ddof=1) / np.sqrt(len(per_run))) if len(per_run) > 1 else np.nan
        for label, column in zip(LEVELS, FOUND):
            found = g[column].to_numpy(dtype=float)
            rows.append({"entry": entry, "kind": kind, "function": int(k), "accuracy": label,
                         "PR": found.sum() / (optima * len(found)), "SR": float(np.mean(found >= optima)),
                         "runs": len(found), "run_se": run_se, "source": source,
                         "evaluations": float(g["evaluations"].mean())})  # fmt: skip
    return pd.DataFrame(rows, columns=[*CELL_COLUMNS, "evaluations"])


def run_peak_ratio(runs: pd.DataFrame) -> np.ndarray:
    """Each run's peak ratio averaged over the five accuracy levels (the statistic the
    league's tests compare run by run)."""
    return runs[FOUND].to_numpy(dtype=float).mean(axis=1) / runs["optima"].to_numpy(dtype=float)


def published_cells(competition: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(per-cell rows of the 2013, 2015 and 2020 entrants, mean-PR rows of GECCO 2016-2019)."""
    if not competition.is_dir():
        raise DataError(competition, "folder of the published competition results not found (competition/ beside data/)")
    rows = []
    for year in PUBLISHED_YEARS:
        for pr_file in sorted((competition / year).glob("*_PR.dat")):
            sr_file = pr_file.with_name(pr_file.name.replace("_PR.dat", "_SR.dat"))
            pr, sr = (np.loadtxt(f, ndmin=2) for f in (pr_file, sr_file))
            # 2013/ANSGAII_SR.dat holds 25 rows: its first 20 are the ones consistent with
            # the PR file (SR <= PR everywhere, SR = 1 exactly where PR = 1); read those
            sr = sr[:20]
            if pr.shape != (20, 5) or sr.shape != (20, 5) or np.any(sr > pr + 1e-9):
                raise DataError(sr_file, f"expected 20 x 5 PR and SR matrices with SR <= PR, found {pr.shape}, {sr.shape}")
            entry = published_name(pr_file.name[: -len("_PR.dat")], year)
            source = f"competition/{year}/{pr_file.name}"
            for k in FUNCTIONS:
                for j, label in enumerate(LEVELS):
                    rows.append({"entry": entry, "kind": "published", "function": k, "accuracy": label,
                                 "PR": pr[k - 1, j], "SR": sr[k - 1, j], "runs": 50, "run_se": np.nan, "source": source})  # fmt: skip
    gecco = pd.read_csv(competition / "gecco2016_2019" / "mean_peak_ratio.csv")
    means = pd.DataFrame({
        "entry": gecco["algorithm"] + " (GECCO 2016-19)", "kind": "published", "mean_PR": gecco["meanPR"],
        "source": "competition/gecco2016_2019/mean_peak_ratio.csv",
    })  # fmt: skip
    return pd.DataFrame(rows, columns=CELL_COLUMNS), means


def published_name(stem: str, year: str) -> str:
    return f"{stem} ({year})"


def published_runs(competition: Path) -> pd.DataFrame:
    """The 2020 entrants' counts run by run (``competition/2020/runs/<entrant>_runs.csv``)."""
    frames = []
    for path in sorted((competition / "2020" / "runs").glob("*_runs.csv")):
        t = pd.read_csv(path)
        frames.append(pd.DataFrame({
            "entry": published_name(path.name[: -len("_runs.csv")], "2020"), "kind": "published",
            "source": f"competition/2020/{path.name.replace('_runs.csv', '_PR.dat')}", "function": t["function"],
            "seed": t["run"], **{f: t[f] for f in FOUND}, "optima": t["optima"], "evaluations": np.nan, "commit": "",
        }))  # fmt: skip
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=RUN_COLUMNS)


def _package_file(name: str):
    return resources.files("rlns") / "data" / name


def shipped_runs() -> pd.DataFrame:
    """rlns's own league runs shipped with the package (kind ``rlns``): the entries rerun at
    50 runs and exported (``rlns-league export-runs``, docs/cec2013.md); empty without the
    file."""
    path = _package_file(SHIPPED_RUNS)
    if not path.is_file():
        return pd.DataFrame(columns=RUN_COLUMNS)
    runs = read_runs_table(io.BytesIO(path.read_bytes()), SHIPPED_RUNS)
    return runs.assign(kind="rlns", source="rlns/data/" + SHIPPED_RUNS)


def read_runs_table(handle, name: str) -> pd.DataFrame:
    """A per-run table written by :func:`runs_table_bytes` (gzip CSV, ``RUN_COLUMNS``
    without kind and source)."""
    runs = pd.read_csv(handle, compression="gzip", dtype={"commit": str, **dict.fromkeys(PLATFORM_COLUMNS[:4], str)})
    missing = [c for c in RUN_COLUMNS if c not in runs and c not in ("kind", "source")]
    if missing:
        raise LeagueInputError(f"{name}: not a league runs table (missing columns {', '.join(missing)})")
    return runs


def updated_runs(path: Path, runs: pd.DataFrame) -> pd.DataFrame:
    """The per-run table at ``path`` with ``runs``'s entries replaced whole (its other
    entries kept as they are): how one entry rerun on another machine joins a shipped table."""
    if not path.is_file():
        raise LeagueInputError(f"--update: no runs table at --output {path} to update (omit --update to write a new one)", 2)
    with path.open("rb") as handle:
        kept = read_runs_table(handle, str(path))
    kept = kept[~kept["entry"].isin(set(runs["entry"]))]
    return pd.concat([kept, runs], ignore_index=True)


def runs_table_bytes(runs: pd.DataFrame) -> bytes:
    """The compact per-run table (entry, function, seed, the five counts, optima,
    evaluations, commit, then the evaluation budget and the platform columns, when the
    runs have them: a run's platform, digest and SIMD level, travels with its counts) as
    gzip CSV bytes; ``mtime=0`` so equal runs give equal bytes."""
    columns = [c for c in RUN_COLUMNS if c not in ("kind", "source")] + [c for c in EXPORTED if c in runs]
    text = runs.sort_values(["entry", "function", "seed"])[columns].to_csv(index=False).encode()
    buffer = io.BytesIO()
    with gzip.GzipFile(fileobj=buffer, mode="wb", mtime=0) as gz:
        gz.write(text)
    return buffer.getvalue()




def describe(runs: pd.DataFrame) -> str:
    """``entry: n functions, r runs, commits a, b`` per entry, for a table's notes."""
    parts = []
    for entry, g in runs.groupby("entry", sort=False):
        commits = sorted({c[:7] for c in g["commit"].dropna().astype(str) if c})
        parts.append(f"{entry}: {g['function'].nunique()} functions, {len(g)} runs"
                     + (f", commit {', '.join(commits)}" if commits else ""))  # fmt: skip
    return "; ".join(parts)
