"""rlns-analyze's figures (rlns/report/figures.py, rlns/report/paper_figures.py, issue 40
item 6): drawn from real runs beside the tables, each file opened and checked for its size
and that it is not blank."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import matplotlib.image as mpimg
from hydra import compose, initialize_config_dir

from rlns.cli import analyze as analyze_cli
from rlns.cli.run import run
from rlns.conf import CONF_DIR
from tests.test_league import _run_cells

PAPER_FIGURES = ("fig4_convergence", "fig5_boxplots", "fig6_boxplots", "fig7_snapshots")


def _assert_drawn(printed: str, png, svg, colours_at_least: int = 5) -> None:
    """Both files written and said; the PNG of a drawn page, the SVG with its paths."""
    assert f"wrote {png}" in printed and f"wrote {svg}" in printed
    image = mpimg.imread(png)
    assert image.shape[0] >= 250 and image.shape[1] >= 500  # a one-panel peak ratio: 297 px high
    ink = (image[..., :3] < 0.9).any(axis=2)  # not white
    assert 0.01 < ink.mean() < 0.9, ink.mean()  # drawn, not a blank or solid page
    colours = {tuple(c) for c in (image[..., :3][ink] * 255).astype(int)[::50]}
    assert len(colours) > colours_at_least  # lines, bars or points of several algorithms, text
    root = ET.parse(svg).getroot()
    assert len(root.findall(".//{http://www.w3.org/2000/svg}path")) > 20


def test_rlns_analyze_draws_peak_ratio_and_convergence_beside_its_tables(cec2013_data_dir, tmp_path, capsys):
    results = tmp_path / "results"
    _run_cells(results, "mine", ["random_search", "cde"], [1, 6], "runner.record_history=true")
    assert analyze_cli.main([str(results / "mine")]) == 0
    printed = capsys.readouterr().out
    for name in ("peak_ratio", "convergence"):
        _assert_drawn(printed, results / f"mine.{name}.png", results / f"mine.{name}.svg")
    assert not any(f"mine.{name}" in printed for name in PAPER_FIGURES)  # CEC 2013 rows: not the paper's experiments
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


def test_a_folder_of_the_papers_experiments_gets_the_papers_figures(cec_data_dir, tmp_path, capsys):
    """Rows of Tables 5-6 cells (two of its algorithms on F1, F4 and F7, at a tiny budget), and a
    Table 7 variant of SSA-RLNS on F1 (sub_n=5) which Fig. 4 must leave out."""
    results = tmp_path / "results"
    for overrides in (["algorithm=ssa_rlns", "algorithm.sub_n=5"], ["algorithm=ssa_rlns"], ["algorithm=cde"]):
        for problem in ("cec2015_f1", "cec2015_f4", "cec2015_f7"):
            with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
                cfg = compose("config", overrides=[
                    "+experiment=tables5_6", f"problem={problem}", *overrides, "seeds=2", "budget.population=50",
                    "budget.iterations=10", "runner.workers=1", "runner.progress=false", f"runner.results_dir={results}",
                    "experiment_name=paper5"])  # fmt: skip
            run(cfg)
    assert analyze_cli.main([str(results / "paper5")]) == 0
    printed = capsys.readouterr().out
    for name in ("peak_ratio", "convergence", *PAPER_FIGURES):
        _assert_drawn(printed, results / f"paper5.{name}.png", results / f"paper5.{name}.svg", 2)
    texts = [t.text for t in ET.parse(results / "paper5.fig4_convergence.svg").getroot().iter("{http://www.w3.org/2000/svg}text")]
    assert {"SSA-RLNS", "CDE"} <= set(texts)  # the legend: the paper's columns, the variant left out
    assert not any(t and "sub_n" in t for t in texts)
