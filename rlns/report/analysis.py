"""Analysis of a results folder: the per-cell summary and the paper's table layout.

``load_runs`` reads every run file under a folder (invalid files are returned separately,
by path, never counted). ``summarize_cells`` gives one row per cell (experiment, problem,
algorithm, variant, resolved instance) with SuccessRate, PeakRatio, ANOF and mean run time
over its seeds (for IK problems the mean raw and refined solution counts instead);
``paper_layout`` pivots that into the layout of the paper's Tables 5-6 (rows: function and
criterion; columns: algorithm, its variants named by the parameters that differ).

CEC 2013 rows also get PR and SR at each of the competition's five accuracy levels (from
their ``cec2013_found_<level>`` counts). A cell is named by its rows' ``algorithm_label``
(the class's ``label``, plug-ins included, recorded at run time) and states the versions of
the algorithm's code it pools (:func:`code_versions`, :mod:`rlns.run.code_identity`).

Rows of one cell (same problem, algorithm and cfg hash) that were produced on different
data instances (files written before the instance was part of the cell hash) are never
pooled: each instance is reported apart and :func:`instance_conflicts` names the files.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from rlns.catalogue import display_name
from rlns.run.code_identity import short
from rlns.metrics import summarize
from rlns.report.platform import COLUMNS as PLATFORM_COLUMNS
from rlns.report.platform import cell_platforms
from rlns.run.results import ResultFileError, read_results, run_dir, run_path

SUMMARY_COLUMNS = [
    "experiment", "problem", "algorithm", "cfg_hash", "seed", "n_global", "found",
    "runtime_s", "evaluations", "nonfinite_evaluations", "instance", "git_commit",
    "population", "iterations", "config", "ik_raw_count", "ik_refined_count", *PLATFORM_COLUMNS,
    "algorithm_code", "algorithm_label",
]
LEVELS = ["1e-1", "1e-2", "1e-3", "1e-4", "1e-5"]  # the CEC 2013 accuracy levels (rlns.problems.cec2013)
SUMMARY_COLUMNS += [f"cec2013_found_{level}" for level in LEVELS]
LEVEL_CRITERIA = [f"{c}@{level}" for level in LEVELS for c in ("PeakRatio", "SuccessRate")]
CRITERIA = ["SuccessRate", "PeakRatio", "ANOF", "MeanRunTime", "MeanEvaluations"]
IK_CRITERIA = ["RawSolutions", "RefinedSolutions"]  # mean per run (rlns.problems.ik.solutions)
CELL = ["experiment", "problem", "algorithm", "cfg_hash"]


def load_runs(folder: str | Path, columns: list[str] = SUMMARY_COLUMNS) -> tuple[pd.DataFrame, list[ResultFileError]]:
    """The rows under ``folder`` (one parquet dataset) and the invalid files, by path."""
    table, bad = read_results(Path(folder), columns)
    return table.to_pandas(), bad


def instance_identity(instance: str) -> str:
    """What identifies a row's data instance (its ``instance`` JSON), as
    :meth:`rlns.problems.base.Problem.identity` does: official data by the sha256 of its
    files (not the folder they were read from), generated data by its seed; other kinds
    (analytic, IK) by the whole record."""
    d = json.loads(instance)
    if d.get("kind") == "official":
        return f"official sha256:{d.get('sha256')}"
    if d.get("kind") == "generated":
        return f"generated instance_seed={d.get('instance_seed')}"
    return json.dumps(d, sort_keys=True)


def instance_label(identity: str, digest: bool = False) -> str:
    """A short name for an :func:`instance_identity`: ``official`` (with ``digest``, the
    first 12 digits of its sha256), ``generated instance_seed=0``, or the kind."""
    if identity.startswith("official sha256:"):
        return identity[: len("official sha256:") + 12] if digest else "official"
    if identity.startswith("generated"):
        return identity
    return json.loads(identity).get("kind", "?")


def describe_instances(summary: pd.DataFrame) -> str:
    """The instances of a summary by problem, for a table's header (the full identities are
    in the summary's ``instance`` column)."""
    groups: dict[str, list[str]] = {}
    for problem, identity in summary[["problem", "instance"]].drop_duplicates().itertuples(index=False):
        groups.setdefault(instance_label(identity), []).append(problem)
    return "; ".join(f"{label} ({', '.join(sorted(set(ps), key=_problem_key))})" for label, ps in groups.items())


def _problem_key(name: str):
    digits = "".join(ch for ch in name if ch.isdigit())
    return (name.rstrip("0123456789"), int(digits) if digits else 0)


