"""Result files on a shared cluster folder honour the umask: a group sharing the folder can
read what rlns-run and rlns-analyze write (tempfile.mkstemp made them -rw-------)."""

from __future__ import annotations

import os
import stat

import pytest

from tests.reliability.helpers import analyze, rlns_run, run_files

SMALL = ["algorithm=random_search", "problem=himmelblau", "budget.population=20", "budget.iterations=2", "seeds=2", "runner.workers=1"]


def mode(path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


@pytest.mark.parametrize(("umask", "expected"), [(0o022, 0o644), (0o002, 0o664)])
def test_written_files_honour_the_umask(tmp_path, umask, expected):
    results = tmp_path / "results"

    def under_umask(command, *args):
        old = os.umask(umask)
        try:
            return command(*args, cwd=tmp_path)
        finally:
            os.umask(old)

    out = under_umask(rlns_run, results, *SMALL)
    assert out.returncode == 0, out.stderr
    files = run_files(results)
    assert len(files) == 2
    assert {oct(mode(p)) for p in files} == {oct(expected)}
    out = under_umask(analyze, results / "default")
    assert out.returncode == 0, out.stderr
    summaries = sorted(results.glob("default.summary.*"))
    assert [p.name for p in summaries] == ["default.summary.csv", "default.summary.md"]
    assert {oct(mode(p)) for p in summaries} == {oct(expected)}
