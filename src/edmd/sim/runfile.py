"""The HDF5 run file and the engine's checkpoint, in one place (layout: docs/run-file.md).

Nothing read back is trusted blindly: every dataset is chunked with HDF5's Fletcher-32
checksum (a damaged chunk fails to read), the file's own structure uses the checksummed
metadata of HDF5 1.10 (libver v110), and the attributes, which neither covers when they
live in a heap, carry a SHA-256 digest checked on open. A damaged file raises one error
naming it and the command that regenerates it.

Nothing written is left half done: a file is written to `<file>.part` and renamed into place.
HDF5 does its I/O through `_Sink`, which never reports a failed write to HDF5 (HDF5 2.0
crashes when a write fails: tracebacks from its objects, then a segmentation fault when the
file is closed); a full disk ends the write with one WriteError naming the file, and the
`.part` is removed.
"""

from __future__ import annotations

import contextvars
import errno
import functools
import hashlib
import json
import os
import signal
import subprocess
import threading
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from edmd import __version__
from edmd.sim.output_files import OutputError, refuse_special, special_kind
from edmd.sim.spec import RunSpec, memory_limit


class RunFileError(OSError):
    """A run file is missing, truncated, incomplete, damaged or not a run file."""


class CheckpointError(OSError):
    """A checkpoint is damaged or belongs to another run; it is left in place."""


class RunFileTooLarge(RunFileError):
    """A run file is sound but its datasets do not fit into this machine's memory."""


class WriteError(OSError):
    """A run file or checkpoint could not be written (a full disk, an I/O error); no part
    of it is left. `errno` is that of the failed write; the message is one line."""

    def __str__(self):
        return self.args[0]


def write_error(path, what: str, err: OSError) -> WriteError:
    """One line: '<path>: no space left on device while writing the run file'."""
    if err.errno == errno.ENOSPC:
        reason = "no space left on device"
    elif err.strerror:
        reason = err.strerror[:1].lower() + err.strerror[1:]
    else:
        reason = _short(err)
    error = WriteError(f"{path}: {reason} while writing the {what}")
    error.errno, error.filename = err.errno, os.fspath(path)
    return error


# HDF5 1.10 object headers, B-trees and heaps carry checksums of their own (1.8 ones do not).
LIBVER = ("v110", "latest")
DIGEST_ATTR = "attrs_sha256"


SLAB_BYTES = 64 * 2**20  # a large dataset is written in slabs of about this size


