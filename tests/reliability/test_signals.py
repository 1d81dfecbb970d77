"""SIGTERM and SIGHUP stop the commands that run work as Ctrl-C does (issue 40, item 1):
the workers are stopped within 5 s, the finished runs are kept whole, one line says how to
resume, and the status is 128 + the signal. A pool worker whose parent is killed outright
ends by itself within 10 s. On main, ``kill PID`` left the two workers running for good."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from rlns.run.results import check_file
from tests.reliability.helpers import _args, hangup_default, rlns_run, rows_by_seed, run_files
from tests.reliability.test_messages import SLOW, live_processes_in_group


def start(args: list[str]) -> subprocess.Popen:
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=hangup_default)


def catches(pid: int, signum: int) -> bool:
    """Whether the process has a handler for ``signum`` (Linux: SigCgt of /proc/PID/status)."""
    try:
        status = open(f"/proc/{pid}/status").read()
    except OSError:
        return False
    caught = int(next(line for line in status.splitlines() if line.startswith("SigCgt:")).split()[1], 16)
    return bool(caught >> (signum - 1) & 1)


def wait_until(condition, proc: subprocess.Popen, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.02)


def workers_of(pid: int) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_a_stop_signal_to_the_runner_alone_stops_its_workers_and_keeps_the_finished_runs(tmp_path, signum):
    results = tmp_path / "results"
    proc = start(_args(results, (*SLOW, "runner.workers=2")))
    wait_until(lambda: run_files(results) and len(workers_of(proc.pid)) >= 2, proc)
    os.kill(proc.pid, signum)  # `kill PID`: the runner alone, as a scheduler or `timeout` does
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signum, stderr
    assert not live_processes_in_group(proc.pid, wait=5.0), "a worker outlived the runner by 5 s"
    saved = run_files(results)
    assert 1 <= len(saved) < 6, "the signal should land mid-experiment"
    for path in saved:
        check_file(path)
    name = signal.Signals(signum).name
    assert stderr.strip().splitlines()[-1] == f"interrupted ({name}): {len(saved)} of 6 runs saved; rerun the same command to resume"
    assert "Traceback" not in stdout + stderr


def test_two_signals_in_a_row_then_the_resume_leave_each_run_once(tmp_path):
    results = tmp_path / "results"
    proc = start(_args(results, (*SLOW, "runner.workers=2")))
    wait_until(lambda: run_files(results) and len(workers_of(proc.pid)) >= 2, proc)
    os.kill(proc.pid, signal.SIGTERM)
    time.sleep(0.05)
    os.kill(proc.pid, signal.SIGHUP)  # while the first is being handled: ignored
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGTERM, stderr
    assert "Traceback" not in stderr and stderr.strip().splitlines()[-1].startswith("interrupted (SIGTERM): ")
    assert not live_processes_in_group(proc.pid, wait=5.0)
    out = rlns_run(results, *SLOW, "runner.workers=2")
    assert out.returncode == 0, out.stderr
    assert sorted(rows_by_seed(results)) == list(range(6))  # each seed once
    assert not list(results.rglob(".tmp-*"))


def test_workers_end_by_themselves_when_their_runner_is_killed(tmp_path):
    results = tmp_path / "results"
    proc = start(_args(results, (*SLOW, "runner.workers=2")))
    wait_until(lambda: len(workers_of(proc.pid)) >= 2, proc)
    time.sleep(0.5)  # the workers start (a worker told its parent's pid checks it as it starts)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)  # the runner alone (its pipes stay open while a worker lives)
    assert not live_processes_in_group(proc.pid, wait=10.0), "orphaned workers ran on for 10 s"
    for path in run_files(results):
        check_file(path)


def test_rlns_ik_stops_on_sigterm_with_one_line():
    proc = start([sys.executable, "-m", "rlns.cli.ik", "population=2000", "iterations=100000"])
    wait_until(lambda: catches(proc.pid, signal.SIGTERM), proc)
    os.kill(proc.pid, signal.SIGTERM)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGTERM, stderr
    assert stderr.strip().splitlines() == ["interrupted (SIGTERM): no solution printed; rerun the same command to search again"]


def test_rlns_league_stops_on_sigterm_and_resumes(tmp_path, cec2013_data_dir):
    league = [sys.executable, "-m", "rlns.league", "--scale", "quick", "--algorithms", "pso", "--seeds", "2"]
    env_cwd = tmp_path  # the league writes results/ under the working directory
    proc = subprocess.Popen(league, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True, cwd=env_cwd, preexec_fn=hangup_default,
                            env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    wait_until(lambda: run_files(tmp_path / "results") and catches(proc.pid, signal.SIGTERM), proc, timeout=300)
    os.kill(proc.pid, signal.SIGTERM)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGTERM, stdout + stderr
    assert stdout.strip().splitlines()[-1] == "interrupted (SIGTERM): every finished run is saved; rerun the same command to resume"
    assert not live_processes_in_group(proc.pid, wait=5.0)
    for path in run_files(tmp_path / "results"):
        check_file(path)
