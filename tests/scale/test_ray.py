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
        out = rlns_run(tmp_path / "ray", *common, f"algorithm={algorithm}", "runner=ray", f"runner.address={ray_head}")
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


def wait_for_ray_tasks(proc, timeout=120.0):
    deadline = time.monotonic() + timeout
    while not ray_task_processes():
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    time.sleep(0.3)  # let them get into their runs


def ray_tasks_left(wait: float) -> list:
    deadline = time.monotonic() + wait
    while ray_task_processes() and time.monotonic() < deadline:
        time.sleep(0.1)
    return [p for p in ray_task_processes() if p.status() != psutil.STATUS_ZOMBIE]


SLOW_RAY = ["algorithm=pso", "problem=himmelblau", "budget.population=4000", "budget.iterations=300", "seeds=4", "runner=ray"]


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_a_stop_signal_cancels_the_ray_tasks_and_says_how_to_resume(tmp_path, ray_head, signum):
    """Issue 40, item 1: ray.init made SIGTERM exit the driver at once (sys.exit), its
    tasks running on."""
    proc = start_rlns_run(tmp_path / "ray", *SLOW_RAY, f"runner.address={ray_head}")
    wait_for_ray_tasks(proc)
    os.kill(proc.pid, signum)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 128 + signum, stderr
    saved = len(run_files(tmp_path / "ray"))
    name = signal.Signals(signum).name
    assert stderr.strip().splitlines()[-1] == f"interrupted ({name}): {saved} of 4 runs saved; rerun the same command to resume"
    assert not ray_tasks_left(wait=5.0), "a Ray task outlived the driver by 5 s"


def test_the_tasks_of_a_killed_driver_end(tmp_path, ray_head):
    proc = start_rlns_run(tmp_path / "ray", *SLOW_RAY, f"runner.address={ray_head}")
    wait_for_ray_tasks(proc)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    assert not ray_tasks_left(wait=10.0), "a Ray task of the killed driver ran on for 10 s"