def cell_criteria(g: pd.DataFrame) -> dict[str, float]:
    """The paper's criteria (:func:`rlns.metrics.summarize`), mean run time and mean
    evaluations used (algorithms differ in evaluations per iteration) of one cell's runs;
    for IK cells (no known optima) the mean raw and refined solution counts instead."""
    out = {c: float("nan") for c in CRITERIA + IK_CRITERIA + LEVEL_CRITERIA}
    n_global = int(g["n_global"].iloc[0])
    if n_global > 0 and g["found"].notna().all():
        s = summarize(g["found"].to_numpy(dtype=float), n_global)
        out.update(SuccessRate=s.success_rate, PeakRatio=s.peak_ratio, ANOF=s.anof)
    for level in LEVELS:  # CEC 2013 rows: the five accuracy levels of the competition
        column = f"cec2013_found_{level}"
        if n_global > 0 and column in g and g[column].notna().all():
            s = summarize(g[column].to_numpy(dtype=float), n_global)
            out.update({f"PeakRatio@{level}": s.peak_ratio, f"SuccessRate@{level}": s.success_rate})
    for name, column in zip(IK_CRITERIA, ("ik_raw_count", "ik_refined_count")):
        if column in g and g[column].notna().all():
            out[name] = float(g[column].astype(float).mean())
    out["MeanRunTime"] = float(g["runtime_s"].mean())
    out["MeanEvaluations"] = float(g["evaluations"].mean())
    return out


def run_parameters(config: str) -> dict[str, object]:
    """A run's config flattened to dotted keys (``algorithm.t_q2``), without the seed."""
    flat = {}

    def walk(prefix, node):
        if isinstance(node, dict):
            for k, v in node.items():
                if k != "_target_":
                    walk(f"{prefix}.{k}" if prefix else k, v)
        else:
            flat[prefix] = json.dumps(node) if isinstance(node, (list, dict)) else node

    walk("", {k: v for k, v in json.loads(config).items() if k != "seed"})
    return flat


def summarize_cells(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per (experiment, problem, algorithm, cfg_hash, instance): the criteria over
    its seeds, the parameters that tell variants of one algorithm apart (one column each,
    e.g. ``algorithm.t_q2``) and a ``label`` naming the cell by them."""
    if runs.empty:
        return pd.DataFrame(columns=[*CELL, "label", "instance", "runs", *CRITERIA, "code"])
    runs = runs.assign(instance=runs["instance"].map(instance_identity))
    out, params = [], []
    for (experiment, problem, algorithm, cfg, instance), g in runs.groupby([*CELL, "instance"], sort=False):
        params.append(run_parameters(g["config"].iloc[0]) if "config" in g else {})
        out.append(
            {
                "experiment": experiment,
                "problem": problem,
                "algorithm": algorithm,
                "cfg_hash": cfg,
                "instance": instance,
                "runs": len(g),
                "n_global": int(g["n_global"].iloc[0]),
                **cell_criteria(g),
                "population": int(g["population"].iloc[0]),
                "iterations": int(g["iterations"].iloc[0]),
                "commits": ";".join(sorted(set(g["git_commit"]))),
                "platforms": cell_platforms(g),
                "code": ";".join(sorted({short(_digest(c)) for c in g.get("algorithm_code", [None] * len(g))})),
                "algorithm_label": _row_label(g, algorithm),
            }
        )
    df = pd.DataFrame(out)
    df = df.drop(columns=[c for c in IK_CRITERIA + LEVEL_CRITERIA if df[c].isna().all()])  # IK / CEC 2013 cells only
    varying = _varying(df, params)
    for key in varying:
        df[key] = [p.get(key) for p in params]
    df.insert(4, "label", _labels(df, varying))
    order = sorted(range(len(df)), key=lambda i: (df.experiment[i], _problem_key(df.problem[i]), df.algorithm[i], df.label[i]))
    return df.iloc[order].reset_index(drop=True)


def _digest(code) -> str | None:
    """The digest of a row's ``algorithm_code`` or ``problem_code`` JSON (None: a row written
    before the column)."""
    return json.loads(code)["digest"] if isinstance(code, str) else None


def _row_label(g: pd.DataFrame, algorithm: str) -> str:
    """How the cell's algorithm is named: the label its rows recorded, else its class's."""
    labels = g["algorithm_label"].dropna() if "algorithm_label" in g else []
    return labels.iloc[0] if len(labels) else display_name(algorithm)


def code_versions(runs: pd.DataFrame) -> list[str]:
    """One line per cell pooling rows of several versions of the algorithm's code, or of
    the problem's (rlns's own: their digest is not part of the cell, rlns.run.code_identity),
    naming each version's seeds."""
    lines = []
    for column, what in (("algorithm_code", ""), ("problem_code", "problem ")):
        if column not in runs:
            continue
        coded = runs.assign(code=[short(_digest(c)) for c in runs[column]])
        for (_experiment, problem, algorithm, cfg), g in coded.groupby(CELL, sort=False):
            if g["code"].nunique() > 1:
                parts = [f"{code} (seeds {', '.join(map(str, sorted(rows['seed'])))})" for code, rows in g.groupby("code")]
                lines.append(
                    f"{algorithm} on {problem} (cfg={cfg}) pools runs of {len(parts)} {what}code versions: {'; '.join(parts)}"
                )
    return lines


