"""runners/benchmarks/find_optima_peers.py (issue 38, item 3): the counting and the judging
behind its table, on Himmelblau (four known minima). No timing is asserted here."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from rlns.problems.toy import _HIMMELBLAU_OPTIMA
from runners.benchmarks import find_optima_peers as peers
from runners.benchmarks.find_optima_target import Case, _himmelblau

HIMMELBLAU = Case("Himmelblau", _himmelblau, [(-6, 6)] * 2, _HIMMELBLAU_OPTIMA)


def test_counted_counts_every_point_and_stops_at_its_limit():
    counted = peers.Counted(_himmelblau, limit=5)
    assert counted(np.array([3.0, 2.0])) == 0.0 and counted.nfev == 1
    assert np.array_equal(counted.many(np.zeros((3, 2))), _himmelblau(np.zeros((3, 2)))) and counted.nfev == 4
    counted(np.zeros(2))
    with pytest.raises(peers.Budget):
        counted(np.zeros(2))
    assert counted.nfev == 5


def test_judged_counts_known_minima_and_false_points():
    exact = _HIMMELBLAU_OPTIMA
    assert peers.judged(HIMMELBLAU, exact, _himmelblau(exact)) == (4, 0)
    # a point 0.1 off a minimum is not it (the match radius is a quarter of the least spacing,
    # at most 0.025 x the box diagonal = 0.42; the value 0.1 off is far above 1e-4)
    off = exact[:1] + 0.1
    assert peers.judged(HIMMELBLAU, off, _himmelblau(off)) == (0, 1)
    two = np.vstack([exact[:1], [[0.0, 0.0]]])
    assert peers.judged(HIMMELBLAU, two, _himmelblau(two)) == (1, 1)
    assert peers.judged(HIMMELBLAU, np.zeros((0, 2)), np.zeros(0)) == (0, 0)


def test_global_points_and_merged():
    X = np.array([[0.0, 0.0], [1.0, 1.0], [1.0005, 1.0], [5.0, 5.0]])
    f = np.array([1.0, 0.0, 0.0005, 0.002])
    Xg, fg = peers.global_points(X, f, 1e-3)
    assert np.array_equal(fg, [0.0, 0.0005])
    Xm, fm = peers.merged(X, f, 1e-3)
    assert np.array_equal(fm, [0.0, 0.002, 1.0]) and np.array_equal(Xm[0], [1.0, 1.0])


def test_the_multistart_spends_exactly_its_budget_and_finds_what_it_reports():
    ms = peers.run_multistart(HIMMELBLAU, seed=0, budget=400)
    assert ms["nfev"] == 400
    found, false = peers.judged(HIMMELBLAU, ms["X"], ms["f"])
    assert 1 <= found <= 4 and false == 0  # every finished descent of Himmelblau ends at a minimum


def test_replace_block_rewrites_only_between_the_markers(tmp_path):
    from runners.benchmarks import replace_block

    doc = tmp_path / "doc.md"
    doc.write_text(f"intro\n{peers.BEGIN}\nold\n{peers.END}\nrest\n")
    replace_block(doc, peers.BEGIN, peers.END, "| new |")
    assert doc.read_text() == f"intro\n{peers.BEGIN}\n| new |\n{peers.END}\nrest\n"
    assert [p.name for p in tmp_path.iterdir()] == ["doc.md"]  # the temporary file was renamed
    doc.write_text("no markers\n")
    with pytest.raises(SystemExit, match="markers"):
        replace_block(doc, peers.BEGIN, peers.END, "x")
    assert doc.read_text() == "no markers\n"


def _row(fo, shgo, ms, at_shgo):
    def side(found):
        return {"found": found, "false": 0, "nfev": 100, "wall": 0.1, "cpu": 0.1}

    at = at_shgo if isinstance(at_shgo, str) else {**side(at_shgo), "success": False}
    return {"fo": {**side(fo), "success": True}, "shgo": side(shgo), "ms": side(ms), "fo_at_shgo": at}


def test_verdict_needs_every_seed_at_least_level_with_each_peer():
    rows = {
        "level": [_row(4, 4, 4, 4), _row(4, 4, 4, 4)],
        "one seed behind shgo": [_row(4, 4, 4, 4), _row(4, 4, 4, 3)],
        "behind the multistart": [_row(3, 2, 4, 2)],
        "refused at shgo's count": [_row(4, 1, 1, "-")],
    }
    results = {name: (dataclasses.replace(HIMMELBLAU, name=name), r) for name, r in rows.items()}
    text = peers.verdict(results)
    assert text.startswith("find_optima finds at least as many known minima as both peers at no more evaluations on 1 of 4")
    assert "behind shgo (at shgo's count): one seed behind shgo, refused at shgo's count;" in text
    assert "behind the multistart: behind the multistart. " in text
    # at the default budget every one of these is level with shgo or ahead
    assert text.endswith("At its default budget (more evaluations than shgo's) it finds at least as many as shgo on "
                         "4 of 4; behind: none.")
    results["behind at the default budget"] = (dataclasses.replace(HIMMELBLAU, name="x"), [_row(3, 4, 3, 4)])
    assert peers.verdict(results).endswith("on 4 of 5; behind: x.")


def test_table_cells_give_spans_means_and_summed_false_points():
    rows = [_row(2, 4, 3, 1), _row(4, 4, 3, 2)]
    rows[1]["fo"].update(nfev=300, false=2)
    rows[1]["fo_at_shgo"]["success"] = True
    line = peers.table({"x": (HIMMELBLAU, rows)}).splitlines()[2]
    assert line.startswith("| Himmelblau | 2 | 4 | 2-4 | 200 | 0.10 / 0.10 | 2 | 2/2 | 4 | 100 |")
    assert line.endswith("| 1-2 in 100 (success 1/2, false 0) |")
    assert peers._at_shgo([_row(4, 4, 4, 4), _row(4, 4, 4, "-")]) == "-"


def test_find_optima_below_its_least_budget_is_a_dash():
    assert peers.run_find_optima(HIMMELBLAU, seed=0, max_evaluations=10) == "-"
