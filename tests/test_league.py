"""The CEC 2013 league (rlns/league/table.py, league_data.py, league_stats.py, league_figure.py):
cells and ranks on synthetic runs, the published files, the run-by-run tests against hand
computations, a user's results folder end to end (small real runs), bad input, and the
+experiment=cec2013 protocol: MaxFEs, the population rule, every budget used."""

from __future__ import annotations

import gzip
import io
import math
import re

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
from hydra import compose, initialize_config_dir

from rlns.run import executors

from rlns.league import table as league
from rlns.league.args import ALGORITHMS

from rlns.league import data as league_data

from rlns.league import stats as league_stats
from rlns.config.validation import validate
from rlns.errors import DataError
from rlns.optimize import minimize
from rlns.cli.run import CONF_DIR, run
from rlns.run.platform import platform_columns
from tests.test_reproduce_runs import ROW, _rows

NO_MEANS = pd.DataFrame(columns=["entry", "kind", "mean_PR", "source"])


def _runs(entry, function, optima, found_per_level_per_seed, kind="yours"):
    """A per-run frame: one row per seed with its five counts."""
    return pd.DataFrame([
        {"entry": entry, "kind": kind, "source": "s", "function": function, "seed": seed, **dict(zip(league_data.FOUND, found)),
         "optima": optima, "evaluations": 50_000, "commit": "abc1234"}
        for seed, found in enumerate(found_per_level_per_seed)
    ])  # fmt: skip


def _cells(entry_pr: dict[str, float], functions=range(1, 21), kind="published"):
    """Cells of entries with one PR on every (function, level)."""
    return pd.DataFrame([
        {"entry": e, "kind": kind, "function": k, "accuracy": a, "PR": pr, "SR": 0.0, "runs": 50, "run_se": np.nan, "source": "x"}
        for e, pr in entry_pr.items() for k in functions for a in league_data.LEVELS
    ])  # fmt: skip


# --- cells and ranks -------------------------------------------------------------------


def test_peak_ratio_and_success_rate_per_cell():
    runs = _runs("a", 1, 2, [(2, 2, 1, 0, 0), (2, 1, 1, 1, 0), (2, 2, 2, 0, 0), (1, 1, 1, 1, 1)])
    cells = league_data.cells_from_runs(runs).set_index("accuracy")
    assert cells.loc["1e-1", "PR"] == 7 / 8 and cells.loc["1e-1", "SR"] == 3 / 4
    assert cells.loc["1e-3", "PR"] == 5 / 8 and cells.loc["1e-3", "SR"] == 1 / 4
    assert cells.loc["1e-5", "PR"] == 1 / 8 and cells.loc["1e-5", "SR"] == 0
    assert set(cells["function"]) == {1} and set(cells["runs"]) == {4}
    per_run = np.array([5 / 10, 5 / 10, 6 / 10, 5 / 10])  # each run's PR averaged over the five levels
    assert cells["run_se"].tolist() == pytest.approx([per_run.std(ddof=1) / 2] * 5)


def test_standard_error_of_the_mean_peak_ratio_combines_the_functions_as_independent():
    runs = pd.concat([_runs("a", 1, 1, [(1,) * 5, (0,) * 5]), _runs("a", 2, 1, [(1,) * 5, (1,) * 5, (0,) * 5, (0,) * 5])])
    table = league.ranking(league_data.cells_from_runs(runs), NO_MEANS, functions=[1, 2])
    se_f1, se_f2 = np.std([1, 0], ddof=1) / np.sqrt(2), np.std([1, 1, 0, 0], ddof=1) / 2
    assert table.loc[0, "mean_PR_se"] == pytest.approx(np.hypot(se_f1, se_f2) / 2)
    assert league_data.cells_from_runs(_runs("b", 1, 1, [(1,) * 5]))["run_se"].isna().all()


def test_ties_share_the_better_rank_and_the_next_entry_skips_it():
    # a tie followed by a lower entry: ranks 1, 2, 2, 4 (method="dense" would give 1, 2, 2, 3)
    cells = _cells({"best": 0.9, "tie_a": 0.7, "tie_b": 0.7, "last": 0.5})
    means = pd.DataFrame([{"entry": "g", "kind": "published", "mean_PR": 0.3, "source": "m.csv"}])
    table = league.ranking(cells, means)
    assert table["entry"].tolist() == ["best", "tie_a", "tie_b", "last", "g"]
    assert table["rank"].tolist() == [1, 2, 2, 4, 5]


