"""Run-by-run statistics of the league against a reference entry (docs/cec2013.md).

Per function, the reference's runs are compared with each other entry's runs that has
per-run data (rlns's shipped runs, the 2020 entrants, a results folder's rows): the sample
of a run is its peak ratio averaged over the five accuracy levels. The test is the
Wilcoxon rank-sum test in its Mann-Whitney U form, two-sided (``scipy.stats.mannwhitneyu``:
exact for small samples without ties, else the normal approximation with the tie and
continuity corrections; two samples of one value give p = 1). The p-values of all the
comparisons of one table (every entry x function pair) are adjusted by Holm's step-down
procedure (:func:`holm`), and a comparison is significant when its adjusted p-value is
below ``alpha`` (0.05). Outcome, read from the reference's side as in niching papers:
``+`` the reference is significantly better (higher mean run PR), ``-`` significantly
worse, ``=`` no significant difference. Entries with means only (the 2013/2015 matrices,
GECCO 2016-2019) cannot be tested.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

from rlns.league.data import run_peak_ratio

ALPHA = 0.05
STAT_COLUMNS = ["reference", "entry", "function", "runs_reference", "runs", "mean_reference", "mean",
                "U", "p", "p_holm", "outcome"]  # fmt: skip


def holm(p: np.ndarray) -> np.ndarray:
    """Holm's step-down adjusted p-values (Holm 1979): with the m p-values sorted
    ascending, ``p_(i) * (m - i + 1)``, made non-decreasing by a running maximum and
    capped at 1, returned in the input's order."""
    p = np.asarray(p, dtype=float)
    order = np.argsort(p, kind="stable")
    scaled = p[order] * (len(p) - np.arange(len(p)))
    adjusted = np.empty_like(p)
    adjusted[order] = np.minimum(np.maximum.accumulate(scaled), 1.0)
    return adjusted


def _rank_sum(ref: np.ndarray, other: np.ndarray) -> tuple[float, float]:
    """U and two-sided p of the rank-sum test. Two samples of one common value carry no
    evidence of a difference: p = 1, U = n1 n2 / 2, stated here because scipy's answer
    changed (1.17 gives p = 1, 1.18 gives NaN, which Holm's procedure would spread)."""
    if np.ptp(np.concatenate([ref, other])) == 0:
        return len(ref) * len(other) / 2, 1.0
    test = stats.mannwhitneyu(ref, other, alternative="two-sided")
    return float(test.statistic), float(test.pvalue)


def compare(runs: pd.DataFrame, reference: str, alpha: float = ALPHA) -> pd.DataFrame:
    """One row per (entry, function) both the reference and the entry have runs of:
    sizes, mean run PRs, U (the reference's statistic), p, Holm-adjusted p, outcome."""
    samples = {key: run_peak_ratio(g) for key, g in runs.groupby(["entry", "function"], sort=False)}
    rows = []
    for (entry, k), other in samples.items():
        ref = samples.get((reference, k))
        if entry == reference or ref is None:
            continue
        u, p = _rank_sum(ref, other)
        rows.append({"reference": reference, "entry": entry, "function": int(k), "runs_reference": len(ref),
                     "runs": len(other), "mean_reference": float(ref.mean()), "mean": float(other.mean()),
                     "U": u, "p": p})  # fmt: skip
    table = pd.DataFrame(rows, columns=STAT_COLUMNS[:-2])
    table["p_holm"] = holm(table["p"].to_numpy()) if len(table) else []
    better = table["mean_reference"] > table["mean"]
    table["outcome"] = np.where(table["p_holm"] >= alpha, "=", np.where(better, "+", "-"))
    table = table.sort_values(["entry", "function"], kind="stable").reset_index(drop=True)
    table.attrs["reference"] = reference  # named even when no function is shared
    return table


def counts(table: pd.DataFrame) -> pd.DataFrame:
    """``+``, ``=``, ``-`` counts per entry (columns ``plus``, ``equal``, ``minus``)."""
    out = table.groupby("entry")["outcome"].value_counts().unstack(fill_value=0)
    out = out.reindex(columns=["+", "=", "-"], fill_value=0)
    return out.rename(columns={"+": "plus", "=": "equal", "-": "minus"}).reset_index()
