"""Nothing silently wrong: every file the pipeline reads is verified before use.

Run files and checkpoints carry HDF5 Fletcher-32 checksums per chunk and a digest of their
attributes; analysis arrays (.npz) the zip format's CRC-32 of each member, which
load_arrays reads to its end; tables (.csv, .tsv) their SHA-256 as their last line. A damaged
file is refused with one line naming it and the remedy, and is left where it is; the
fault-injection tests corrupt bytes at random offsets and require every read to either
refuse or return exactly the clean content.
"""

import hashlib
import io
import random
import shutil
import struct
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import edmd
from edmd.sim.runfile import CheckpointError, RunFileError, read_run, write_run
from edmd.sim.spec import RunSpec
from edmd.pipeline.files import DamagedFileError, load_arrays, save_arrays
from edmd.pipeline.files import read_table, with_digest, write_csv

EDMD = [sys.executable, "-m", "edmd.cli"]
SPEC = dict(lx=4, ly=4, collisions=3000, snapshot_every=500, trace_every=100,
            trace_disks=[0, 5], record_pressure=True, record_pairs=True)


def corrupt(data: bytes, seed: int) -> bytes:
    """1 to 64 random bytes at a random offset (the same damage for the same seed)."""
    r = random.Random(seed)
    d = bytearray(data)
    start = r.randrange(len(d))
    for i in range(start, min(len(d), start + r.choice((1, 8, 64)))):
        d[i] = r.randrange(256)
    return bytes(d)


def run_content(path):
    run = read_run(path)
    arrays = {k: v for k, v in vars(run).items() if isinstance(v, np.ndarray)}
    for block in (run.snapshots, run.traces):
        arrays.update({f"{type(block).__name__}.{k}": v for k, v in vars(block).items()})
    attrs = {k: (v.tolist() if hasattr(v, "tolist") else v) for k, v in run.attrs.items()}
    return arrays, repr((attrs, run.counters, run.pressure, run.spec, run.energy_stride))


def assert_same(a, b):
    assert a[1] == b[1]
    assert a[0].keys() == b[0].keys()
    for k in a[0]:
        np.testing.assert_array_equal(a[0][k], b[0][k], err_msg=k)


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("run") / "run.h5"
    edmd.simulate(RunSpec(**SPEC), out=path)
    return path


def test_every_dataset_of_a_run_file_has_a_checksum(run_file):
    import h5py

    with h5py.File(run_file) as f:
        datasets = []
        f.visititems(lambda n, o: datasets.append(o) if isinstance(o, h5py.Dataset) else None)
        assert datasets
        for d in datasets:
            assert d.fletcher32 or d.size == 0, d.name


@pytest.mark.parametrize("extra", [
    dict(),
    dict(moment_of_inertia=0.5, roughness=0.0),
    dict(geometry="random", boundary="periodic", area_fraction=0.05, record_pressure=False),
])
def test_the_digest_written_is_that_of_the_attributes_read_back(tmp_path, extra):
    """write_run computes the attributes' digest from the values it writes; it equals the
    digest of the attributes as h5py reads them back (walls with pressure and pairs, rough
    disks, a periodic box), and a changed attribute no longer matches it."""
    import h5py

    from edmd.sim.runfile import DIGEST_ATTR, attrs_digest

    path = tmp_path / "run.h5"
    edmd.simulate(RunSpec(**{**SPEC, **extra}), out=path)
    with h5py.File(path, "a") as f:
        assert f.attrs[DIGEST_ATTR] == attrs_digest(f)
        f["counters"].attrs["disk_collisions"] = f["counters"].attrs["disk_collisions"] + 1
        assert f.attrs[DIGEST_ATTR] != attrs_digest(f)