def write_dataset(group, name: str, data):
    """The one way a dataset is written: chunked with a Fletcher-32 checksum per chunk, so
    a damaged chunk raises OSError when read. An empty array has no chunk (and no data).
    A large one is written in slabs of whole chunks; between two, a failed write of the
    file (a full disk) or a Ctrl-C stops the writing."""
    _stop_if_failed()
    data = np.asarray(data)
    if data.size == 0 or data.ndim == 0:
        return group.create_dataset(name, data=data)
    if data.nbytes <= SLAB_BYTES:
        return group.create_dataset(name, data=data, chunks=True, fletcher32=True)
    d = group.create_dataset(name, shape=data.shape, dtype=data.dtype, chunks=True,
                             fletcher32=True)
    rows = d.chunks[0] * max(1, SLAB_BYTES // (d.chunks[0] * (data.nbytes // len(data))))
    for start in range(0, len(data), rows):
        d[start:start + rows] = data[start:start + rows]
        _stop_if_failed()
    return d


class _Sink:
    """The file HDF5 writes through (h5py's fileobj driver), which never fails toward HDF5.

    Once a write fails (a full disk), that write and all later ones are kept in memory,
    so that HDF5 reads back what it wrote and ends its work without an error; the failure
    is raised by the writer (`_created`), at the latest when HDF5 has closed the file.
    Signals with a Python handler (Ctrl-C, SIGTERM in `edmd simulate`) that arrive while
    HDF5 runs are held back and handled between two slabs or at the end: the exception a
    handler raises (KeyboardInterrupt, SystemExit) would crash HDF5 as a failed write does
    if it were raised inside its I/O."""

    def __init__(self, path):
        self.path = os.fspath(path)
        self.fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_TRUNC, 0o666)
        self.pos = self.size = 0
        self.error: OSError | None = None
        self.kept: list[tuple[int, bytes]] = []  # (offset, bytes) not written to disk
        self.signals: list[int] = []  # held back, in order of arrival
        self.handlers: dict = {}  # signal -> its handler before the write

    def _pwrite(self, data, offset) -> int:
        return os.pwrite(self.fd, data, offset)

    # The file-object methods h5py's fileobj driver calls.
    def seek(self, offset, whence=os.SEEK_SET):
        self.pos = {os.SEEK_SET: 0, os.SEEK_CUR: self.pos, os.SEEK_END: self.size}[whence] + offset
        return self.pos

    def tell(self):
        return self.pos

    def write(self, data):
        data = memoryview(data).cast("B")
        done = 0
        if self.error is None:
            try:
                while done < len(data):
                    done += self._pwrite(data[done:], self.pos + done)
            except OSError as err:
                self.error = err
        if done < len(data):
            self.kept.append((self.pos + done, bytes(data[done:])))
        self.pos += len(data)
        self.size = max(self.size, self.pos)
        return len(data)

    def readinto(self, buffer):
        buffer = memoryview(buffer).cast("B")
        got = os.preadv(self.fd, [buffer], self.pos) if self.pos < self.size else 0
        if self.kept:
            buffer[got:] = bytes(len(buffer) - got)
        for offset, data in self.kept:
            lo, hi = max(offset, self.pos), min(offset + len(data), self.pos + len(buffer))
            if lo < hi:
                buffer[lo - self.pos:hi - self.pos] = data[lo - offset:hi - offset]
                got = max(got, hi - self.pos)
        self.pos += got
        return got

    def read(self, size=-1):
        buffer = bytearray(max(0, self.size - self.pos) if size < 0 else size)
        return bytes(buffer[:self.readinto(buffer)])

    def truncate(self, size):
        if self.error is None:
            try:
                os.ftruncate(self.fd, size)
            except OSError as err:
                self.error = err
        self.kept = [(o, d[:max(0, size - o)]) for o, d in self.kept if o < size]
        self.size = size
        return size

    def flush(self):
        pass

    def close(self):  # the descriptor is closed by _created, after HDF5 closed the file
        pass

    def hold(self, signum, frame):
        self.signals.append(signum)


_WRITING: contextvars.ContextVar[_Sink | None] = contextvars.ContextVar("writing", default=None)
HELD_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def _stop_if_failed() -> None:
    """Between two HDF5 calls of a write: raise its failed write, or act on a held signal
    (its handler raises KeyboardInterrupt or SystemExit here, outside HDF5)."""
    sink = _WRITING.get()
    if sink is None:
        return
    if sink.error is not None:
        raise sink.error
    if sink.signals:
        signum = sink.signals.pop(0)
        sink.handlers[signum](signum, None)


@contextmanager
def _created(tmp, **kwargs):
    """A new HDF5 file at `tmp` (h5py.File(tmp, "w", **kwargs), libver LIBVER) written
    through a _Sink: a failed write of it raises that OSError, once HDF5 has closed it."""
    import h5py

    sink = _Sink(tmp)
    if threading.current_thread() is threading.main_thread():
        for signum in HELD_SIGNALS:
            handler = signal.getsignal(signum)
            if callable(handler):  # Python code: it must not run inside HDF5
                sink.handlers[signum] = signal.signal(signum, sink.hold)
    token = _WRITING.set(sink)
    try:
        try:
            with h5py.File(sink, "w", libver=LIBVER, **kwargs) as f:
                yield f
        finally:
            _WRITING.reset(token)
            os.close(sink.fd)
            for signum, handler in sink.handlers.items():
                signal.signal(signum, handler)
        if sink.error is not None:
            raise sink.error
    finally:
        for signum in sink.signals:  # held back until HDF5 was done
            signal.raise_signal(signum)


