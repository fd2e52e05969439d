"""Intermediate arrays (.npz) of the pipeline, written with a digest that their reader
checks: a damaged file is refused with one line naming it, never used.

An array file stores the SHA-256 of its arrays (names, dtypes, shapes, bytes) as the array
`__sha256__`; it is read with allow_pickle=False, so no file can run code or fail with a
pickle traceback. It is written to a temporary file and renamed into place (`atomic_write`,
which the tables of edmd.pipeline.tables use too, with their own digest).
"""

from __future__ import annotations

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
