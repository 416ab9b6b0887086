"""The sweep's tidy table (one row per point) as Parquet and CSV, written atomically."""
from __future__ import annotations

import csv
import io
import os
import tempfile
from pathlib import Path
from typing import Any



def columns(rows: list[dict[str, Any]]) -> list[str]:
    """Every column of any row, in first-seen order ('key', 'error', 'seconds' last)."""
    seen: dict[str, None] = {}
    for row in rows:
        seen.update(dict.fromkeys(row))
    tail = [c for c in ("error", "seconds", "key") if c in seen]
    return [c for c in seen if c not in tail] + tail


def _kind(values: list[Any]) -> str:
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return "bool"
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return "int"
    if present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return "float"
    return "string"


def typed(rows: list[dict[str, Any]]) -> dict[str, tuple[str, list[Any]]]:
    """{column: (kind, values)}: one type per column (a column mixing types, e.g. a
    claim that reports a number at some points and a word at others, becomes text)."""
    out = {}
    for c in columns(rows):
        values = [row.get(c) for row in rows]
        kind = _kind(values)
        if kind == "float":
            values = [None if v is None else float(v) for v in values]
        elif kind == "string":
            values = [None if v is None else str(v) for v in values]
        out[c] = (kind, values)
    return out


def write_bytes(path: Path, data: bytes) -> None:
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}-", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.chmod(tmp, 0o644)   # mkstemp's 0600 would hide the table from the group
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text(path: Path, text: str) -> None:
    write_bytes(path, text.encode())


def write_parquet(rows: list[dict[str, Any]], path: Path) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq
    types = {"bool": pa.bool_(), "int": pa.int64(), "float": pa.float64(), "string": pa.string()}
    table = pa.table({c: pa.array(v, type=types[k]) for c, (k, v) in typed(rows).items()})
    buf = pa.BufferOutputStream()
    pq.write_table(table, buf)
    write_bytes(path, buf.getvalue().to_pybytes())


def write_csv(rows: list[dict[str, Any]], path: Path) -> None:
    """Empty cell for a missing value; floats in repr form (round-trip exact)."""
    cols = typed(rows)
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(cols)
    for i in range(len(rows)):
        writer.writerow(["" if v[i] is None else repr(v[i]) if k == "float" else v[i]
                         for k, v in cols.values()])
    write_text(path, buf.getvalue())


def read_parquet(path: Path) -> list[dict[str, Any]]:
    import pyarrow.parquet as pq
    return pq.read_table(path).to_pylist()


def versions() -> dict[str, str]:
    from importlib import metadata

    from reproduce.provenance import versions as suite
    out = suite()
    for name in ("dask", "distributed", "pyarrow"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out
