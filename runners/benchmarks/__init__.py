"""Benchmarks printed by ``make bench``: each module here defines ``run() -> list[dict]``,
one dict a measured figure (keys: ``name``, ``value``, ``unit``, optional ``note``)."""

import re
import time
from pathlib import Path


def best_cpu_seconds(fn, repeats: int) -> float:
    """The least CPU time of ``repeats`` calls of ``fn`` (this process's CPU time: other jobs
    on a shared machine disturb it less than wall time)."""
    best = float("inf")
    for _ in range(repeats):
        start = time.process_time()
        fn()
        best = min(best, time.process_time() - start)
    return best


def replace_block(doc: Path, begin: str, end: str, text: str) -> None:
    """Put ``text`` between the markers ``begin`` and ``end`` of ``doc`` (a temporary file,
    then a rename: the doc is never half-written); SystemExit when a marker is missing."""
    old = doc.read_text()
    if begin not in old or end not in old:
        raise SystemExit(f"{doc}: the markers {begin} / {end} are missing")
    new = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: f"{begin}\n{text}\n{end}", old, flags=re.S)
    tmp = doc.with_suffix(doc.suffix + ".tmp")
    tmp.write_text(new)
    tmp.replace(doc)