def attrs_of(obj) -> dict:
    """Every attribute of one HDF5 object, read once (h5py's `obj.attrs` builds a new
    manager on each access)."""
    attrs = obj.attrs
    return {key: attrs[key] for key in attrs}


def attrs_digest(f, root: dict | None = None) -> str:
    """SHA-256 over every attribute of the file (name, value), in a fixed order: the root's,
    then each object's in h5py's visit order. `root` is attrs_of(f) when the caller has it.
    Objects without attributes add nothing, so only those with some are opened (most of
    a run file's are datasets without any)."""
    from h5py import h5o

    with_attrs = []
    h5o.visit(f.id, lambda name, info: with_attrs.append(name) if info.num_attrs else None,
              info=True)
    objects = [("/", attrs_of(f) if root is None else root)]
    objects += [(name.decode(), attrs_of(f[name])) for name in with_attrs]
    return _digest(objects)


def _digest(objects) -> str:
    """attrs_digest of [(object name, {attribute: value})], the root first and then the
    others in HDF5's visit order (depth first, names in increasing order)."""
    h = hashlib.sha256()
    for name, attrs in objects:
        for key in sorted(attrs):
            if key != DIGEST_ATTR:
                value = attrs[key]
                value = value.tolist() if hasattr(value, "tolist") else value
                h.update(repr((name, key, value)).encode())
    return h.hexdigest()


def _write_attrs(f, objects: dict) -> str:
    """Write {object name: {attribute: value}} ("/" the root) and return their attrs_digest,
    computed from the values as they read back (numpy's conversion of each), not by reading
    the file again: that cost a sixth of writing a run file."""
    for name, attrs in objects.items():
        target = f.attrs if name == "/" else f[name].attrs
        for key, value in attrs.items():
            target[key] = value
    ordered = sorted((name for name in objects if name != "/" and objects[name]),
                     key=lambda name: tuple(name.split("/")))
    read_back = [(name, {k: np.asarray(v) for k, v in objects[name].items()})
                 for name in ["/", *ordered]]
    return _digest(read_back)


def regenerate_hint(path, spec_json=None) -> str:
    """How to get a good copy of a run file: the workflow reruns it, or the command."""
    hint = "delete it and run snakemake again"
    if spec_json is None:
        return hint + ", or rerun the edmd simulate command that wrote it"
    try:
        spec = stored_spec(spec_json)
    except (TypeError, ValueError):
        return hint
    return f"{hint}, or regenerate it with: {spec.command_line(path)}"


class _StoredSpec(RunSpec):
    """A run description as stored in a file: checked as a description, but not against
    this machine's memory (the run was done, maybe on a larger machine; what reading
    needs is checked by the reader: check_loadable)."""

    def check_resources(self, limit=None) -> None:
        pass


def stored_spec(spec_json) -> RunSpec:
    """The RunSpec stored in a file (SpecError, a ValueError, when it is not valid)."""
    values = json.loads(spec_json)
    _StoredSpec.from_dict(values)
    return RunSpec(**values)


def check_loadable(path, f, names) -> None:
    """RunFileTooLarge when the datasets `names` of the open file `f` would not fit into
    this machine's memory: the file is sound, only too large to load here."""
    need = sum(f[name].size * f[name].dtype.itemsize for name in names)
    limit = memory_limit()
    if need > limit:
        on_disk = os.path.getsize(path)
        raise RunFileTooLarge(
            f"{path}: too large to load on this machine: its datasets take {_size(need)} "
            f"in memory ({_size(on_disk)} on disk), more than the {_size(limit)} of memory "
            "here; read only the datasets needed (edmd.sim.runfile.read_datasets), or use a "
            "machine with more memory")


def _size(nbytes: int) -> str:
    """'3.2 GB' (units of 1024, as the memory estimates of RunSpec)."""
    for unit, scale in (("TB", 2**40), ("GB", 2**30), ("MB", 2**20), ("kB", 2**10)):
        if nbytes >= scale:
            return f"{nbytes / scale:.3g} {unit}"
    return f"{nbytes} bytes"


