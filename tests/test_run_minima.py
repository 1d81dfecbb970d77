"""rlns-run on a problem without known optima (problem=function) lists the minima its runs
found (rlns.report.tables.minima_lines; issue 40 item 10): Himmelblau's four, each at its value."""

from __future__ import annotations

import re

import numpy as np
from hydra import compose, initialize_config_dir

import rlns.config  # noqa: F401  (registers run_schema, which compose needs)
from rlns.cli.run import CONF_DIR, run

HIMMELBLAU = "def himmelblau(x):\n    return (x[0] ** 2 + x[1] - 11) ** 2 + (x[0] + x[1] ** 2 - 7) ** 2\n"
MINIMA = np.array([[3.0, 2.0], [-2.805118, 3.131312], [-3.779310, -3.283186], [3.584428, -1.848126]])


def test_a_function_problem_prints_the_minima_found(tmp_path, capsys):
    (tmp_path / "him.py").write_text(HIMMELBLAU)
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=[
            "problem=function", f"problem.target={tmp_path / 'him.py'}:himmelblau", "problem.bounds=[[-6,6],[-6,6]]",
            "seeds=2", "budget.evaluations=6000", "runner.workers=1", "runner.progress=false",
            f"runner.results_dir={tmp_path / 'results'}"])  # fmt: skip
    run(cfg)
    out = capsys.readouterr().out
    head = re.search(r"minima found: (\d+) distinct in the final populations of 2 runs \(merged within 0.17\), best first", out)
    assert head, out
    listed = re.findall(r"^  f = (\S+)  at \[(\S+), (\S+)\]  \((\d) of 2 runs\)$", out, flags=re.M)
    assert len(listed) == min(int(head.group(1)), 10)
    values = [float(v) for v, *_ in listed]
    assert values == sorted(values)  # best first
    best4 = np.array([[float(a), float(b)] for _, a, b, _ in listed[:4]])
    gaps = np.linalg.norm(best4[:, None] - MINIMA[None], axis=2).min(axis=0)
    assert (gaps < 0.1).all(), best4  # the four minima, one each (6000 evaluations: within ~0.03 measured)
