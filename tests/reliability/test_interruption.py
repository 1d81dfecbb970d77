"""SIGKILL in the middle of a multi-seed experiment, then the same command again: the
results are complete, each run once, identical to an uninterrupted run, and no partial
file ever carries a final name. Two concurrent runners on one folder do not corrupt it."""

from __future__ import annotations

import fcntl
import os
import signal
import threading
import time

import pytest

from rlns.run.experiment import CellLock, ExperimentLocked
from rlns.run.results import check_file
from tests.reliability.helpers import rlns_run, rows_by_seed, run_files, start_rlns_run

# ~0.6 s per run on a quiet machine (10-D F6, 500 SSA iterations): 8 runs on 2 workers
# leave a couple of seconds in which the kill lands mid-experiment
SLOW = ["algorithm=ssa", "problem=cec2015_f6", "budget.population=1000", "budget.iterations=500", "seeds=8"]


def wait_for_files(results, count, proc, timeout=60.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if len(run_files(results)) >= count:
            return
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.02)
    raise AssertionError("runner produced no file in time")


def test_sigkill_then_rerun_completes_identically(tmp_path, cec_data_dir):
    killed, clean = tmp_path / "killed", tmp_path / "clean"
    proc = start_rlns_run(killed, *SLOW, "runner.workers=2")
    wait_for_files(killed, 2, proc)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    partial = run_files(killed)
    assert 2 <= len(partial) < 8, "the kill should land mid-experiment"
    for path in partial:  # every file under a final name is complete
        check_file(path)
    out = rlns_run(killed, *SLOW, "runner.workers=2")
    assert out.returncode == 0, out.stderr
    assert rlns_run(clean, *SLOW, "runner.workers=1").returncode == 0
    resumed, reference = rows_by_seed(killed), rows_by_seed(clean)
    assert sorted(resumed) == list(range(8)) == sorted(reference)
    for seed in range(8):
        assert resumed[seed]["final_X"] == reference[seed]["final_X"]
        assert resumed[seed]["history_best"] == reference[seed]["history_best"]
    assert not list(killed.rglob(".tmp-*")), "temporary files are cleaned on resume"


def test_runner_refuses_a_cell_another_process_holds(tmp_path, cec_data_dir):
    results = tmp_path / "results"
    fast = ["algorithm=ssa", "problem=cec2015_f6", "budget.population=50", "budget.iterations=5"]
    assert rlns_run(results, *fast, "seeds=1", "runner.workers=1").returncode == 0
    (cell,) = {p.parent for p in run_files(results)}
    with CellLock(cell):  # what a concurrent rlns-run on the same cell holds while it runs
        loser = rlns_run(results, *fast, "seeds=3", "runner.workers=1")
    assert loser.returncode == 3
    assert f"is being written by pid {os.getpid()}" in loser.stderr
    assert len(run_files(results)) == 1  # the loser wrote nothing
    assert rlns_run(results, *fast, "seeds=3", "runner.workers=1").returncode == 0
    assert sorted(rows_by_seed(results)) == [0, 1, 2]


def test_two_concurrent_runners_leave_each_run_once(tmp_path, cec_data_dir):
    results = tmp_path / "results"
    first = start_rlns_run(results, *SLOW, "runner.workers=1")
    second = start_rlns_run(results, *SLOW, "runner.workers=1")
    codes = sorted([first.wait(timeout=300), second.wait(timeout=300)])
    # whichever starts second is refused while the other runs (3), or finds the work done (0)
    assert codes in ([0, 0], [0, 3]), codes
    if codes == [0, 3]:
        refused = first if first.returncode == 3 else second
        assert "is being written by pid" in refused.stderr.read()
    rows = rows_by_seed(results)  # asserts each seed present exactly once
    assert sorted(rows) == list(range(8))


def test_a_refused_runner_names_a_holder_that_writes_its_line_late(tmp_path):
    """The holder writes its pid just after taking the lock; a runner refused in between
    waits for that line instead of saying "another process", and no stale line is left."""
    lock = tmp_path / ".lock"
    with open(lock, "a+") as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)  # taken, line not yet written
        late = threading.Timer(0.1, lambda: (held.write("pid 4242 since now"), held.flush()))
        late.start()
        with pytest.raises(ExperimentLocked, match="is being written by pid 4242"):
            with CellLock(tmp_path):
                pass
        late.join()
    with CellLock(tmp_path):
        assert f"pid {os.getpid()}" in lock.read_text()
    assert lock.read_text() == ""  # released: the next refused runner cannot read a stale pid