def _all_datasets(f) -> list[str]:
    import h5py

    names = []
    f.visititems(lambda name, obj: names.append(name) if isinstance(obj, h5py.Dataset)
                 else None)
    return names


def _spec_json_of(f):
    try:
        value = f.attrs["spec"]
        return value.decode() if isinstance(value, bytes) else str(value)
    except Exception:  # a damaged header: no hint from it
        return None


@dataclass
class Snapshots:
    n_col: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    log_velocity_unit: np.ndarray
    log_E: np.ndarray
    w: np.ndarray | None = None  # rough disks: a*w, in the velocity unit (a = 1)

    def physical_velocities(self) -> np.ndarray:
        return self.velocities * np.exp(self.log_velocity_unit)[:, None, None]


@dataclass
class Traces:
    n_col: np.ndarray
    disks: np.ndarray
    velocities: np.ndarray
    log_velocity_unit: np.ndarray


@dataclass
class Run:
    spec: RunSpec
    attrs: dict
    box_width: float
    box_height: float
    initial_positions: np.ndarray
    initial_velocities: np.ndarray
    log_E: np.ndarray | None = None
    energy_stride: int = 1
    snapshots: Snapshots | None = None
    traces: Traces | None = None
    pairs: np.ndarray | None = None
    counters: dict = field(default_factory=dict)
    pressure: dict | None = None
    final_positions: np.ndarray | None = None
    final_velocities: np.ndarray | None = None
    # Rough disks only: the rotational part of log E (same stride as log_E) and the final
    # a*w (in the unit of final_velocities).
    log_E_rot: np.ndarray | None = None
    final_w: np.ndarray | None = None

    @property
    def n_disks(self) -> int:
        return self.initial_positions.shape[0]


@functools.cache  # one `git` process per Python process, not one per run
def git_commit() -> str:
    try:
        here = Path(__file__).resolve().parent
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True,
                             text=True, timeout=5)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def write_run(path, run: Run) -> None:
    """Write atomically: a temporary file renamed into place, so a killed job leaves
    either the old file or none, never a truncated one. A failed write (a full disk)
    raises WriteError and leaves no temporary file; something other than a regular file
    at `path` (a device, a FIFO) raises OutputError and is left as it is."""
    path = Path(path)
    refuse_special(path, "output")
    try:
        _write_run(path, run)
    except (WriteError, OutputError):
        raise
    except OSError as err:  # a full disk, an I/O error: the .part is gone
        raise write_error(path, "run file", err) from None


def _write_run(path: Path, run: Run) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part")
    s = run.spec
    with removed_on_failure(tmp), _created(tmp, track_order=True) as f:
        a = {"spec": s.to_json()}
        for key in ("geometry", "boundary", "phi", "tangential_restitution",
                    "normal_restitution", "seed", "count_walls", "moment_of_inertia"):
            a[key] = getattr(s, key)
        if s.rotating:
            a["roughness"] = s.roughness_used
        a["n_disks"] = run.n_disks
        a["box_width"] = run.box_width
        a["box_height"] = run.box_height
        a["area_fraction"] = run.n_disks * np.pi / (run.box_width * run.box_height)
        a["edmd_version"] = __version__
        a.update(run.attrs)
        groups = {}
        write_dataset(f, "initial/positions", run.initial_positions)
        write_dataset(f, "initial/velocities", run.initial_velocities)
        if run.final_positions is not None:
            write_dataset(f, "final/positions", run.final_positions)
            write_dataset(f, "final/velocities", run.final_velocities)
            if run.final_w is not None:
                write_dataset(f, "final/w", run.final_w)
        if run.log_E is not None:
            write_dataset(f, "energy/log_E", run.log_E)
            groups["energy"] = {"stride": run.energy_stride}
            if run.log_E_rot is not None:
                write_dataset(f, "energy/log_E_rot", run.log_E_rot)
        if run.snapshots is not None:
            g = f.create_group("snapshots")
            for key in ("n_col", "positions", "velocities", "log_velocity_unit", "log_E"):
                write_dataset(g, key, getattr(run.snapshots, key))
            if run.snapshots.w is not None:
                write_dataset(g, "w", run.snapshots.w)
        if run.traces is not None:
            g = f.create_group("traces")
            for key in ("n_col", "disks", "velocities", "log_velocity_unit"):
                write_dataset(g, key, getattr(run.traces, key))
        if run.pairs is not None:
            write_dataset(f, "collisions/pairs", run.pairs)
        f.create_group("counters")
        groups["counters"] = dict(run.counters)
        if run.pressure is not None:
            f.create_group("pressure")
            groups["pressure"] = dict(run.pressure)
        a["complete"] = True
        digest = _write_attrs(f, {"/": a, **groups})
        f.attrs[DIGEST_ATTR] = digest
    durable_replace(tmp, path)


