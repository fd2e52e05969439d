"""The pipeline's tables (results/tables/*.csv, results/benchmarks/*.csv and the jobs' usage
TSVs): one writer and one reader.

Floats are written with repr (full precision, so a table read back gives the same numbers)
and read back as floats, True/False as booleans (so a failed check never reads back as the
truthy text "False"); every other cell stays text. Cells of `text_columns` (the names:
a scene called `nan` stays a name) are never converted.

Nothing read back is trusted blindly: a table is written (atomically) with a sidecar
`<table>.sha256` in the format of `sha256sum` (`cd results/tables && sha256sum -c
claims.csv.sha256` checks one by hand), and read_table refuses a table that does not match
it with edmd.pipeline.arrays.DamagedFileError naming the file. The jobs' usage TSVs
(workflow/scripts/job_usage.py) carry the same digest.
"""

from __future__ import annotations

import csv
import hashlib
import io
import os

from edmd.pipeline.arrays import atomic_write, refuse

TEXT_COLUMNS = ("scene", "reading", "rule", "job")


def _cell(text: str, column: str, text_columns):
    if column in text_columns:
        return text
    if text in ("True", "False"):
        return text == "True"
    try:
        return float(text)
    except ValueError:
        return text


def digest_path(path) -> str:
    return f"{os.fspath(path)}.sha256"


def read_table(path, delimiter: str = ",", text_columns=TEXT_COLUMNS) -> list[dict]:
    """The rows of a CSV (or, with delimiter="\\t", TSV) file as dicts, numbers as floats,
    checked against the digest written beside it."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as err:
        refuse(path, f"cannot be read ({err.strerror})")
    try:
        with open(digest_path(path)) as f:
            stored = f.read().split()[0]
    except (OSError, IndexError):
        refuse(path, f"its digest {digest_path(path)} is missing or empty")
    if stored != hashlib.sha256(data).hexdigest():
        refuse(path, f"damaged (does not match its digest {digest_path(path)})")
    try:
        rows = list(csv.DictReader(io.StringIO(data.decode(), newline=""),
                                   delimiter=delimiter))
    except (UnicodeError, csv.Error) as err:
        refuse(path, f"not a readable table ({err})")
    return [{k: _cell(v, k, text_columns) for k, v in row.items()} for row in rows]


def rows_by(rows: list[dict], key: str = "scene") -> dict:
    """{row[key]: row}: the rows of an analysis table by scene."""
    return {row[key]: row for row in rows}


def write_csv(path, rows: list[dict]) -> None:
    """Rows as CSV, columns the union of their keys in first-seen order (a missing cell is
    empty; no rows, an empty file); floats with full precision (repr); the digest beside it
    (<path>.sha256)."""
    fields = []
    for row in rows:
        fields += [k for k in row if k not in fields]
    text = io.StringIO(newline="")
    writer = csv.DictWriter(text, fieldnames=fields)
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
    data = text.getvalue().encode() if rows else b""  # no rows: an empty file
    atomic_write(path, data)
    atomic_write(digest_path(path),
                 f"{hashlib.sha256(data).hexdigest()}  {os.path.basename(path)}\n".encode())
