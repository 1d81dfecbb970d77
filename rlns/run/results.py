"""Per-run result files: one parquet file (one row) per run, written atomically.

Layout: ``<results_dir>/<experiment>/problem=<p>/algorithm=<a>/cfg=<hash>/seed=<s>.parquet``
(Hive-style folders). ``cfg`` is a short hash of everything that determines the run's
output besides the seed (algorithm, problem, budget, metrics), so variants of one
algorithm (a T_q2 sweep, say) never collide and a rerun finds what is already done.

A file is written to a temporary name in the same folder and then hard-linked to its final
name, which fails if the name exists: no partial file is ever visible under a final name,
and two processes can never both write the same run. Each file carries the key
``rlns.schema`` in its parquet metadata; :func:`check_file` and :func:`read_results`
reject files without it or with missing columns (foreign or truncated files), naming the path.

An experiment folder is a plain parquet dataset: ``pandas.read_parquet(folder)``,
``pyarrow.parquet.read_table(folder)`` and DuckDB read it in one line (docs/results.md).
For that, the columns the folders name (``problem``, ``algorithm``) are stored
dictionary-encoded, the type those readers give a Hive partition key, so partition values
and file columns agree; nothing but run files is written inside (summaries go beside).
Files written before that hold them as plain strings: :func:`read_results` (and
``rlns.load_results``) read both kinds alike.

The row schema grows without breaking what is stored: the columns of schema 1
(``REQUIRED_COLUMNS``) are frozen, and a column added later goes to ``ADDED_COLUMNS``. Rows
written before it lack it: they stay valid (resumed, counted, compacted) and read it as
null. A file is rejected only when it lacks a schema-1 column.
"""

from __future__ import annotations

import hashlib
import json
import os
import secrets
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from rlns.run.platform import COLUMNS as PLATFORM_COLUMNS

SCHEMA_VERSION = "1"  # the marker of an rlns run file; columns added since do not change it
META_KEY = b"rlns.schema"

_STR, _INT, _FLOAT = pa.string(), pa.int64(), pa.float64()
# The columns every run row has had since schema 1, with fixed types (frozen).
_SCHEMA_1 = pa.schema(
    [
        ("experiment", _STR), ("problem", _STR), ("algorithm", _STR), ("cfg_hash", _STR), ("seed", _INT),
        ("population", _INT), ("iterations", _INT), ("evaluations", _INT), ("nonfinite_evaluations", _INT),
        ("runtime_s", _FLOAT), ("n_global", _INT), ("found", _INT), ("found_paper", _INT),
        ("found_cec2013", _INT), ("accuracy", _FLOAT), ("radius", _FLOAT), ("metric_method", _STR),
        ("instance", _STR), ("config", _STR), ("package_version", _STR), ("git_commit", _STR),
        ("started_at", _STR), ("dim", _INT), ("final_X", pa.list_(_FLOAT)), ("final_f", pa.list_(_FLOAT)),
        ("history_best", pa.list_(_FLOAT)), ("history_found", pa.list_(_INT)),
    ]
)
REQUIRED_COLUMNS = _SCHEMA_1.names
# Columns added after schema 1, (name, type) in the order added: written in every new row,
# read as null from rows written before (docs/extending.md, "Adding a metric").
ADDED_COLUMNS: list[tuple[str, pa.DataType]] = [
    *((name, pa.bool_() if name == "platform_portable" else _STR) for name in PLATFORM_COLUMNS),  # rlns.run.platform
    ("algorithm_code", _STR),  # JSON: digest and per-module sha256 of the algorithm's code (rlns.run.code_identity)
    ("algorithm_label", _STR),  # how tables name the algorithm (its class's label), plug-ins included
    ("problem_code", _STR),  # JSON: digest and per-module sha256 of the problem's code (rlns.run.code_identity)
]
# Every column of a row written now (problems may add columns of their own).
ROW_SCHEMA = pa.schema([*_SCHEMA_1, *ADDED_COLUMNS])
# columns the folders also name (Hive partition keys), stored dictionary-encoded
PARTITION_COLUMNS = ["problem", "algorithm"]


