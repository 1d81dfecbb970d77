"""Hydra's submitit launcher (the path to Slurm) exercised locally with submitit_local: a
sweep gives the same files, seed for seed, as the plain local runner."""

from __future__ import annotations

import pyarrow.parquet as pq

from tests.conftest import require_extra  # noqa: E402

require_extra("hydra_plugins.hydra_submitit_launcher", "slurm")

from tests.reliability.helpers import rlns_run, run_files  # noqa: E402


def test_submitit_local_sweep_matches_local(tmp_path):
    common = ["algorithm=pso,eo", "problem=himmelblau", "seeds=2", "budget.population=50", "budget.iterations=10"]
    out = rlns_run(tmp_path / "submitit", "-m", "hydra/launcher=submitit_local", *common)
    assert out.returncode == 0, out.stderr
    assert rlns_run(tmp_path / "local", "-m", *common, "runner.workers=1").returncode == 0
    a = {p.relative_to(tmp_path / "submitit"): p for p in run_files(tmp_path / "submitit")}
    b = {p.relative_to(tmp_path / "local"): p for p in run_files(tmp_path / "local")}
    assert sorted(a) == sorted(b) and len(a) == 4
    for rel in a:
        assert pq.read_table(a[rel]).to_pylist()[0]["final_X"] == pq.read_table(b[rel]).to_pylist()[0]["final_X"]


def test_slurm_preset_composes(tmp_path):
    # the shipped preset resolves against the submitit_slurm schema (no cluster needed)
    from hydra import compose, initialize_config_dir

    from rlns.cli.run import CONF_DIR

    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["hydra/launcher=slurm", "runner.workers=2"], return_hydra_config=True)
    assert cfg.hydra.launcher._target_.endswith("SlurmLauncher")
    assert cfg.hydra.launcher.cpus_per_task == 2
