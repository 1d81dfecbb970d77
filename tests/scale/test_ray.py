"""The Ray backend against a real local Ray head on 127.0.0.1 (not a mock): the same files,
seed for seed, as the local process pool; a worker killed mid-run is retried and nothing
is duplicated or lost."""

from __future__ import annotations

import os
import secrets
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.conftest import require_extra  # noqa: E402

ray = require_extra("ray", "ray")
psutil = require_extra("psutil", "ray")

from tests.reliability.helpers import rlns_run, rows_by_seed, run_files, start_rlns_run  # noqa: E402

RAY = str(Path(sys.executable).parent / "ray")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def ray_head(tmp_path_factory):
    port = free_port()
    temp = tmp_path_factory.mktemp("ray")
    # Ray's token authentication: a fresh token for this head, shared with the drivers
    token = temp / "auth_token"
    token.write_text(secrets.token_hex(32))
    os.environ["RAY_AUTH_TOKEN_PATH"] = str(token)
    env = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0"}
    subprocess.run(
        [RAY, "start", "--head", "--node-ip-address=127.0.0.1", f"--port={port}", "--num-cpus=2",
         "--include-dashboard=false", "--disable-usage-stats", f"--temp-dir={temp}"],
        check=True, capture_output=True, env=env, timeout=180,
    )
    yield f"127.0.0.1:{port}"
    subprocess.run([RAY, "stop", "--force"], capture_output=True, timeout=120, env=env)
    os.environ.pop("RAY_AUTH_TOKEN_PATH", None)


def test_ray_sweep_matches_local_pool(tmp_path, ray_head):
    common = ["problem=himmelblau", "budget.population=80", "budget.iterations=20", "seeds=4"]
    for algorithm in ["pso", "eo"]:
        # a process of its own: a Ray driver in the test process would outlive the head (ray stop)
        out = rlns_run(tmp_path / "ray", *common, f"algorithm={algorithm}", "runner=ray", f"runner.address={ray_head}", process=True)
        assert out.returncode == 0, out.stderr
        assert rlns_run(tmp_path / "pool", *common, f"algorithm={algorithm}", "runner.workers=2").returncode == 0
    by_ray = {(p.relative_to(tmp_path / "ray")): p for p in run_files(tmp_path / "ray")}
    by_pool = {(p.relative_to(tmp_path / "pool")): p for p in run_files(tmp_path / "pool")}
    assert sorted(by_ray) == sorted(by_pool) and len(by_ray) == 8
    import pyarrow.parquet as pq

    for rel, path in by_ray.items():
        a, b = pq.read_table(path).to_pylist()[0], pq.read_table(by_pool[rel]).to_pylist()[0]
        assert a["final_X"] == b["final_X"] and a["history_best"] == b["history_best"]


def ray_task_processes():
    out = []
    for proc in psutil.process_iter(["cmdline", "name"]):
        text = " ".join(proc.info["cmdline"] or []) + " " + (proc.info["name"] or "")
        if "ray::execute_run" in text:
            out.append(proc)
    return out


def test_killed_worker_is_retried_without_duplicates(tmp_path, ray_head):
    slow = ["algorithm=pso", "problem=himmelblau", "budget.population=4000", "budget.iterations=300", "seeds=4"]
    proc = start_rlns_run(tmp_path / "ray", *slow, "runner=ray", f"runner.address={ray_head}", "runner.max_retries=3")
    victims = []
    deadline = time.monotonic() + 120
    while not victims and time.monotonic() < deadline:
        victims = ray_task_processes()
        time.sleep(0.05)
    assert victims, "no Ray task process seen"
    time.sleep(0.3)  # let it get into the run
    os.kill(victims[0].pid, signal.SIGKILL)
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 0, stderr
    assert rlns_run(tmp_path / "pool", *slow, "runner.workers=2").returncode == 0
    killed, reference = rows_by_seed(tmp_path / "ray"), rows_by_seed(tmp_path / "pool")
    assert sorted(killed) == [0, 1, 2, 3]
    for seed in killed:
        assert killed[seed]["final_X"] == reference[seed]["final_X"]
