"""Typos, missing extras and Ctrl-C get the project's own short messages: exit status 2
before any run for bad input (naming the allowed keys or options, with a "did you mean"),
130 and one line for an interrupt, never a traceback. Each case runs the real command."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from tests.reliability.helpers import _args, rlns_run, run_files

FAST = ["budget.population=50", "budget.iterations=2", "seeds=1", "runner.workers=1"]
IK = [sys.executable, "-m", "rlns.cli.ik"]


def assert_bad_input(out: subprocess.CompletedProcess, results, *words: str) -> str:
    message = out.stderr + out.stdout
    assert out.returncode == 2, message
    for word in words:
        assert word in message, f"{word!r} not in:\n{message}"
    assert "Traceback" not in message and "HYDRA_FULL_ERROR" not in message
    assert results is None or not results.exists(), "nothing may be written before the input is valid"
    return message


@pytest.mark.parametrize(
    ("overrides", "words"),
    [
        # a parameter typo without '+': the allowed keys, not Hydra's "use +algorithm.tq2" advice
        (["algorithm=eo_rlns", "algorithm.tq2=0.5"], ["algorithm.tq2", "unknown parameter", "t_q2"]),
        (["algorithm=eo_rlns", "+algorithm.tq2=0.5"], ["algorithm.tq2", "unknown parameter", "t_q2"]),
        (["problem=cec2015_f2", "problem.instanse=generated"], ["problem.instanse", "unknown parameter", "instance"]),
        (["problem=cec2013", "problem.functoin=3"], ["problem.functoin", "unknown parameter", "function"]),
        (["algorithm=ssa_rnls"], ["algorithm", "did you mean ssa_rlns?", "Available options in 'algorithm'"]),
        (["problem=cec2015_f11"], ["problem", "did you mean", "cec2015_f1"]),
        (["-m", "algorithm=pso,ssa_rnls"], ["did you mean ssa_rlns?"]),  # a sweep: checked value by value
        (["+experiment=tabel9"], ["experiment", "did you mean table9?"]),
        (["seedz=3"], ["seedz", "did you mean seeds?", "allowed"]),
        (["budget.popsize=10"], ["budget.popsize", "allowed in budget", "population"]),
    ],
)
def test_typos_get_the_allowed_keys_and_exit_2(tmp_path, overrides, words):
    results = tmp_path / "results"
    out = rlns_run(results, *FAST, *overrides, cwd=tmp_path)
    message = assert_bad_input(out, results, *words)
    assert "+algorithm" not in message


def test_a_sweep_over_a_parameter_still_runs(tmp_path):
    results = tmp_path / "results"  # algorithm.t_q2=a,b is passed on to Hydra as a set-or-add
    out = rlns_run(results, "-m", "algorithm=eo_rlns", "problem=himmelblau", "algorithm.t_q2=0.2,0.8", *FAST, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert len({p.parent for p in run_files(results)}) == 2


@pytest.mark.parametrize(
    ("overrides", "words"),
    [
        (["+popsize=300"], ["popsize", "unknown key", "population"]),
        (["popsize=300"], ["popsize", "unknown key", "population"]),
        (["algorithm.tq2=0.5"], ["algorithm.tq2", "unknown parameter", "t_q2"]),
        (["algorithm=ssa_rnls"], ["did you mean ssa_rlns?"]),
    ],
)
def test_rlns_ik_never_ignores_an_unknown_key(tmp_path, overrides, words):
    out = subprocess.run([*IK, "pose_seed=0", "population=50", "iterations=2", *overrides], capture_output=True, text=True, cwd=tmp_path)
    assert_bad_input(out, None, *words)


def run_without(modules: list[str], results, *overrides: str) -> subprocess.CompletedProcess:
    """rlns-run in a fresh interpreter where importing ``modules`` fails, as it does where
    the optional extra providing them is not installed (sys.modules[name] = None)."""
    code = (
        f"import sys\nfor name in {modules!r}:\n    sys.modules[name] = None\n"
        f"sys.argv = ['rlns-run', *{_args(results, overrides)[3:]!r}]\n"
        "from rlns.cli.run import main\nmain()\n"
    )
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=results.parent)


def test_ray_backend_without_ray_stops_at_validation(tmp_path):
    out = run_without(["ray"], tmp_path / "results", *FAST, "problem=himmelblau", "runner=ray")
    assert_bad_input(out, tmp_path / "results", "runner.backend", "pip install -e '.[ray]'")


@pytest.mark.parametrize("launcher", ["slurm", "submitit_local"])
def test_submitit_launcher_without_its_plugin_stops_at_validation(tmp_path, launcher):
    out = run_without(["hydra_plugins.hydra_submitit_launcher"], tmp_path / "results", "-m", f"hydra/launcher={launcher}", *FAST, "problem=himmelblau")
    assert_bad_input(out, tmp_path / "results", "hydra/launcher", "pip install -e '.[slurm]'")


def start_interruptible(results, *overrides: str) -> subprocess.Popen:
    """rlns-run in its own process group with SIGINT at its default disposition, as an
    interactive shell starts it (a suite run in the background would hand SIGINT down
    ignored, and Python then never raises KeyboardInterrupt)."""
    return subprocess.Popen(
        _args(results, overrides), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )


def live_processes_in_group(pgid: int, wait: float = 10.0) -> list[str]:
    """Processes of the group that are still running (zombies awaiting reaping do not count)."""
    deadline = time.monotonic() + wait
    while True:
        ps = subprocess.run(["ps", "-o", "stat=,cmd=", "-g", str(pgid)], capture_output=True, text=True).stdout
        live = [line for line in ps.splitlines() if line.strip() and not line.strip().startswith("Z")]
        if not live or time.monotonic() > deadline:
            return live
        time.sleep(0.1)


# ~1 s per run on a quiet machine (PSO, 4000 particles, 300 iterations on Himmelblau):
# the interrupt lands while runs are still going
SLOW = ["algorithm=pso", "problem=himmelblau", "budget.population=4000", "budget.iterations=300", "seeds=6"]


@pytest.mark.parametrize("workers", [1, 2])
def test_ctrl_c_says_what_was_saved_and_a_rerun_what_it_reused(tmp_path, workers):
    results = tmp_path / "results"
    proc = start_interruptible(results, *SLOW, f"runner.workers={workers}")
    deadline = time.monotonic() + 120
    while not run_files(results):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C in a terminal signals the whole foreground group
    stdout, stderr = proc.communicate(timeout=60)
    saved = len(run_files(results))
    assert proc.returncode == 130, stderr
    assert 1 <= saved < 6, "the interrupt should land mid-experiment"
    assert stderr.strip().splitlines()[-1] == f"interrupted: {saved} of 6 runs saved; rerun the same command to resume"
    assert "Traceback" not in stdout + stderr and "KeyboardInterrupt" not in stdout + stderr
    assert not live_processes_in_group(proc.pid), "no worker outlives the runner"
    out = rlns_run(results, *SLOW, f"runner.workers={workers}")
    assert out.returncode == 0, out.stderr
    assert f"reused {saved} finished run{'s' if saved > 1 else ''} of 6" in out.stderr
    assert len(run_files(results)) == 6