class ResultFileError(Exception):
    """A file under a results folder is not a readable rlns run file."""

    def __init__(self, path: Path, reason: str):
        self.path = Path(path)
        super().__init__(f"{path}: {reason}")


def config_hash(parts: dict[str, Any]) -> str:
    text = json.dumps(parts, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:10]


def run_dir(results_dir: str | Path, experiment: str, problem: str, algorithm: str, cfg_hash: str) -> Path:
    return Path(results_dir) / experiment / f"problem={problem}" / f"algorithm={algorithm}" / f"cfg={cfg_hash}"


def run_path(folder: Path, seed: int) -> Path:
    return folder / f"seed={seed:05d}.parquet"


def write_atomic(path: Path, data: str | bytes) -> None:
    """``data`` (text or bytes) to ``path`` through a temporary file in the same folder and a
    rename: a reader sees the old file or the new one, never half of it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_file(path.parent, suffix="")
    try:
        tmp.write_bytes(data.encode() if isinstance(data, str) else data)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def temp_file(folder: Path, suffix: str = ".parquet") -> Path:
    """A new empty file ``.tmp-*`` in ``folder`` (exclusive create), for a write that is then
    renamed or linked into place. Created with mode 0o666 less the umask, as ``open`` does:
    a group sharing a results folder can read what is written (``tempfile.mkstemp``
    would make it 0o600)."""
    while True:
        path = Path(folder) / f".tmp-{secrets.token_hex(8)}{suffix}"
        try:
            os.close(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            continue
        return path


def write_run(path: Path, row: dict[str, Any]) -> bool:
    """Write one run row atomically; return False (and write nothing) if ``path`` exists.
    Every schema-1 column is required; a column added since may be absent (null), as in
    rows written before it (a writer that predates it, e.g. a test's hand-made row)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    added = {name for name, _ in ADDED_COLUMNS}
    values = {k: row.get(k) if k in added else row[k] for k in ROW_SCHEMA.names}
    table = pa.Table.from_pylist([values], schema=ROW_SCHEMA)
    extra = {k: v for k, v in row.items() if k not in ROW_SCHEMA.names}
    for name, column in pa.Table.from_pylist([extra]).to_pydict().items() if extra else []:
        table = table.append_column(name, pa.array(column))
    table = _for_disk(table)
    tmp = temp_file(path.parent)
    try:
        pq.write_table(table, tmp)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        try:
            os.link(tmp, path)
        except FileExistsError:
            return False
        return True
    finally:
        os.unlink(tmp)


def _for_disk(table: pa.Table) -> pa.Table:
    """The table as stored: partition-key columns dictionary-encoded, the schema marker set."""
    for name in PARTITION_COLUMNS:
        i = table.schema.get_field_index(name)
        table = table.set_column(i, name, table[name].cast(pa.string()).dictionary_encode())
    return table.replace_schema_metadata({META_KEY: SCHEMA_VERSION.encode()})


def _in_memory(table: pa.Table) -> pa.Table:
    """A stored table with its partition-key columns as plain strings (old and new files alike)."""
    for name in PARTITION_COLUMNS:
        i = table.schema.get_field_index(name)
        table = table.set_column(i, name, table[name].cast(pa.string()))
    return table


def _check_schema(path, schema: pa.Schema) -> None:
    if (schema.metadata or {}).get(META_KEY) != SCHEMA_VERSION.encode():
        raise ResultFileError(path, "parquet file without the rlns.schema marker (foreign file?)")
    missing = [c for c in REQUIRED_COLUMNS if c not in schema.names]
    if missing:
        raise ResultFileError(path, f"missing columns {missing}")


def check_file(path: Path) -> None:
    """Raise ResultFileError unless ``path`` is a complete rlns run file."""
    try:
        schema = pq.read_schema(path)
    except Exception as exc:
        raise ResultFileError(path, f"not a readable parquet file ({type(exc).__name__}: {exc})") from None
    _check_schema(path, schema)


def read_results(folder: Path, columns: list[str] | None) -> tuple[pa.Table, list[ResultFileError]]:
    """Every valid row under ``folder`` as one Arrow table (read as one parquet dataset),
    and the invalid files, each named; duplicated runs (a compaction interrupted between
    its write and its clean-up leaves identical copies) are kept once. ``columns=None``:
    every column any file has. ``problem`` and ``algorithm`` come back as plain strings."""
    import pyarrow.dataset as ds

    dataset = ds.dataset([str(p) for p in list_run_files(folder)], format="parquet")
    good, bad = [], []
    for fragment in dataset.get_fragments():  # each footer is read once, here
        try:
            try:
                physical = fragment.physical_schema
            except Exception as exc:
                raise ResultFileError(fragment.path, f"not a readable parquet file ({type(exc).__name__}: {exc})") from None
            _check_schema(fragment.path, physical)
            good.append(fragment)
        except ResultFileError as err:
            bad.append(err)
    if columns is None:
        columns = list(dict.fromkeys([*ROW_SCHEMA.names, *(n for f in good for n in f.physical_schema.names)]))
    fields = {}
    for name in dict.fromkeys(["experiment", *KEY, *columns]):
        if name in ROW_SCHEMA.names:
            fields[name] = ROW_SCHEMA.field(name)
        else:  # a problem's own column (e.g. IK counts): typed as in the first file that has it
            typed = (f.physical_schema.field(name) for f in good if name in f.physical_schema.names)
            fields[name] = next(typed, pa.field(name, pa.null()))
    schema = pa.schema(list(fields.values()))
    if not good:
        return schema.empty_table().select(columns), bad
    table = ds.FileSystemDataset(good, schema, dataset.format, dataset.filesystem).to_table()
    keys = table.select(["experiment", *KEY]).to_pylist()  # one run: the same key in one experiment
    first = {}
    for i, k in enumerate(keys):
        first.setdefault(tuple(k.values()), i)
    if len(first) < len(keys):
        table = table.take(sorted(first.values()))
    return table.select(columns), bad


def list_run_files(folder: Path) -> list[Path]:
    """Every result file under ``folder``: per-run files and compacted files."""
    return sorted(p for p in Path(folder).rglob("*.parquet") if not p.name.startswith(".tmp-"))


# --- compaction: one file per problem -------------------------------------------------

COMPACTED = "compacted.parquet"
KEY = ["problem", "algorithm", "cfg_hash", "seed"]  # identifies a run within an experiment


def compacted_seeds(problem_folder: Path, algorithm: str, cfg_hash: str) -> set[int]:
    """Seeds of one cell already held by the problem folder's compacted file."""
    path = Path(problem_folder) / COMPACTED
    if not path.exists():
        return set()
    check_file(path)
    keys = pq.read_table(path, columns=KEY).to_pylist()
    return {k["seed"] for k in keys if k["algorithm"] == algorithm and k["cfg_hash"] == cfg_hash}


def _write_table_atomic(path: Path, table: pa.Table) -> None:
    tmp = temp_file(path.parent)
    try:
        pq.write_table(_for_disk(table), tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def compact_problem(problem_folder: Path) -> tuple[int, int]:
    """Merge a problem folder's per-run files into its compacted file, without losing a row.

    Every file is validated first (an invalid one stops the compaction, naming it). The
    new compacted file is written atomically and re-read; only when it holds every key of
    the old compacted file and of every per-run file are the per-run files deleted. A
    crash in between leaves duplicates, which are identical runs: readers drop them.
    Returns (per-run files merged, rows in the compacted file).
    """
    folder = Path(problem_folder)
    target = folder / COMPACTED
    singles = sorted(folder.glob("algorithm=*/cfg=*/seed=*.parquet"))
    if not singles:
        return 0, (pq.read_metadata(target).num_rows if target.exists() else 0)
    sources = ([target] if target.exists() else []) + singles
    for path in sources:
        check_file(path)
    table = pa.concat_tables([_in_memory(pq.read_table(p)) for p in sources], promote_options="default")
    keys = table.select(KEY).to_pylist()
    first = {}
    for i, k in enumerate(keys):
        first.setdefault(tuple(k.values()), i)
    table = table.take(sorted(first.values()))
    _write_table_atomic(target, table)
    written = {tuple(k.values()) for k in pq.read_table(target, columns=KEY).to_pylist()}
    if written != set(first):
        raise ResultFileError(target, "compacted file does not hold every run; per-run files kept")
    for path in singles:
        path.unlink()
    return len(singles), len(written)
