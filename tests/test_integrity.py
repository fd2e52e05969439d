"""Nothing silently wrong: every file the pipeline reads is verified before use.

Run files and checkpoints carry HDF5 Fletcher-32 checksums per chunk and a digest of their
attributes; analysis arrays and tables a SHA-256 digest. A damaged file is refused with one
line naming it and the remedy; the fault-injection tests corrupt bytes at random offsets and
require every read to either refuse or return exactly the clean content.
"""

import random
import shutil
import struct
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import edmd
from edmd.sim.runfile import CheckpointError, RunFileError, read_run
from edmd.sim.spec import RunSpec
from edmd.pipeline.files import DamagedFileError, load_arrays, save_arrays
from edmd.pipeline.files import read_table, write_csv

ROOT = Path(__file__).resolve().parents[1]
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


def test_fault_injection_analysis_arrays(tmp_path):
    rng = np.random.default_rng(1)
    arrays = dict(log_E=rng.normal(size=3000), seeds=np.arange(4), eps=np.array(0.0123))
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
        assert got.keys() == arrays.keys()
        for k in arrays:
            np.testing.assert_array_equal(got[k], arrays[k])
    assert refused > 150


def test_a_zero_filled_npz_is_one_line_not_a_pickle_traceback(tmp_path):
    path = tmp_path / "energy.npz"
    save_arrays(path, x=np.arange(10.0))
    path.write_bytes(bytes(len(path.read_bytes())))
    with pytest.raises(DamagedFileError, match="not a readable .npz file.*zero-filled"):
        load_arrays(path)
    with pytest.raises(DamagedFileError, match="missing"):
        load_arrays(tmp_path / "none.npz")


def test_an_npz_without_digest_or_with_an_object_array_is_refused(tmp_path):
    np.savez(tmp_path / "old.npz", x=np.arange(3))
    with pytest.raises(DamagedFileError, match="no digest"):
        load_arrays(tmp_path / "old.npz")
    np.savez(tmp_path / "pickled.npz", x=np.array([{"a": 1}], dtype=object))
    with pytest.raises(DamagedFileError, match="not a readable"):
        load_arrays(tmp_path / "pickled.npz")
    with pytest.raises(TypeError, match="Python objects"):
        save_arrays(tmp_path / "o.npz", x=np.array([None], dtype=object))


def test_tables_are_verified_against_their_digest(tmp_path):
    path = tmp_path / "claims.csv"
    rows = [{"scene": "paper_tight", "kurtosis": 0.24}, {"scene": "x", "kurtosis": -0.1}]
    write_csv(path, rows)
    assert read_table(path) == rows
    # sha256sum reads the sidecar too.
    if shutil.which("sha256sum"):
        subprocess.run(["sha256sum", "-c", "--quiet", f"{path}.sha256"], cwd=tmp_path,
                       check=True)
    path.write_text(path.read_text().replace("0.24", "1.87"))
    with pytest.raises(DamagedFileError, match="claims.csv: damaged"):
        read_table(path)
    write_csv(path, rows)
    Path(f"{path}.sha256").unlink()
    with pytest.raises(DamagedFileError, match="digest .* is missing"):
        read_table(path)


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
def load_script_common():
    sys.path.insert(0, str(ROOT / "workflow/scripts"))
    hook = sys.excepthook
    try:
        import script_common
    finally:
        sys.excepthook = hook  # run_guard's hook is for workflow jobs
    return script_common


def test_an_ensemble_missing_a_seed_file_stops_naming_it(tmp_path, run_file):
    """Was: the claims computed over 3 seeds of 4. Each stage gets its run files one per
    expected seed (params.runs, from workflow/rules/common.smk): K seeds or it stops."""
    common = load_script_common()
    folder = tmp_path / "results/runs/paper_tight/seeds1-4"
    folder.mkdir(parents=True)
    files = [str(folder / f"seed{seed}.h5") for seed in (1, 2, 3, 4)]
    for seed in (1, 2, 4):
        shutil.copy(run_file, folder / f"seed{seed}.h5")
    job = SimpleNamespace(params=SimpleNamespace(runs={"paper_tight": files}))
    with pytest.raises(RunFileError, match=r"seed3\.h5: no such run file"):
        common.load_runs(job, "paper_tight", ["energy/log_E"], attrs=["seed"])
    shutil.copy(run_file, folder / "seed3.h5")
    assert len(common.load_runs(job, "paper_tight", ["energy/log_E"])) == 4