def test_ranking_mixes_per_cell_and_mean_only_entries():
    cells = pd.concat([_cells({"ours": 0.6}, kind="rlns"), _cells({"theirs": 0.9})])
    means = pd.DataFrame([{"entry": "g1", "kind": "published", "mean_PR": 0.7, "source": "m.csv"}])
    table = league.ranking(cells, means)
    assert table["entry"].tolist() == ["theirs", "g1", "ours"] and table["rank"].tolist() == [1, 2, 3]
    assert table.loc[2, "mean_PR"] == pytest.approx(0.6) and (table["missing"] == "").all()


def test_an_entry_missing_functions_is_unranked_and_ranked_on_the_common_functions():
    cells = pd.concat([_cells({"full": 0.5}), _cells({"part": 0.8}, functions=[1, 2, 3, 7], kind="yours")])
    table = league.ranking(cells, NO_MEANS).set_index("entry")
    assert pd.isna(table.loc["part", "rank"]) and table.loc["full", "rank"] == 1
    assert table.loc["part", "missing"] == "F4-F6, F8-F20" and table.loc["part", "mean_PR"] == pytest.approx(0.8)
    common = league.ranking(cells, NO_MEANS, functions=[1, 2, 3, 7])
    assert common["entry"].tolist() == ["part", "full"] and common["rank"].tolist() == [1, 2]


def test_span_names_runs_of_functions():
    assert league.span([1, 2, 3, 5, 7, 8]) == "F1-F3, F5, F7-F8" and league.span([]) == ""


# --- the published entrants -----------------------------------------------------------


def test_published_results_are_read_with_their_sources(cec2013_data_dir):
    cells, gecco = league_data.published_cells(cec2013_data_dir.parent / "competition")
    entries = cells.groupby("entry")
    assert len(entries) == 14 + 6 + 5 and set(entries.size()) == {100}
    assert set(cells["kind"]) == {"published"} and cells["source"].str.startswith("competition/20").all()
    means = cells.groupby("entry")["PR"].mean()
    assert means["NMMSO (2015)"] == pytest.approx(0.822, abs=5e-4)  # the mean of its 20 x 5 PR matrix
    # the organisers' slides (competition/2020/README.txt): 0.9063, 0.8922
    assert means["RS-CMSA-ESII (2020)"] == pytest.approx(0.9063, abs=5e-5) and means["GaMeDE (2020)"] == pytest.approx(0.8922, abs=1e-4)
    ansgaii = cells[cells["entry"] == "ANSGAII (2013)"].set_index(["function", "accuracy"])
    assert ansgaii.loc[(1, "1e-1"), "SR"] == 0.86 and ansgaii.loc[(20, "1e-5"), "SR"] == 0.0
    assert len(gecco) == 19 and gecco.set_index("entry").loc["HillVallEA19 (GECCO 2016-19)", "mean_PR"] == pytest.approx(0.8916, abs=1e-4)


def test_the_2020_runs_give_the_published_matrices(cec2013_data_dir):
    competition = cec2013_data_dir.parent / "competition"
    runs = league_data.published_runs(competition)
    assert runs.groupby("entry").size().tolist() == [1000] * 5
    from_runs = league_data.cells_from_runs(runs).set_index(["entry", "function", "accuracy"])
    published = league_data.published_cells(competition)[0].set_index(["entry", "function", "accuracy"])
    joined = from_runs.merge(published, left_index=True, right_index=True, suffixes=("", "_file"))
    assert len(joined) == 500
    assert np.abs(joined["PR"] - joined["PR_file"]).max() <= 5e-5  # the files hold 4 decimals
    assert np.abs(joined["SR"] - joined["SR_file"]).max() <= 5e-5


def test_missing_competition_folder_names_it(tmp_path):
    with pytest.raises(DataError, match="competition"):
        league_data.published_cells(tmp_path / "competition")


# --- the run-by-run tests ---------------------------------------------------------------


def test_holm_matches_a_hand_computation():
    # sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1 = 0.02, 0.03, 0.06, 0.04; running max 0.02, 0.03, 0.06, 0.06
    adjusted = league_stats.holm(np.array([0.01, 0.04, 0.03, 0.005]))
    assert adjusted == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert league_stats.holm(np.array([0.5, 0.9])) == pytest.approx([1.0, 1.0])  # capped at 1