def test_plausible_doubles_over_a_run_file_are_refused_naming_the_command(run_file, tmp_path):
    """A case that was tried: plausible doubles over a few KB in the middle of a run file
    changed the claims with exit code 0. Now the read fails naming the file and how to redo
    it."""
    data = bytearray(run_file.read_bytes())
    middle = len(data) // 2
    data[middle:middle + 4096] = struct.pack("<512d", *[0.25] * 512)
    bad = tmp_path / "seed2.h5"
    bad.write_bytes(bytes(data))
    with pytest.raises(RunFileError) as err:
        read_run(bad)
    message = str(err.value)
    assert message.startswith(f"{bad}: damaged") and "\n" not in message
    assert "edmd simulate" in message and "--lx 4" in message and "--out" in message
    info = subprocess.run([*EDMD, "info", str(bad)], capture_output=True, text=True)
    assert info.returncode == 1 and str(bad) in info.stderr and "damaged" in info.stderr
    assert "Traceback" not in info.stderr and info.stdout == ""


def test_fault_injection_run_file(run_file, tmp_path):
    """Random damage anywhere in a run file: refused naming the file, or read identically."""
    clean = run_content(run_file)
    data = run_file.read_bytes()
    bad = tmp_path / "bad.h5"
    refused = 0
    for seed in range(150):
        bad.write_bytes(corrupt(data, seed))
        try:
            got = run_content(bad)
        except RunFileError as err:
            assert str(err).startswith(str(bad)) and "\n" not in str(err)
            refused += 1
            continue
        assert_same(got, clean)
    assert refused > 75  # most bytes of a run file matter


def refused_naming(error_type, path, read):
    """read() raises error_type with one line that names `path` and the remedy; the file is
    left where it is."""
    with pytest.raises(error_type) as err:
        read()
    message = str(err.value)
    assert message.startswith(f"{path}: ") and "\n" not in message, message
    assert "run snakemake again" in message, message
    assert Path(path).exists()
    return message


def flipped(data: bytes, offset: int) -> bytes:
    d = bytearray(data)
    d[offset] ^= 0x01
    return bytes(d)


