"""The pipeline's intermediate files, written atomically and checked when read: arrays
(.npz) and tables (.csv, .tsv). A damaged file is refused with one line naming it and what
to do, never used; nothing here deletes it (layout and checks: docs/run-file.md).

Arrays rely on the zip format's own check: np.savez stores the CRC-32 of each member, and
load_arrays reads every member to its end through zipfile, which compares it. CSV has no
check of its own, so a table carries its digest in itself: its last line is
`# sha256 <hex digest of the bytes above it>`, written by write_csv and checked and
stripped by read_table. No file is written beside an output.
"""

from __future__ import annotations

import csv
import hashlib
import io
import os
import re
import zipfile

import numpy as np

REMEDY = "delete it and run snakemake again: the rule that writes it reruns"
MISSING = "run snakemake again: the rule that writes it reruns"
DIGEST_LINE = re.compile(rb"# sha256 ([0-9a-f]{64})\r?\n")


class DamagedFileError(OSError):
    """An intermediate file is missing, damaged or not what its reader expects."""


def refuse(path, why, remedy=REMEDY):
    raise DamagedFileError(f"{path}: {why}; {remedy}")


def _short(err) -> str:
    return " ".join(str(err).split())[:120]


def atomic_write(path, data: bytes) -> None:
    from edmd.sim.runfile import durable_replace, removed_on_failure

    path = os.fspath(path)
    tmp = f"{path}.part"
    with removed_on_failure(tmp):
        with open(tmp, "wb") as f:
            f.write(data)
    durable_replace(tmp, path)


def save_arrays(path, **arrays) -> None:
    """Write named arrays to an .npz file (np.savez: each member with its CRC-32; no object
    arrays)."""
    arrays = {name: np.asarray(value) for name, value in arrays.items()}
    for name, value in arrays.items():
        if value.dtype.hasobject:
            raise TypeError(f"{path}: array {name!r} holds Python objects; store numbers or "
                            "strings")
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    atomic_write(path, buffer.getvalue())


def load_arrays(path, keys=None) -> dict:
    """The arrays of an .npz file, every member checked against its CRC-32 (also those not
    in `keys`, which selects some); object arrays are refused (no pickles)."""
    if not os.path.exists(path):
        refuse(path, "missing", MISSING)
    try:
        archive = zipfile.ZipFile(path)
    except Exception as err:  # noqa: BLE001 - damaged zip headers fail in many ways
        refuse(path, f"damaged (not a readable zip archive, e.g. truncated or zero-filled: "
                     f"{_short(err)})")
    arrays = {}
    with archive:
        for member in archive.namelist():
            name = member.removesuffix(".npy")
            if name == member:
                refuse(path, f"has a member {member!r} that is not an array (not written "
                             "by save_arrays)")
            # zipfile compares a member's CRC-32 once it has read it to its end (raising
            # BadZipFile "Bad CRC-32"), after checking its name against its local header:
            # reading what follows the array makes sure the end is reached. Every member
            # is read, also those not in `keys`.
            try:
                with archive.open(member) as fp:
                    try:
                        array = np.lib.format.read_array(fp, allow_pickle=False)
                    except ValueError as err:  # e.g. an object array (a pickle)
                        fp.read()  # a damaged header: its CRC-32 says so
                        refuse(path, f"array {name!r} is not readable ({_short(err)})")
                    rest = fp.read()
            except DamagedFileError:
                raise
            except Exception as err:  # noqa: BLE001 - BadZipFile, zlib.error, EOFError, ...
                refuse(path, f"damaged ({_short(err)})")
            if rest:
                refuse(path, f"damaged ({len(rest)} bytes after array {name!r})")
            arrays[name] = array
    arrays.pop("__sha256__", None)  # the digest array of files of older versions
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


def with_digest(body: bytes, newline: bytes = b"\n") -> bytes:
    """A table's bytes followed by its digest line, `# sha256 <hex of body>`."""
    return body + b"# sha256 " + hashlib.sha256(body).hexdigest().encode() + newline


def _checked_body(path, data: bytes) -> bytes:
    """The bytes of a table above its digest line, which they must match."""
    last = data.rfind(b"\n", 0, len(data) - 1) + 1  # the start of the last line
    line = DIGEST_LINE.fullmatch(data, last)
    if line is None:
        refuse(path, "damaged (its last line is not its digest '# sha256 <hex>': truncated, "
                     "zero-filled, edited or written by an older version)")
    body = data[:last]
    if hashlib.sha256(body).hexdigest() != line.group(1).decode():
        refuse(path, "damaged (its content does not match the digest on its last line)")
    return body


def read_table(path, delimiter: str = ",", text_columns=TEXT_COLUMNS,
               raw: bool = False) -> list[dict]:
    """The rows of a CSV (or, with delimiter="\\t", TSV) file as dicts, numbers as floats
    (with `raw`, every cell as its text: rows copied to another table unchanged), checked
    against the digest on its last line (which is not a row)."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except FileNotFoundError:
        refuse(path, "missing", MISSING)
    except OSError as err:
        refuse(path, f"cannot be read ({err.strerror})")
    body = _checked_body(path, data)
    try:
        rows = list(csv.DictReader(io.StringIO(body.decode(), newline=""),
                                   delimiter=delimiter))
    except (UnicodeError, csv.Error) as err:
        refuse(path, f"not a readable table ({_short(err)})")
    if raw:
        return rows
    return [{k: _cell(v, k, text_columns) for k, v in row.items()} for row in rows]


def rows_by(rows: list[dict], key: str = "scene") -> dict:
    """{row[key]: row}: the rows of an analysis table by scene."""
    return {row[key]: row for row in rows}


def write_csv(path, rows: list[dict]) -> None:
    """Rows as CSV, columns the union of their keys in first-seen order (a missing cell is
    empty; no rows, no header); floats with full precision (repr); then the digest line
    `# sha256 <hex of the bytes above>` (pandas: read_csv(path, skipfooter=1,
    engine="python"))."""
    fields = []
    for row in rows:
        fields += [k for k in row if k not in fields]
    text = io.StringIO(newline="")
    writer = csv.DictWriter(text, fieldnames=fields)
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
    body = text.getvalue().encode() if rows else b""  # no rows: only the digest line
    atomic_write(path, with_digest(body, b"\r\n"))  # csv's own line end, \r\n