@contextmanager
def removed_on_failure(tmp):
    """A temporary file that does not outlive a failed write (full disk, Ctrl-C, kill)."""
    try:
        yield
    except BaseException:
        try:
            os.remove(tmp)
        except OSError:
            pass
        raise


def durable_replace(tmp, path, what: str = "output") -> None:
    """Rename a finished temporary file into place after its bytes reached the disk, so a
    crash leaves the previous file or the new one, never a torn one. Only a regular file
    is replaced: anything else at `path` raises OutputError (and the temporary is removed)."""
    with removed_on_failure(tmp):
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        refuse_special(path, what)  # a rename over /dev/null would replace the device
        os.replace(tmp, path)
    try:
        fd = os.open(os.path.dirname(os.path.abspath(path)), os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


@contextmanager
def open_run_file(path):
    """Open a finished run file for reading. A missing, truncated, unfinished or damaged
    file raises RunFileError naming it, also for errors while reading inside the block."""
    import h5py

    path = Path(path)
    if not path.exists():
        raise RunFileError(f"{path}: no such run file; run snakemake again, or the edmd "
                           "simulate command that writes it")
    kind = special_kind(path)
    if kind is not None:  # a FIFO would block the read, a device give endless bytes
        raise RunFileError(f"{path}: is {kind}, not a run file")
    try:
        f = h5py.File(path, "r")
    except OSError as err:
        raise RunFileError(f"{path}: not a readable HDF5 file (truncated or corrupt: "
                           f"{_short(err)}); {regenerate_hint(path)}") from None
    with f:
        spec_json = None
        try:
            spec_json = _spec_json_of(f)  # first and alone: the hint survives other damage
            root = attrs_of(f)
            if not root.get("complete", False):
                raise RunFileError(f"{path}: the run did not finish (attribute 'complete' "
                                   f"missing); {regenerate_hint(path, spec_json)}")
            stored = root.get(DIGEST_ATTR)
            if stored is None:
                raise RunFileError(f"{path}: has no checksum of its attributes (written by "
                                   f"an older edmd); {regenerate_hint(path, spec_json)}")
            if stored != attrs_digest(f, root):
                raise RunFileError(f"{path}: damaged (its attributes do not match their "
                                   f"checksum); {regenerate_hint(path)}")
            yield f
        except RunFileError:
            raise
        except (KeyError, OSError, ValueError, TypeError, RuntimeError) as err:
            raise RunFileError(f"{path}: damaged or not an edmd run file ({_short(err)}); "
                               f"{regenerate_hint(path, spec_json)}") from None


def _short(err) -> str:
    return " ".join(str(err).split())[:160]


def read_datasets(path, datasets, attrs=()) -> dict:
    """Only the named datasets and attributes ("group/key" or "key") of one run file: a
    light read for analyses that need a few arrays of many files."""
    with open_run_file(path) as f:
        check_loadable(path, f, datasets)
        out = {name: f[name][()] for name in datasets}
        for name in attrs:
            group, _, key = name.rpartition("/")
            value = (f[group] if group else f).attrs[key]
            out[name] = value.item() if hasattr(value, "item") else value
    return out


@dataclass
class Summary:
    """What `edmd info` prints, read without loading a run's arrays: the description, the
    root attributes and counters, and (first, last, samples) of log E, of its rotational
    part and of the snapshots' and traces' steps (None where the file has none)."""
    spec: RunSpec
    attrs: dict
    n_disks: int
    counters: dict
    energy_stride: int = 1
    log_E: tuple | None = None
    log_E_rot: tuple | None = None
    snapshots: tuple | None = None
    traces: tuple | None = None


def read_summary(path) -> Summary:
    """The Summary of one run file, whatever its size (a run too large to load here still
    has one). Every chunk of every dataset is read once, one at a time, so that HDF5 checks
    its Fletcher-32 sum: damage anywhere is refused as read_run refuses it."""
    def ends(ds):
        return (ds[0].item(), ds[-1].item(), len(ds)) if len(ds) else None

    with open_run_file(path) as f:
        for name in _all_datasets(f):
            ds = f[name]
            for chunk in (ds.iter_chunks() if ds.chunks else [()]):
                ds[chunk]
        a = dict(f.attrs)
        out = Summary(spec=stored_spec(a["spec"]), attrs=a,
                      n_disks=f["initial/positions"].shape[0],
                      counters={k: int(v) for k, v in f["counters"].attrs.items()})
        if "energy" in f:
            out.energy_stride = int(f["energy"].attrs["stride"])
            out.log_E = ends(f["energy/log_E"])
            if "log_E_rot" in f["energy"]:
                out.log_E_rot = ends(f["energy/log_E_rot"])
        for name in ("snapshots", "traces"):
            if name in f:
                setattr(out, name, ends(f[name]["n_col"]))
    return out


def read_run(path) -> Run:
    """Read a whole run file; a missing, truncated or incomplete file raises RunFileError,
    one whose datasets do not fit into this machine's memory RunFileTooLarge."""
    with open_run_file(path) as f:
        a = dict(f.attrs)
        spec = stored_spec(a["spec"])
        check_loadable(path, f, _all_datasets(f))
        run = Run(spec=spec, attrs=a, box_width=float(a["box_width"]),
                  box_height=float(a["box_height"]),
                  initial_positions=f["initial/positions"][()],
                  initial_velocities=f["initial/velocities"][()])
        if "final" in f:
            run.final_positions = f["final/positions"][()]
            run.final_velocities = f["final/velocities"][()]
            if "w" in f["final"]:
                run.final_w = f["final/w"][()]
        if "energy" in f:
            run.log_E = f["energy/log_E"][()]
            run.energy_stride = int(f["energy"].attrs["stride"])
            if "log_E_rot" in f["energy"]:
                run.log_E_rot = f["energy/log_E_rot"][()]
        if "snapshots" in f:
            g = f["snapshots"]
            run.snapshots = Snapshots(*(g[k][()] for k in (
                "n_col", "positions", "velocities", "log_velocity_unit", "log_E")),
                w=g["w"][()] if "w" in g else None)
        if "traces" in f:
            g = f["traces"]
            run.traces = Traces(*(g[k][()] for k in (
                "n_col", "disks", "velocities", "log_velocity_unit")))
        if "collisions" in f:
            run.pairs = f["collisions/pairs"][()]
        run.counters = {k: int(v) for k, v in f["counters"].attrs.items()}
        if "pressure" in f:
            run.pressure = {k: (v if np.ndim(v) else float(v))
                            for k, v in f["pressure"].attrs.items()}
    return run


# ----------------------------------------------------------------------------- checkpoints
# A checkpoint holds the engine's state arrays as raw bytes (so every record layout
# round-trips bit for bit), the SHA-256 of the run description it belongs to, and the
# description itself for the message when it is not this run's.
def spec_digest(spec: RunSpec) -> str:
    return hashlib.sha256(spec.to_json().encode()).hexdigest()


def write_checkpoint(path, spec: RunSpec, arrays: dict, values: dict) -> None:
    """Write atomically and durably (temporary file, fsync, rename): a kill during the
    write, or a failed write (WriteError: a full disk), leaves the previous checkpoint as
    it was and no temporary file."""
    refuse_special(path, "checkpoint")
    try:
        _write_checkpoint(path, spec, arrays, values)
    except (WriteError, OutputError):
        raise
    except OSError as err:  # a full disk, an I/O error: the .part is gone
        raise write_error(path, "checkpoint", err) from None


def _write_checkpoint(path, spec: RunSpec, arrays: dict, values: dict) -> None:
    tmp = f"{path}.part"
    with removed_on_failure(tmp), _created(tmp) as f:
        f.attrs["spec"] = spec.to_json()
        f.attrs["spec_sha256"] = spec_digest(spec)
        for key, value in values.items():
            f.attrs[key] = value
        g = f.create_group("arrays")
        for name, array in arrays.items():
            d = write_dataset(g, name, np.ascontiguousarray(array).view(np.uint8).reshape(-1))
            d.attrs["dtype"] = array.dtype.descr.__repr__()
            d.attrs["shape"] = np.asarray(array.shape, np.int64)
        f.attrs["complete"] = True
        f.attrs[DIGEST_ATTR] = attrs_digest(f)
    durable_replace(tmp, path, "checkpoint")


def read_checkpoint(path, spec: RunSpec, arrays: dict) -> dict:
    """Fill `arrays` (name -> live array) from the checkpoint at `path` and return its
    scalar values. A checkpoint of another run, of another engine layout, or a damaged
    one raises CheckpointError; the file is left where it is."""
    import h5py

    def refuse(why, remedy="delete it to start the run afresh, or pass another --checkpoint"):
        raise CheckpointError(f"{path}: {why}; it is left in place: {remedy}")

    try:
        f = h5py.File(path, "r")
    except OSError as err:
        refuse(f"not a readable checkpoint (truncated or damaged: {_short(err)})")
    with f:
        try:
            if not f.attrs.get("complete", False) or f.attrs.get(DIGEST_ATTR) != attrs_digest(f):
                refuse("damaged checkpoint (its attributes do not match their checksum)")
            if f.attrs["spec_sha256"] != spec_digest(spec):
                differences = run_differences(f.attrs["spec"], spec) or "another description"
                refuse(f"checkpoint of another run ({differences})",
                       "use another --checkpoint path for this run, or delete it if that "
                       "run is not needed")
            g = f["arrays"]
            if set(g) != set(arrays):
                refuse("checkpoint of another engine version (other state arrays)")
            loaded = {}
            for name, live in arrays.items():
                d = g[name]
                if (d.attrs["dtype"] != live.dtype.descr.__repr__()
                        or tuple(d.attrs["shape"]) != live.shape):
                    refuse(f"checkpoint of another engine version (array {name})")
                loaded[name] = d[()]
            values = {k: v for k, v in f.attrs.items()
                      if k not in ("spec", "spec_sha256", "complete", DIGEST_ATTR)}
        except CheckpointError:
            raise
        except (KeyError, OSError, ValueError, TypeError, RuntimeError) as err:
            refuse(f"damaged checkpoint ({_short(err)})")
    for name, live in arrays.items():
        live[...] = loaded[name].view(live.dtype).reshape(live.shape)
    return values


def run_differences(stored_json, spec: RunSpec) -> str:
    """How a stored run description differs from `spec` (up to three keys), or ""."""
    try:
        stored = json.loads(stored_json)
    except ValueError:
        return "its description is unreadable"
    mine = json.loads(spec.to_json())
    diff = [f"{k} {stored.get(k)!r} in it, {mine.get(k)!r} asked"
            for k in sorted(set(stored) | set(mine)) if stored.get(k) != mine.get(k)]
    return "; ".join(diff[:3])