def _varying(df: pd.DataFrame, params: list[dict]) -> list[str]:
    """Parameters whose value differs between cells of one algorithm on one problem."""
    keys: dict[str, None] = {}
    for _, idx in df.groupby(["experiment", "problem", "algorithm"], sort=False).groups.items():
        cells = [params[i] for i in idx]
        for key in dict.fromkeys(k for p in cells for k in p):
            if len({json.dumps(p.get(key), default=str) for p in cells}) > 1:
                keys[key] = None
    return list(keys)


def _labels(df: pd.DataFrame, varying: list[str]) -> list[str]:
    """``EO-RLNS t_q2=0.2``: the algorithm's name and the parameters that differ between its
    cells (``algorithm.`` left out); the experiment first when there are several. Cells
    still sharing a label on one problem (the same config run on other data, e.g. rows
    written before the instance was part of the cell hash) get their instance appended,
    then its digest, then their code versions (a user's edited algorithm), then the cfg hash."""
    several = df["experiment"].nunique() > 1
    labels = []
    for _, row in df.iterrows():
        own = [k for k in varying if df.loc[df.algorithm == row.algorithm, k].astype(str).nunique() > 1]
        text = " ".join([row.algorithm_label, *(f"{k.removeprefix('algorithm.')}={row[k]}" for k in own)])
        labels.append(f"{row.experiment}: {text}" if several else text)
    labels = pd.Series(labels, index=df.index)
    suffixes = [df["instance"].map(instance_label), df["instance"].map(lambda i: instance_label(i, digest=True)),
                "code " + df["code"], df["cfg_hash"]]
    for suffix in suffixes:
        shared = labels.groupby([df["experiment"], df["problem"], labels]).transform("size") > 1
        differs = suffix.groupby([df["experiment"], df["problem"], labels]).transform("nunique") > 1
        labels = labels.where(~(shared & differs), labels + " [" + suffix + "]")
    return labels.tolist()


def instance_conflicts(runs: pd.DataFrame, folder: Path) -> list[str]:
    """One message per cell whose rows come from several data instances, naming the files
    of each instance (rows of different instances are never pooled)."""
    messages = []
    runs = runs.assign(identity=runs["instance"].map(instance_identity))
    for (experiment, problem, algorithm, cfg), g in runs.groupby(CELL, sort=False):
        if g["identity"].nunique() < 2:
            continue
        base = Path(folder) if (Path(folder) / f"problem={problem}").is_dir() else Path(folder) / experiment
        lines = [f"{algorithm} on {problem} (cfg={cfg}) holds runs of {g['identity'].nunique()} data instances; reported apart, never pooled:"]
        for identity, rows in g.groupby("identity", sort=False):
            cell = run_dir(base.parent, base.name, problem, algorithm, cfg)
            files = [run_path(cell, s) for s in sorted(rows["seed"])]
            files = [str(p) if p.exists() else f"{base / f'problem={problem}' / 'compacted.parquet'} (seed {p.stem.split('=')[1]})" for p in files]
            lines.append(f"  {instance_label(identity, digest=True)}: " + ", ".join(files))
        messages.append("\n".join(lines))
    return messages


def paper_layout(summary: pd.DataFrame) -> pd.DataFrame:
    """Rows (Function, Criteria), columns the cells' labels, as in the paper's Tables 5-6;
    a problem gets the criteria that have values (IK: the solution counts)."""
    if summary.empty:
        return pd.DataFrame()
    criteria = [c for c in CRITERIA + IK_CRITERIA + LEVEL_CRITERIA if c in summary]
    long = summary.melt(id_vars=["problem", "label"], value_vars=criteria, var_name="Criteria", value_name="value")
    table = long.pivot_table(index=["problem", "Criteria"], columns="label", values="value", aggfunc="first", sort=False, dropna=False)
    problems = sorted(summary["problem"].unique(), key=_problem_key)
    index = [(p, c) for p in problems for c in criteria if summary.loc[summary.problem == p, c].notna().any()]
    table = table.reindex(pd.MultiIndex.from_tuples(index, names=["Function", "Criteria"]))
    return table[list(dict.fromkeys(summary["label"]))]