def _level_runs(entry, function, totals, optima=5):
    """Runs whose five counts sum to each of ``totals`` (run PR = total / (5 optima))."""
    rows = [tuple(t // 5 + (1 if j < t % 5 else 0) for j in range(5)) for t in totals]
    return _runs(entry, function, optima, rows)


def test_rank_sum_tests_and_holm_against_a_hand_computation():
    # F1: no ties, 4 runs each, complete separation: U = 16, exact two-sided p = 2 / C(8, 4)
    # F2: equal samples, p = 1. Holm over the two: 2 * 2/70 = 0.0571 > 0.05, so "=" on F1 too
    runs = pd.concat([_level_runs("ref", 1, [25, 24, 23, 22]), _level_runs("other", 1, [10, 9, 8, 7]),
                      _level_runs("ref", 2, [5] * 4), _level_runs("other", 2, [5] * 4)])  # fmt: skip
    table = league_stats.compare(runs, "ref").set_index("function")
    assert table.loc[1, "U"] == 16 and table.loc[1, "p"] == pytest.approx(2 / math.comb(8, 4))
    assert table.loc[2, "p"] == 1.0 and table.loc[1, "p_holm"] == pytest.approx(4 / 70)
    assert table["outcome"].tolist() == ["=", "="]
    alone = league_stats.compare(runs[runs["function"] == 1], "ref")  # one comparison: 2/70 < 0.05
    assert alone["outcome"].tolist() == ["+"]
    swapped = league_stats.compare(runs[runs["function"] == 1], "other")
    assert swapped["outcome"].tolist() == ["-"] and swapped.loc[0, "U"] == 0


def test_rank_sum_test_with_ties_against_the_normal_approximation_by_hand():
    # run PRs: ref 1, 1, 0.5; other 0.5, 0, 0. Mid-ranks 5.5, 5.5, 3.5 | 3.5, 1.5, 1.5:
    # U = 14.5 - 6 = 8.5, mean 4.5, variance 9/12 * (7 - 18/30) = 4.8 (tie-corrected),
    # z = (8.5 - 4.5 - 0.5) / sqrt(4.8) with the continuity correction, p = erfc(z / sqrt 2)
    runs = pd.concat([_runs("ref", 1, 2, [(2,) * 5, (2,) * 5, (1,) * 5]), _runs("x", 1, 2, [(1,) * 5, (0,) * 5, (0,) * 5])])
    row = league_stats.compare(runs, "ref").iloc[0]
    z = (8.5 - 4.5 - 0.5) / math.sqrt(4.8)
    assert row["U"] == 8.5 and row["p"] == pytest.approx(math.erfc(z / math.sqrt(2)), rel=1e-12)
    assert row["p_holm"] == row["p"] and row["outcome"] == "="  # p = 0.110


def test_a_reference_sharing_no_function_is_still_named():
    runs = pd.concat([_runs("ref", 1, 2, [(2,) * 5]), _runs("x", 2, 2, [(1,) * 5])])
    tests = league_stats.compare(runs, "ref")
    assert tests.empty and "## Run-by-run tests against ref" in league.markdown(
        league_data.cells_from_runs(runs), league.ranking(league_data.cells_from_runs(runs), NO_MEANS), "t", tests=tests)


def test_counts_of_outcomes_per_entry():
    table = pd.DataFrame({"entry": ["a", "a", "a", "b"], "outcome": ["+", "+", "-", "="]})
    out = league_stats.counts(table).set_index("entry")
    assert out.loc["a"].tolist() == [2, 0, 1] and out.loc["b"].tolist() == [0, 1, 0]


# --- a user's results folder, end to end ------------------------------------------------


def _run_cells(results, experiment, algorithms, functions, *extra):
    for algorithm in algorithms:
        for k in functions:
            with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
                cfg = compose("config", overrides=[
                    "+experiment=cec2013", f"algorithm={algorithm}", f"problem.function={k}", "seeds=3",
                    "budget.evaluations=2000", "runner.workers=1", "runner.progress=false",
                    f"runner.results_dir={results}", f"experiment_name={experiment}", *extra])  # fmt: skip
            run(cfg)


@pytest.fixture(scope="module")
def user_results(cec2013_data_dir, tmp_path_factory):
    """Small real runs: random_search and cde on F1, F2 and F6, 3 seeds at 2000 evaluations."""
    results = tmp_path_factory.mktemp("user") / "results"
    _run_cells(results, "mine", ["random_search", "cde"], [1, 2, 6])
    return results / "mine"


def test_a_users_folder_is_ranked_beside_everyone_under_the_working_directory(user_results, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert league.main([str(user_results), "--other-budgets"]) == 0  # 2000 evaluations: tested only when asked
    out = tmp_path / "results" / "league"
    assert sorted(p.name for p in out.iterdir()) == ["cec2013.csv", "cec2013.md", "cec2013.png", "cec2013_tests.csv"]
    text = (out / "cec2013.md").read_text()
    assert "| F3-F5, F7-F20 |" in text and "## Ranking on the common functions (F1-F2, F6, x 5 levels)" in text
    assert "cde (yours) (other budget)" in text and "random_search (yours) (other budget)" in text  # apart from rlns's cde
    assert "| hillvallea | **rlns** | 0.881 | 0.001 | 50 |" in text and "RS-CMSA-ESII (2020)" in text
    tests = pd.read_csv(out / "cec2013_tests.csv")
    assert set(tests["reference"]) == {"cde (yours) (other budget)"} and set(tests["function"]) == {1, 2, 6}
    assert {"random_search (yours) (other budget)", "GaMeDE (2020)"} <= set(tests["entry"])
    assert tests["p"].notna().all()  # equal samples (PR 0 everywhere on F6) give p = 1 whatever scipy's version
    assert tests["p_holm"].tolist() == pytest.approx(league_stats.holm(tests["p"].to_numpy()).tolist())
    assert "Not tested (means only, no per-run data): " in text and "NMMSO (2015)" in text.split("Not tested")[1]
    assert (out / "cec2013.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    cells = pd.read_csv(out / "cec2013.csv")
    mine = cells[(cells["entry"] == "cde (yours) (other budget)") & (cells["function"] != "mean")]
    assert len(mine) == 15 and set(mine["runs"]) == {3}


def test_reference_and_output_options(user_results, tmp_path):
    argv = ["--results", str(user_results), "--reference", "GaMeDE (2020)", "--output", str(tmp_path / "o"), "--no-figure"]
    assert league.main([*argv, "--other-budgets"]) == 0
    tests = pd.read_csv(tmp_path / "o" / "cec2013_tests.csv")
    assert set(tests["reference"]) == {"GaMeDE (2020)"} and not (tmp_path / "o" / "cec2013.png").exists()
    on_f6 = tests[(tests["entry"] == "cde (yours) (other budget)") & (tests["function"] == 6)].iloc[0]
    assert on_f6["mean_reference"] > on_f6["mean"] and on_f6["outcome"] in "+="


def test_export_runs_writes_the_compact_table_the_package_reads(user_results, tmp_path, monkeypatch):
    path = tmp_path / "league_runs.csv.gz"
    assert league.main(["export-runs", str(user_results), "--output", str(path)]) == 0
    table = pd.read_csv(io.BytesIO(gzip.decompress(path.read_bytes())), dtype={"platform": str})  # '17868582e1' is a digest
    assert table.columns.tolist() == ["entry", "function", "seed", *league_data.FOUND, "optima", "evaluations", "commit",
                                      "budget", *league_data.PLATFORM_COLUMNS]  # fmt: skip
    assert len(table) == 2 * 3 * 3 and set(table["evaluations"]) == {2000} and set(table["budget"]) == {2000}
    here = platform_columns()
    assert set(table["platform"]) == {here["platform"]} and set(table["platform_simd"]) == {here["platform_simd"]}
    monkeypatch.setattr(league_data, "_package_file", lambda name: tmp_path / name)
    shipped = league_data.shipped_runs()
    assert set(shipped["kind"]) == {"rlns"} and len(shipped) == 18 and set(shipped["platform"]) == {here["platform"]}
    from_folder = league_data.folder_runs([user_results])
    assert shipped[league_data.FOUND].to_numpy().tolist() == from_folder[league_data.FOUND].to_numpy().tolist()
    runs = league.inputs_and_shipped([])
    assert set(runs["entry"]) == {"cde", "random_search"} and set(runs["kind"]) == {"rlns"}


def test_export_runs_update_replaces_the_folders_entries_and_keeps_the_others(user_results, tmp_path, capsys):
    path = tmp_path / "league_runs.csv.gz"
    assert league.main(["export-runs", str(user_results), "--update", "--output", str(path)]) == 2
    assert "--update: no runs table at --output" in capsys.readouterr().err and not path.exists()
    old = league_data.folder_runs([user_results]).pipe(lambda r: r.assign(seed=r["seed"] + 10))
    old = pd.concat([old, old[old["entry"] == "cde"].assign(entry="ssa")])
    path.write_bytes(league_data.runs_table_bytes(old))  # an earlier table: cde, random_search (other seeds), ssa
    assert league.main(["export-runs", str(user_results), "--update", "--output", str(path)]) == 0
    table = pd.read_csv(io.BytesIO(gzip.decompress(path.read_bytes())))
    assert table.groupby("entry").size().to_dict() == {"cde": 9, "random_search": 9, "ssa": 9}
    assert set(table.loc[table["entry"] != "ssa", "seed"]) == {0, 1, 2}  # the folders' entries replaced whole
    assert set(table.loc[table["entry"] == "ssa", "seed"]) == {10, 11, 12}  # the entry they lack kept as it was


def test_shipped_league_has_every_rlns_entry_its_shipped_runs_first_and_no_tests(cec2013_data_dir, tmp_path):
    assert league.main(["--shipped", "--output", str(tmp_path), "--no-figure"]) == 0
    text = (tmp_path / "cec2013.md").read_text()
    assert "Run-by-run tests" not in text and "| ssa_rlns_hv | **rlns** |" in text and not (tmp_path / "cec2013_tests.csv").exists()
    shipped = set(league_data.shipped_runs()["entry"])
    assert {"cde", "ssa", "random_search", "eo_rlns", "pso_rlns"} <= shipped  # per-run counts (rlns/data/league_runs.csv.gz)
    assert set(re.findall(r"^\| \d+ \| (\S+) \| \*\*rlns\*\* \|", text, flags=re.M)) == shipped  # every rlns entry, from its runs
    for entry in shipped:
        row = re.search(rf"^\| \d+ \| {entry} \| \*\*rlns\*\* \|.*$", text, flags=re.M).group(0)
        assert row.endswith("| 50 |  | rlns/data/league_runs.csv.gz |")


# --- a fair league (issue 40 item 2, 3, 8, 11) -------------------------------------------


def test_an_entry_at_another_budget_is_marked_named_and_left_out_of_the_tests(user_results, tmp_path, capsys):
    out = tmp_path / "o"
    assert league.main([str(user_results), "--reference", "cde", "--output", str(out), "--no-figure"]) == 0
    printed = capsys.readouterr().out
    assert ("note: cde (yours) (other budget): 2000 evaluations per run on 3 function(s) where the protocol's MaxFEs is "
            "50000 / 200000; left out of the run-by-run tests (--other-budgets tests it)") in printed  # fmt: skip
    tests = pd.read_csv(out / "cec2013_tests.csv")
    assert set(tests["reference"]) == {"cde"} and not any("yours" in e for e in tests["entry"])
    assert "GaMeDE (2020)" in set(tests["entry"])  # the protocol's entries are still tested
    text = (out / "cec2013.md").read_text()
    assert "| random_search (yours) (other budget) | **yours** |" in text.replace("|  | ", "| ")
    assert "| cde | **rlns** |" in text  # the shipped rows are at the protocol's budget: not marked
    cells = pd.read_csv(out / "cec2013.csv")
    assert {"cde (yours) (other budget)", "random_search (yours) (other budget)"} <= set(cells["entry"])  # the figure's rows
    assert league.main([str(user_results), "--output", str(out), "--no-figure"]) == 0  # the default reference: off budget
    assert "no run-by-run tests: the reference cde (yours) (other budget) ran at another budget" in capsys.readouterr().out


def test_the_terminal_shows_the_ranking_top_ten_and_the_users_entries_then_the_files(user_results, tmp_path, capsys):
    assert league.main([str(user_results), "--other-budgets", "--output", str(tmp_path / "o"), "--no-figure"]) == 0
    printed = capsys.readouterr().out.splitlines()
    head = printed.index("ranking by mean peak ratio (20 functions x 5 levels; +/=/-: run-by-run tests against cde (yours) (other budget))")
    rows = printed[head + 2 : head + 14]
    assert [int(r.split()[0]) for r in rows[:10]] == sorted(int(r.split()[0]) for r in rows[:10]) and rows[0].split()[0] == "1"
    mine = {r.split(maxsplit=3)[-1].split("  (missing")[0]: r.split() for r in rows[10:]}
    assert set(mine) == {"cde (yours) (other budget)", "random_search (yours) (other budget)"}
    assert mine["cde (yours) (other budget)"][2] == "ref" and re.fullmatch(r"\d+/\d+/\d+", mine["random_search (yours) (other budget)"][2])
    assert re.fullmatch(r" +\.\.\. and \d+ more entries in cec2013.md", printed[head + 14]) and printed[-1].startswith("wrote ")


def test_finished_runs_are_ranked_without_the_cec2013_data(user_results, tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("RLNS_CEC2013_DATA")
    assert league.main([str(user_results), "--output", str(tmp_path / "o"), "--no-figure"]) == 0
    printed = capsys.readouterr().out
    assert "note: published entrants left out: no CEC 2013 data configured" in printed
    table = pd.read_csv(tmp_path / "o" / "cec2013.csv")
    assert set(table["kind"]) == {"yours", "rlns"} and "hillvallea" in set(table["entry"])


WALK = """
from rlns.algorithms.base import Algorithm, State


class Walk(Algorithm):
    name = "walk"

    def init(self, task):
        X = task.problem.sample_uniform(task.population, task.rng)
        return State(X=X, f=task.evaluate(X))

    def step(self, task, state):
        X = task.problem.sample_uniform(task.population, task.rng)
        f = task.evaluate(X)
        better = f < state.f
        state.X[better], state.f[better] = X[better], f[better]
        return state
"""


def test_an_edited_algorithm_rerun_in_its_folder_ranks_its_latest_version_or_each(cec2013_data_dir, tmp_path, capsys):
    walk = tmp_path / "walk.py"
    walk.write_text(WALK)
    results = tmp_path / "results"
    _run_cells(results, "mine", ["custom"], [1, 2], f"++algorithm.target={walk}:Walk")
    walk.write_text(WALK + "# an edit\n")  # the documented way: the edit makes new cells (the code is in the cell hash)
    _run_cells(results, "mine", ["custom"], [1], f"++algorithm.target={walk}:Walk")
    codes = league_data.folder_runs([results / "mine"], versions="all")["entry"].value_counts().to_dict()
    (old, n_old), (new, n_new) = sorted(codes.items(), key=lambda kv: -kv[1])
    assert (n_old, n_new) == (6, 3)
    old, new = (e.split("[code ")[1].split("]")[0] for e in (old, new))
    capsys.readouterr()
    walk.unlink()  # the plug-in's code no longer importable: its rows are ranked all the same
    assert league.main([str(results / "mine"), "--output", str(tmp_path / "o"), "--no-figure"]) == 0
    assert (f"note: walk: ranked its latest code version, code {new} (3 runs); left out 1 older version: code {old} (6 runs); "
            "--versions all ranks each version as its own entry") in capsys.readouterr().out  # fmt: skip
    ranked = pd.read_csv(tmp_path / "o" / "cec2013.csv")
    assert set(ranked.loc[ranked["kind"] == "yours", "function"]) == {"1", "mean"}  # the latest version's runs only
    assert league.main([str(results / "mine"), "--versions", "all", "--output", str(tmp_path / "a"), "--no-figure"]) == 0
    ranked = pd.read_csv(tmp_path / "a" / "cec2013.csv")
    entries = set(ranked.loc[ranked["kind"] == "yours", "entry"])
    assert entries == {f"walk [code {old}] (other budget)", f"walk [code {new}] (other budget)"}


def test_the_shipped_rows_name_their_platform_as_unrecorded_and_a_folders_by_digest(user_results, tmp_path):
    assert league.main([str(user_results), "--output", str(tmp_path / "o"), "--no-figure"]) == 0
    text = (tmp_path / "o" / "cec2013.md").read_text()
    here = platform_columns()
    assert f"{here['platform']} (AMD" in text or f"{here['platform']} (" in text
    assert f"numpy {here['platform_simd']}" in text and "unrecorded (17000 runs written, or exported, before the platform was kept)" in text
    section = text.split("## Platforms of the runs")[1].split("\n## ")[0]
    assert f"| cde (yours) (other budget) | {here['platform']} | {here['platform_simd']} | 9 |" in section
    assert "| hillvallea | unrecorded |  | 1000 |" in section


# --- bad input: one line, exit 2 or 1, nothing written ------------------------------------


def _refused(capsys, tmp_path, argv, status, words):
    out = tmp_path / "out"
    assert league.main([*argv, "--output", str(out)]) == status
    text = capsys.readouterr().out.strip()
    assert len(text.splitlines()) == 1 and words in text and "Traceback" not in text
    assert not out.exists()


def test_a_folder_without_cec2013_rows_is_refused(cec2013_data_dir, tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    _refused(capsys, tmp_path, [str(tmp_path / "empty")], 1, "no CEC 2013 rows")
    _refused(capsys, tmp_path, [str(tmp_path / "absent")], 2, "results folder not found")


def test_rows_of_mixed_data_instances_are_refused(user_results, tmp_path, capsys):
    import shutil

    folder = tmp_path / "mixed"
    shutil.copytree(user_results, folder)
    first = sorted(folder.rglob("seed=00000.parquet"))[0]
    table = pq.read_table(first)
    instance = table.column("instance")[0].as_py().replace('"sha256": "', '"sha256": "0')
    moved = table.set_column(table.schema.get_field_index("instance"), "instance", [[instance]])
    pq.write_table(moved.replace_schema_metadata(table.schema.metadata), first)
    _refused(capsys, tmp_path, [str(folder)], 1, "data instances")


def test_a_cell_of_rlns_own_code_versions_ranks_the_latest(user_results, tmp_path, capsys):
    # rlns's own algorithms keep their code digest in the row, not the cell: a cell pooling
    # two versions (a resume after an edit of rlns) ranks the latest, as a plug-in's
    import json
    import shutil

    folder = tmp_path / "mixed_code"
    shutil.copytree(user_results, folder)
    first = sorted(folder.rglob("seed=00000.parquet"))[0]
    table = pq.read_table(first)
    code = json.loads(table.column("algorithm_code")[0].as_py())
    code["digest"] = "0" * 64
    table = table.set_column(table.schema.get_field_index("algorithm_code"), "algorithm_code", [[json.dumps(code)]])
    table = table.set_column(table.schema.get_field_index("started_at"), "started_at", [["2099-01-01T00:00:00+00:00"]])
    pq.write_table(table.replace_schema_metadata(table.schema.metadata), first)
    algorithm = table.column("algorithm")[0].as_py()
    runs = league_data.folder_runs([folder])
    assert len(runs[runs["entry"] == algorithm]) == 1 and set(runs.loc[runs["entry"] == algorithm, "code"]) == {"0" * 12}


def test_an_algorithm_of_two_experiments_is_two_entries_and_two_configs_of_one_are_refused(user_results, tmp_path, capsys):
    import shutil

    results = tmp_path / "results"
    shutil.copytree(user_results, results / "mine")
    _run_cells(results, "other", ["cde"], [1])
    runs = league_data.folder_runs([results])
    assert set(runs["entry"]) == {"cde (mine)", "cde (other)", "random_search"}
    _run_cells(results, "other", ["cde"], [1], "algorithm.scale_factor=0.5")  # a variant in the same experiment
    capsys.readouterr()  # the runs' own tables
    _refused(capsys, tmp_path, [str(results)], 1, "cde (other) on cec2013_f1: runs of 2 configs")


def test_bad_options_are_refused(user_results, tmp_path, capsys):
    _refused(capsys, tmp_path, [], 2, "give exactly one of")
    _refused(capsys, tmp_path, [str(user_results), "--scale", "quick"], 2, "give exactly one of")
    _refused(capsys, tmp_path, [str(user_results), "--reference", "nope"], 2, "--reference: 'nope' has no per-run data")
    _refused(capsys, tmp_path, ["--scale", "quick", "--algorithms", "nope", "--tables-only"], 2, "--algorithms: unknown ['nope']")
    _refused(capsys, tmp_path, ["--scale", "quick", "--algorithms", "cde", "--workers", "0"], 2, "--workers: 0; allowed: a whole number >= 1")


def test_tables_only_without_runs_says_so(cec2013_data_dir, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _refused(capsys, tmp_path, ["--scale", "quick", "--algorithms", "cde", "--tables-only"], 1, "no runs of the quick league here")


def test_the_league_scale_writes_the_files_rlns_run_writes_in_one_pool_and_resumes(cec2013_data_dir, tmp_path, monkeypatch, capsys):
    # F1 and F6 of two entries at the quick scale: one campaign on two workers, then again
    monkeypatch.setattr(league, "FUNCTIONS", [1, 6])
    (tmp_path / "league").mkdir()
    monkeypatch.chdir(tmp_path / "league")
    argv = ["--scale", "quick", "--algorithms", "random_search,cde", "--no-figure"]
    try:
        assert league.main(argv) == 0
        first = capsys.readouterr().out
        assert league.main(argv) == 0
        again = capsys.readouterr().out
    finally:
        executors._close_pool()
    assert "league: 4 cells, 8 runs made, 0 reused" in first and "league: 4 cells, 0 runs made, 8 reused" in again
    assert "cde: " in first and "min CPU of its runs made" in first
    assert "min CPU of its runs made" not in again  # nothing made: no entry's line
    _run_cells(tmp_path / "cli", "cec2013_quick", ["random_search", "cde"], [1, 6], "seeds=2", "budget.evaluations=20000")
    ours, theirs = _rows(tmp_path / "league" / "results" / "cec2013_quick"), _rows(tmp_path / "cli" / "cec2013_quick")
    assert len(ours) == 8 and ours.file.tolist() == theirs.file.tolist()  # the same cells and seeds
    for column in ROW:
        assert ours[column].map(repr).tolist() == theirs[column].map(repr).tolist(), column  # to the bit
    cells = pd.read_csv(tmp_path / "league" / "results" / "quick_tables" / "cec2013.csv")
    assert set(cells.loc[(cells["entry"] == "cde (other budget)") & (cells["function"] != "mean"), "function"]) == {"1", "6"}


def test_a_portable_league_restarts_with_the_pins_and_never_runs_without_them(cec2013_data_dir, tmp_path, monkeypatch, capsys):
    # RLNS_PORTABLE=1: the league restarts itself with the pins, as rlns-run does (the exec
    # recorded here); a process without them (the restart faked) stops before any run
    from rlns.run.platform import PORTABLE_ENV, PORTABLE_FLAG

    restarts = []
    monkeypatch.setattr(league, "exec_portable", restarts.append)
    monkeypatch.setattr(league, "FUNCTIONS", [1])
    monkeypatch.setenv(PORTABLE_FLAG, "1")
    monkeypatch.delenv(next(iter(PORTABLE_ENV)), raising=False)
    monkeypatch.chdir(tmp_path)
    argv = ["--scale", "quick", "--algorithms", "random_search", "--no-figure"]
    assert league.main(argv) == 2
    assert restarts == [["-m", "rlns.league", *argv]]
    assert "runner.portable: runner.portable=true needs a process started with" in capsys.readouterr().out
    assert not list(tmp_path.rglob("seed=*.parquet"))


def test_the_league_scale_counts_only_the_cells_of_the_current_config(user_results, tmp_path, monkeypatch):
    # runs of +experiment=cec2013 at the quick scale's experiment name, one at another budget
    monkeypatch.chdir(tmp_path)
    _run_cells(tmp_path / "results", "cec2013_quick", ["cde"], [1], "seeds=2", "budget.evaluations=20000")
    _run_cells(tmp_path / "results", "cec2013_quick", ["cde"], [2])  # 2000 evaluations: another cell hash
    assert league.main(["--scale", "quick", "--algorithms", "cde", "--tables-only", "--no-figure"]) == 0
    cells = pd.read_csv(tmp_path / "results" / "quick_tables" / "cec2013.csv")
    cde = cells[(cells["entry"] == "cde (other budget)") & (cells["function"] != "mean")]
    assert set(cde["function"]) == {"1"} and set(cde["runs"]) == {2}


# --- the protocol -------------------------------------------------------------------------


def _validated(*overrides):
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        return validate(compose("config", overrides=["+experiment=cec2013", *overrides]))


@pytest.mark.parametrize(("function", "evaluations", "population"), [(1, 50_000, 125), (6, 200_000, 500), (20, 400_000, 1000)])
def test_experiment_runs_every_function_at_its_maxfes_with_the_population_rule(cec2013_data_dir, function, evaluations, population):
    v = _validated("algorithm=ssa_rlns", f"problem.function={function}")
    assert v.budget.evaluations == evaluations and v.budget.population == population and v.budget.iterations is None
    assert v.metrics.method == "cec2013" and v.metrics.radius is None and len(v.seeds) == 50


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_every_algorithm_uses_exactly_the_maxfes_of_cec2013_f1(cec2013_data_dir, algorithm):
    v = _validated(f"algorithm={algorithm}", "problem.function=1")
    res = minimize(v.algorithm, v.problem, population=v.budget.population, seed=0, max_evaluations=v.budget.evaluations)
    if v.algorithm.finished(res.state):  # HillVallEA's restart scheme may end before MaxFEs
        assert res.evaluations <= 50_000
    else:
        assert res.evaluations == 50_000
    assert np.isfinite(res.f).any()
    assert len(v.problem.result_columns(res.X, res.f)) == 5


def test_markdown_has_the_ranking_and_every_cell_of_each_entry_with_runs():
    runs = pd.concat([_runs("a", 1, 2, [(2, 2, 2, 2, 1)] * 3), _runs("a", 2, 5, [(5, 4, 3, 2, 1)] * 3)])
    ours = league_data.cells_from_runs(runs)
    published = _cells({"p (2013)": 1.0}, functions=[1, 2])
    cells = pd.concat([ours, published])
    table = league.ranking(cells, NO_MEANS, functions=[1, 2])
    text = league.markdown(cells, table, "t")
    assert "| 1 | p (2013) | published | 1.000 |  | 50 |  | x |" in text
    # (1 + 1 + 1 + 1 + 0.5 + 1 + 0.8 + 0.6 + 0.4 + 0.2) / 10; identical runs: standard error 0
    assert "| 2 | a | **yours** | 0.750 | 0.000 | 3 |  | s |" in text
    assert "| F2 | 1.000 (1.00) | 0.800 (0.00) | 0.600 (0.00) | 0.400 (0.00) | 0.200 (0.00) | 3 | 0.000 | 50000 |" in text
