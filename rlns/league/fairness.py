"""What the league compares fairly: the protocol's budget, one code version per entry, and
the ranking shown on the terminal (docs/cec2013.md, "A fair league").

- **Budget**: the protocol runs each function at its MaxFEs (report Table 1, 50 000 to
  400 000 evaluations). An entry with a run at another evaluation budget (``budget`` of the
  per-run frame: ``budget.evaluations`` of the row's config; NaN in a folder's row: an
  iterations-only run) is renamed ``entry (other budget)`` in every table and the figure,
  named on the terminal with its budget against the protocol's, and left out of the
  run-by-run tests unless ``--other-budgets`` asks for it.
- **Code versions**: a user's algorithm edited and rerun in the same folder makes new cells
  (a plug-in's code digest is part of the cell hash; rlns's own keep it in the row,
  docs/results.md). By default the league ranks the latest version (that of the entry's
  most recently started run) and says what it left out; ``--versions all`` ranks each
  version as its own entry, ``name [code <digest>]``.
"""

from __future__ import annotations

import json

import pandas as pd

from rlns.run.code_identity import short
from rlns.problems.cec2013 import SUITE

OTHER_BUDGET = " (other budget)"  # the mark of an entry run off the protocol's budget
TOP = 10  # entries of the terminal's ranking besides the user's


def row_budget(config) -> float:
    """The evaluation budget of a row's config JSON (NaN: none, an iterations-only run)."""
    value = json.loads(config).get("budget", {}).get("evaluations") if isinstance(config, str) else None
    return float("nan") if value is None else float(value)


def row_code(code) -> str:
    """The short digest of a row's ``algorithm_code`` JSON (``unknown`` before the column)."""
    return short(json.loads(code)["digest"] if isinstance(code, str) else None)


def off_budget(runs: pd.DataFrame) -> dict[str, str]:
    """Entry -> what its runs used against the protocol's MaxFEs, for every entry with a run
    at another budget. A row without ``budget`` counts as the protocol's for the shipped
    and published tables (made at MaxFEs) and as "no evaluation budget" for a folder's."""
    if runs.empty:
        return {}
    budget = runs["budget"].astype(float) if "budget" in runs else pd.Series(float("nan"), index=runs.index)
    protocol = runs["function"].map(lambda k: SUITE[int(k)].max_evaluations).astype(float)
    off = runs[budget.notna() & (budget != protocol) | budget.isna() & (runs["kind"] == "yours")]
    out = {}
    for entry, g in off.groupby("entry", sort=False):
        used = sorted({"no evaluation budget" if pd.isna(b) else f"{b:.0f}" for b in budget[g.index]})
        wanted = sorted({SUITE[int(k)].max_evaluations for k in g["function"]})
        out[entry] = (f"{' / '.join(used)} evaluations per run on {g['function'].nunique()} function(s) "
                      f"where the protocol's MaxFEs is {' / '.join(map(str, wanted))}")  # fmt: skip
    return out


def mark_off_budget(runs: pd.DataFrame) -> tuple[pd.DataFrame, dict[str, str]]:
    """``runs`` with every off-budget entry renamed ``entry (other budget)``; the renamed
    entries with what they used."""
    off = off_budget(runs)
    marked = {entry: entry + OTHER_BUDGET for entry in off}
    return runs.replace({"entry": marked}), {marked[e]: text for e, text in off.items()}


def select_versions(runs: pd.DataFrame, versions: str = "latest") -> tuple[pd.DataFrame, list[str]]:
    """The rows of a folder's per-run frame (column ``code``: the algorithm's short digest,
    ``started_at``) with one code version per entry: the latest (``"latest"``: the version
    of the entry's most recently started run), or each version renamed ``entry [code d]``
    (``"all"``); and one line per entry of several versions saying what was done."""
    notes, keep = [], pd.Series(True, index=runs.index)
    runs = runs.copy()
    for entry, rows in runs.groupby("entry", sort=False):
        if rows["code"].nunique() < 2:
            continue
        order = rows.groupby("code")["started_at"].max().sort_values(kind="stable")
        latest, older = order.index[-1], list(order.index[:-1])
        counts = rows["code"].value_counts()
        if versions == "all":
            runs.loc[rows.index, "entry"] = entry + " [code " + rows["code"] + "]"
            notes.append(f"{entry}: {len(order)} code versions, each ranked as its own entry: "
                         + ", ".join(f"{entry} [code {c}] ({counts[c]} runs)" for c in order.index))  # fmt: skip
            continue
        keep[rows.index[rows["code"] != latest]] = False
        left = ", ".join(f"code {c} ({counts[c]} runs)" for c in older)
        notes.append(f"{entry}: ranked its latest code version, code {latest} ({counts[latest]} runs); left out "
                     f"{len(older)} older version{'s' if len(older) > 1 else ''}: {left}; "
                     "--versions all ranks each version as its own entry")  # fmt: skip
    return runs[keep].reset_index(drop=True), notes


def terminal_lines(league: pd.DataFrame, tests: pd.DataFrame | None, tallies: pd.DataFrame | None, yours: set[str],
                   top: int = TOP) -> list[str]:
    """The ranking as the terminal shows it: the first ``top`` entries and every one of
    the user's, with rank, mean PR and the ``+/=/-`` counts against the reference
    (``tallies``: :func:`rlns.league.stats.counts` of ``tests``)."""
    marks, reference = {}, None
    if tests is not None:
        reference = tests.attrs.get("reference")
        if tallies is not None:
            marks = {r.entry: f"{r.plus}/{r.equal}/{r.minus}" for r in tallies.itertuples()}
    what = f"; +/=/-: run-by-run tests against {reference}" if reference else ""
    lines = [f"ranking by mean peak ratio (20 functions x 5 levels{what})", f"{'rank':>4}  {'mean PR':>7}  {'+/=/-':>8}  entry"]
    shown = [i for i, entry in enumerate(league["entry"]) if i < top or entry in yours]
    for i in shown:
        r = league.iloc[i]
        rank = "-" if pd.isna(r["rank"]) else str(r["rank"])
        mark = "ref" if r["entry"] == reference else marks.get(r["entry"], "")
        missing = f"  (missing {r['missing']})" if r["missing"] else ""
        lines.append(f"{rank:>4}  {r['mean_PR']:7.3f}  {mark:>8}  {r['entry']}{missing}")
    if len(league) > len(shown):
        lines.append(f"      ... and {len(league) - len(shown)} more entries in cec2013.md")
    return lines
