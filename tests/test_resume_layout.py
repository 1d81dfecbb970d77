"""Results written before the package was laid out in subpackages (issue 41) resume under the
new layout: a cell's identity is made of its configuration, never of the pipeline's module
paths (docs/architecture.md, "Stability").

tests/data/resume_2f8a767/ holds the rows ``python -m rlns.run_cli -m problem=himmelblau
algorithm=cde budget.population=20 budget.iterations=5 seeds=2 experiment_name=resume`` (and
the same with ``algorithm=ssa_rlns budget.population=60``) wrote with the code of commit
2f8a767, the last one before the moves."""

from __future__ import annotations

import shutil
import subprocess
import sys

import pytest
from conftest import ROOT
from hydra import compose, initialize_config_dir

from rlns.conf import CONF_DIR
from rlns.config.validation import validate
from rlns.run.experiment import Cell

FROZEN = ROOT / "tests" / "data" / "resume_2f8a767"
CELLS = {  # overrides -> the folder (cfg=<hash>) 2f8a767 wrote them to
    ("algorithm=cde", "budget.population=20"): "algorithm=cde/cfg=1f9bf3c0c4",
    ("algorithm=ssa_rlns", "budget.population=60"): "algorithm=ssa_rlns/cfg=6af59960e9",
}
# cell hashes printed by 2f8a767 for the default budget on himmelblau (of 86 compared at the move)
HASHES = {"cde": "59218e8fb4", "ssa_rlns": "223c082e6e", "hillvallea_rlns": "8c6e4c4159", "rs_cmsa_esii": "53023ab599", "wsa_ic": "52c367283d"}


@pytest.mark.parametrize("algorithm", sorted(HASHES))
def test_a_cells_hash_is_the_one_the_code_before_the_moves_gave(algorithm):
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        v = validate(compose("config", overrides=[f"algorithm={algorithm}", "problem=himmelblau"]))
    assert Cell.from_validated(v, {}).hash == HASHES[algorithm]


def test_rows_written_before_the_moves_are_reused_and_nothing_runs_again(tmp_path):
    shutil.copytree(FROZEN, tmp_path, dirs_exist_ok=True)
    before = {p: p.read_bytes() for p in sorted(tmp_path.rglob("*.parquet"))}
    assert len(before) == 4
    for overrides, folder in CELLS.items():
        out = subprocess.run(
            [sys.executable, "-m", "rlns.cli.run", "problem=himmelblau", *overrides, "budget.iterations=5", "seeds=2",
             f"runner.results_dir={tmp_path}", "experiment_name=resume"],
            capture_output=True, text=True, cwd=ROOT,
        )  # fmt: skip
        assert out.returncode == 0, out.stderr
        assert "reused 2 finished runs of 2" in out.stderr, out.stderr
        assert f"resume/problem=himmelblau/{folder}" in " ".join(out.stdout.split()).replace(" ", ""), out.stdout
    assert {p: p.read_bytes() for p in sorted(tmp_path.rglob("*.parquet"))} == before  # no row added or rewritten
