"""rlns-analyze's figures (rlns/report/figures.py, issue 40 item 6): drawn from real runs
beside the tables, each file opened and checked for its size and that it is not blank."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import matplotlib.image as mpimg

from rlns import analyze_cli
from tests.test_league import _run_cells


def test_rlns_analyze_draws_peak_ratio_and_convergence_beside_its_tables(cec2013_data_dir, tmp_path, capsys):
    results = tmp_path / "results"
    _run_cells(results, "mine", ["random_search", "cde"], [1, 6], "runner.record_history=true")
    assert analyze_cli.main([str(results / "mine")]) == 0
    printed = capsys.readouterr().out
    for name in ("peak_ratio", "convergence"):
        png, svg = results / f"mine.{name}.png", results / f"mine.{name}.svg"
        assert f"wrote {png}" in printed and f"wrote {svg}" in printed
        image = mpimg.imread(png)
        assert image.shape[0] >= 300 and image.shape[1] >= 500
        ink = (image[..., :3] < 0.9).any(axis=2)  # not white
        assert 0.01 < ink.mean() < 0.9, ink.mean()  # drawn, not a blank or solid page
        colours = {tuple(c) for c in (image[..., :3][ink] * 255).astype(int)[::50]}
        assert len(colours) > 5  # lines or bars of several algorithms, text
        root = ET.parse(svg).getroot()
        assert len(root.findall(".//{http://www.w3.org/2000/svg}path")) > 20
    texts = [t.text for t in ET.parse(results / "mine.convergence.svg").getroot().iter("{http://www.w3.org/2000/svg}text")]
    assert texts.count("optima found") == 2 and texts.count("best value (minimised)") == 2  # F1, F6: both rows
    assert {"CDE (3 runs)", "random_search (3 runs)"} <= set(texts)


def test_no_figures_writes_the_tables_only(cec2013_data_dir, tmp_path):
    results = tmp_path / "results"
    _run_cells(results, "mine", ["random_search"], [1])
    assert analyze_cli.main([str(results / "mine"), "--no-figures"]) == 0
    assert sorted(p.name for p in results.iterdir() if p.is_file()) == ["mine.summary.csv", "mine.summary.md"]


def test_help_names_the_compact_command(capsys):
    import pytest

    with pytest.raises(SystemExit):
        analyze_cli.main(["--help"])
    assert "rlns-analyze compact RESULTS_FOLDER: merge the per-run files" in " ".join(capsys.readouterr().out.split())
