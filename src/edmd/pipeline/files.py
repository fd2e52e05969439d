"""The pipeline's intermediate files, written atomically and checked when read: arrays
(.npz) and tables (.csv). A damaged file is refused with one line naming it, never used.
"""

from __future__ import annotations

import csv
import hashlib
import io
import os

import numpy as np

DIGEST_KEY = "__sha256__"
REMEDY = "delete it and run snakemake again (the rule that writes it reruns)"


class DamagedFileError(OSError):
    """An intermediate file is missing, damaged or not what its reader expects."""


def refuse(path, why):
    raise DamagedFileError(f"{path}: {why}; {REMEDY}")


def arrays_digest(arrays: dict) -> str:
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(repr((name, a.dtype.str, a.shape)).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def atomic_write(path, data: bytes) -> None:
    from edmd.sim.runfile import durable_replace, removed_on_failure

    path = os.fspath(path)
    tmp = f"{path}.part"
    with removed_on_failure(tmp):
        with open(tmp, "wb") as f:
            f.write(data)
    durable_replace(tmp, path)


def save_arrays(path, **arrays) -> None:
    """Write named arrays to an .npz file with their digest (no object arrays)."""
    arrays = {name: np.asarray(value) for name, value in arrays.items()}
    for name, value in arrays.items():
        if value.dtype.hasobject:
            raise TypeError(f"{path}: array {name!r} holds Python objects; store numbers or "
                            "strings")
    buffer = io.BytesIO()
    np.savez(buffer, **arrays, **{DIGEST_KEY: np.array(arrays_digest(arrays))})
    atomic_write(path, buffer.getvalue())


def load_arrays(path, keys=None) -> dict:
    """The arrays of a file written by save_arrays, verified; `keys` selects some."""
    if not os.path.exists(path):
        raise DamagedFileError(f"{path}: missing; run snakemake again (the rule that writes "
                               "it reruns)")
    try:
        with np.load(path, allow_pickle=False) as data:
            names = [n for n in data.files if n != DIGEST_KEY]
            arrays = {n: data[n] for n in names}
            stored = str(data[DIGEST_KEY]) if DIGEST_KEY in data.files else None
    except Exception as err:  # noqa: BLE001 - damaged headers fail in many ways (even SyntaxError)
        # numpy takes any non-zip bytes for a pickle (and refuses it, allow_pickle=False).
        detail = "no zip archive" if "pickle" in str(err) else " ".join(str(err).split())[:120]
        refuse(path, f"not a readable .npz file (truncated, zero-filled or damaged: {detail})")
    if stored is None:
        refuse(path, "has no digest (written by an older version)")
    if stored != arrays_digest(arrays):
        refuse(path, "damaged (its arrays do not match their digest)")
    if keys is None:
        return arrays
    missing = [k for k in keys if k not in arrays]
    if missing:
        refuse(path, f"has no array {missing[0]!r} (written by another version)")
    return {k: arrays[k] for k in keys}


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