def truncated(data: bytes) -> bytes:
    return data[:len(data) // 2]


def zero_filled(data: bytes) -> bytes:
    return bytes(len(data))


# ----------------------------------------------------------------------------- run files
def run_file_damage(data: bytes, path, how: str) -> bytes:
    """The bytes of the run file at `path` damaged: one bit in the first chunk of a dataset,
    in the value of an attribute, or the whole file truncated or zero-filled."""
    import h5py

    if how == "truncated":
        return truncated(data)
    if how == "zero-filled":
        return zero_filled(data)
    with h5py.File(path) as f:
        if how == "dataset chunk":
            chunk = f["energy/log_E"].id.get_chunk_info(0)
            return flipped(data, chunk.byte_offset + chunk.size // 2)
        value = {"float attribute": struct.pack("<d", float(f.attrs["box_width"])),
                 "string attribute": f.attrs["spec"].encode()}[how]
    assert data.count(value) == 1
    return flipped(data, data.index(value) + len(value) // 2)


@pytest.mark.parametrize("how", ["dataset chunk", "float attribute", "string attribute",
                                 "truncated", "zero-filled"])
def test_a_damaged_run_file_is_refused_naming_it(run_file, tmp_path, how):
    bad = tmp_path / "seed1.h5"
    bad.write_bytes(run_file_damage(run_file.read_bytes(), run_file, how))
    message = refused_naming(RunFileError, bad, lambda: run_content(bad))
    assert "damaged" in message or "not a readable HDF5 file" in message


def test_a_run_file_round_trips_exactly(run_file, tmp_path):
    again = tmp_path / "again.h5"
    write_run(again, read_run(run_file))
    assert_same(run_content(again), run_content(run_file))


# ----------------------------------------------------------------------------- arrays
ARRAYS = dict(log_E=np.random.default_rng(1).normal(size=3000), seeds=np.arange(4),
              eps=np.array(0.0123), special=np.array([np.nan, np.inf, -0.0, 5e-324]),
              flags=np.array([True, False]), names=np.array(["paper_tight", "elastic"]),
              none=np.zeros((0, 2)))


def assert_identical(got: dict, expected: dict):
    assert got.keys() == expected.keys()
    for k, a in expected.items():
        assert (got[k].dtype, got[k].shape) == (a.dtype, a.shape), k
        assert got[k].tobytes() == a.tobytes(), k


def member_data_offset(data: bytes, name: str, nbytes: int) -> int:
    """Where the bytes of array `name` start in an uncompressed .npz file."""
    with zipfile.ZipFile(io.BytesIO(data)) as archive:
        info = archive.getinfo(f"{name}.npy")
        member = archive.read(info)
    local = data[info.header_offset:info.header_offset + 30]
    name_length, extra_length = struct.unpack("<HH", local[26:30])
    start = info.header_offset + 30 + name_length + extra_length
    return start + len(member) - nbytes


def test_arrays_round_trip_exactly(tmp_path):
    path = tmp_path / "energy.npz"
    save_arrays(path, **ARRAYS)
    assert_identical(load_arrays(path), ARRAYS)
    assert_identical(load_arrays(path, ["seeds", "eps"]), {k: ARRAYS[k] for k in ("seeds", "eps")})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["energy.npz"]  # nothing beside it


@pytest.mark.parametrize("save", [np.savez, np.savez_compressed])
def test_plain_npz_files_are_read_and_checked(tmp_path, save):
    """Files of np.savez and np.savez_compressed read alike, and either refuses a flipped
    byte in an array's data (for the compressed one: in the deflated stream)."""
    path = tmp_path / "plain.npz"
    save(path, **ARRAYS)
    assert_identical(load_arrays(path), ARRAYS)
    data = path.read_bytes()
    with zipfile.ZipFile(path) as archive:
        info = archive.getinfo("log_E.npy")
    offset = (member_data_offset(data, "log_E", ARRAYS["log_E"].nbytes) + 1000
              if save is np.savez else info.header_offset + 30 + len(info.filename)
              + info.compress_size // 2)
    path.write_bytes(flipped(data, offset))
    refused_naming(DamagedFileError, path, lambda: load_arrays(path))


@pytest.mark.parametrize("save", [save_arrays, np.savez_compressed])
def test_a_wrong_crc_alone_is_refused(tmp_path, save):
    """The CRC-32 is compared on the read path load_arrays takes: a file whose content is
    intact but whose stored CRC of one member (local header and central directory) was
    changed is refused, for a small member and a large one, stored or deflated."""
    path = tmp_path / "energy.npz"
    for name in ("eps", "log_E"):
        save(path, **ARRAYS)
        data = bytearray(path.read_bytes())
        with zipfile.ZipFile(path) as archive:
            info = archive.getinfo(f"{name}.npy")
        crc = struct.pack("<I", info.CRC)
        other = struct.pack("<I", info.CRC ^ 1)
        assert data.count(crc) == 2  # local header and central directory
        path.write_bytes(bytes(data).replace(crc, other))
        message = refused_naming(DamagedFileError, path, lambda: load_arrays(path))
        assert "Bad CRC-32" in message and f"{name}.npy" in message


@pytest.mark.parametrize("how", ["flipped in data", "truncated", "zero-filled", "empty"])
def test_a_damaged_npz_is_refused_naming_it(tmp_path, how):
    path = tmp_path / "energy.npz"
    save_arrays(path, **ARRAYS)
    data = path.read_bytes()
    damaged = {"flipped in data": lambda: flipped(
                   data, member_data_offset(data, "log_E", ARRAYS["log_E"].nbytes) + 777),
               "truncated": lambda: truncated(data),
               "zero-filled": lambda: zero_filled(data),
               "empty": lambda: b""}[how]()
    path.write_bytes(damaged)
    message = refused_naming(DamagedFileError, path, lambda: load_arrays(path))
    assert message.startswith(f"{path}: damaged (")
    assert message.endswith("delete it and run snakemake again: the rule that writes it reruns")
    if how == "flipped in data":
        assert "Bad CRC-32 for file 'log_E.npy'" in message
        # Every member is checked, also when only others are asked for.
        refused_naming(DamagedFileError, path, lambda: load_arrays(path, ["seeds"]))
    else:
        assert "pickle" not in message and "Traceback" not in message


def test_fault_injection_analysis_arrays(tmp_path):
    arrays = {k: ARRAYS[k] for k in ("log_E", "seeds", "eps")}
    path = tmp_path / "energy.npz"
    save_arrays(path, **arrays)
    data = path.read_bytes()
    refused = 0
    for seed in range(300):
        path.write_bytes(corrupt(data, seed))
        try:
            got = load_arrays(path)
        except DamagedFileError as err:
            assert str(err).startswith(f"{path}: ") and "\n" not in str(err)
            assert "snakemake" in str(err)
            refused += 1
            continue
        assert_identical(got, arrays)
    assert refused > 150


def test_missing_or_object_arrays_are_refused(tmp_path):
    with pytest.raises(DamagedFileError, match=r"none\.npz: missing; run snakemake again"):
        load_arrays(tmp_path / "none.npz")
    save_arrays(tmp_path / "a.npz", x=np.arange(3))
    with pytest.raises(DamagedFileError, match="has no array 'y'"):
        load_arrays(tmp_path / "a.npz", ["x", "y"])
    np.savez(tmp_path / "pickled.npz", x=np.array([{"a": 1}], dtype=object))
    with pytest.raises(DamagedFileError, match="array 'x' is not readable.*allow_pickle"):
        load_arrays(tmp_path / "pickled.npz")
    with pytest.raises(TypeError, match="Python objects"):
        save_arrays(tmp_path / "o.npz", x=np.array([None], dtype=object))


# ----------------------------------------------------------------------------- tables
ROWS = [{"scene": "paper_tight", "reading": "tight", "kurtosis": 0.24, "n": 3.0,
         "ok": True, "claim": 'E ~ exp(-eps n), "e = 0.8", #1\nsecond line'},
        {"scene": "x", "reading": "literal", "kurtosis": -0.1, "n": 1e-300, "ok": False,
         "claim": ""}]


def test_a_table_round_trips_exactly_with_its_digest_as_last_line(tmp_path):
    path = tmp_path / "claims.csv"
    write_csv(path, ROWS)
    assert read_table(path) == ROWS
    assert sorted(p.name for p in tmp_path.iterdir()) == ["claims.csv"]  # no sidecar
    data = path.read_bytes()
    body, last = data[:data.rindex(b"\n", 0, -1) + 1], data[data.rindex(b"\n", 0, -1) + 1:]
    assert last == f"# sha256 {hashlib.sha256(body).hexdigest()}\r\n".encode()
    write_csv(path, [])
    assert read_table(path) == []


def test_pandas_reads_a_table_without_its_digest_line(tmp_path):
    pd = pytest.importorskip("pandas")
    path = tmp_path / "claims.csv"
    write_csv(path, ROWS)
    frame = pd.read_csv(path, skipfooter=1, engine="python", keep_default_na=False)
    assert frame.to_dict("records") == ROWS


def test_a_tsv_with_its_digest_line_is_read(tmp_path):
    """A TSV (delimiter="\\t") carries the same digest line, which with_digest appends."""
    path = tmp_path / "all.tsv"
    path.write_bytes(with_digest(b"s\tcpu_time\tmax_rss\n1.5\t0.7\t80.25\n"))
    assert read_table(path, delimiter="\t") == [{"s": 1.5, "cpu_time": 0.7, "max_rss": 80.25}]


def csv_damage(data: bytes, how: str) -> bytes:
    return {"flipped in body": lambda: data.replace(b"0.24", b"1.24"),
            "flipped in digest": lambda: flipped(data, len(data) - 5),
            "truncated": lambda: truncated(data),
            "last line cut": lambda: data[:-1],
            "digest line removed": lambda: data[:data.rindex(b"#")],
            "zero-filled": lambda: zero_filled(data),
            "empty": lambda: b"",
            "not UTF-8": lambda: None}[how]()


@pytest.mark.parametrize("how", ["flipped in body", "flipped in digest", "truncated",
                                 "last line cut", "digest line removed", "zero-filled",
                                 "empty", "not UTF-8"])
def test_a_damaged_table_is_refused_naming_it(tmp_path, how):
    path = tmp_path / "claims.csv"
    write_csv(path, ROWS)
    if how == "not UTF-8":  # a body that matches its digest but is not text
        path.write_bytes(with_digest(b"scene\n\xff\xfe\n"))
    else:
        path.write_bytes(csv_damage(path.read_bytes(), how))
    message = refused_naming(DamagedFileError, path, lambda: read_table(path))
    if how != "not UTF-8":
        assert message.startswith(f"{path}: damaged (")
    assert message.endswith("delete it and run snakemake again: the rule that writes it reruns")


def test_a_missing_table_says_to_run_snakemake(tmp_path):
    with pytest.raises(DamagedFileError, match=r"none\.csv: missing; run snakemake again"):
        read_table(tmp_path / "none.csv")


def test_fault_injection_tables(tmp_path):
    path = tmp_path / "claims.csv"
    write_csv(path, ROWS)
    data = path.read_bytes()
    refused = 0
    for seed in range(200):
        path.write_bytes(corrupt(data, seed))
        try:
            got = read_table(path)
        except DamagedFileError as err:
            assert str(err).startswith(f"{path}: ") and "\n" not in str(err)
            refused += 1
            continue
        assert got == ROWS
    assert refused > 190


def test_fault_injection_checkpoint(tmp_path):
    """A damaged checkpoint is refused and left in place, or it resumes bit-identically."""
    from edmd.sim.engine import Simulation
    from edmd.sim import geometry

    spec = RunSpec(lx=4, ly=4, collisions=3000, segment_collisions=1000)
    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h)
    sim.start()
    sim.run_to(3000, stop_at_boundary=True)
    path = tmp_path / "run.checkpoint"
    sim.save_checkpoint(path)
    sim.run_to(3000)
    final = sim.positions_now()
    data = path.read_bytes()
    refused = 0
    for seed in range(100):
        path.write_bytes(corrupt(data, seed))
        resumed = Simulation(spec, pos, vel, w, h)
        resumed.start()
        try:
            resumed.load_checkpoint(path)
        except CheckpointError as err:
            assert str(err).startswith(str(path)) and "left in place" in str(err)
            assert path.exists()
            refused += 1
            continue
        resumed.run_to(3000)
        np.testing.assert_array_equal(resumed.positions_now(), final)
    assert refused > 50


# ----------------------------------------------------------------------------- ensembles
def test_an_ensemble_missing_a_seed_file_stops_naming_it(tmp_path, run_file):
    """Was: the claims computed over 3 seeds of 4. Each stage gets its scene's run files one
    per expected seed (run_files in workflow/rules/common.smk) and reads them all
    (edmd.pipeline.stages.read_runs): K seeds or it stops, naming the missing one."""
    from edmd.pipeline.stages import read_runs

    folder = tmp_path / "results/runs/paper_tight"
    folder.mkdir(parents=True)
    files = [str(folder / f"seed{seed}.h5") for seed in (1, 2, 3, 4)]
    for seed in (1, 2, 4):
        shutil.copy(run_file, folder / f"seed{seed}.h5")
    with pytest.raises(RunFileError, match=r"seed3\.h5: no such run file; run snakemake"):
        read_runs(files, ["energy/log_E"], attrs=["seed"])
    shutil.copy(run_file, folder / "seed3.h5")
    assert len(read_runs(files, ["energy/log_E"])) == 4
