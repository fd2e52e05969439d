"""Outputs and checkpoints: checked and claimed before the first collision, never lost.

Each case is one a hostile user tried: the checkpoint equal to the output, an output that
is a directory, a device, a FIFO or cannot be created, two runs on one output, a checkpoint
of another run or a damaged one, a kill during a checkpoint write, Ctrl-C, a full disk
while writing the run file or a checkpoint, a closed pipe.
"""

import errno
import os
import signal
import stat
import subprocess
import sys
import time

import numpy as np
import pytest

import edmd
from edmd.sim.runfile import CheckpointError, WriteError
from edmd.sim.spec import RunSpec
from edmd.sim.output_files import OutputError, claimed

EDMD = [sys.executable, "-m", "edmd.cli"]
SHORT = ["simulate", "--collisions", "2000", "--quiet"]


def cli(*args, cwd=None):
    return subprocess.run([*EDMD, *args], capture_output=True, text=True, cwd=cwd)


def one_line_error(result, *words):
    assert result.returncode != 0
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    for word in words:
        assert word in lines[0], lines[0]
    return lines[0]


def test_checkpoint_equal_to_output_is_refused_and_keeps_the_file(tmp_path):
    """Was: 'wrote X', exit 0, and X gone (the finished run deleted its checkpoint)."""
    x = tmp_path / "X"
    x.write_bytes(b"a previous result")
    one_line_error(cli(*SHORT, "--out", str(x), "--checkpoint", str(x)),
                   "cannot be the output file itself")
    assert x.read_bytes() == b"a previous result"
    (tmp_path / "link").symlink_to(x)
    one_line_error(cli(*SHORT, "--out", str(x), "--checkpoint", str(tmp_path / "link")),
                   "cannot be the output file itself")


def test_an_output_that_cannot_be_written_is_refused_before_the_run(tmp_path):
    folder = tmp_path / "somewhere"
    folder.mkdir()
    start = time.perf_counter()
    long_run = ["simulate", "--collisions", "100000000", "--quiet"]
    one_line_error(cli(*long_run, "--out", str(folder)), "is a directory")
    (tmp_path / "file").write_text("")
    one_line_error(cli(*long_run, "--out", str(tmp_path / "file/run.h5")), "is a file")
    assert time.perf_counter() - start < 30  # refused up front, not after 1e8 collisions
    assert not list(tmp_path.rglob("*.part")) and not list(tmp_path.rglob("*.lock"))


def test_two_runs_on_one_output_the_second_is_refused(tmp_path):
    out = tmp_path / "run.h5"
    first = subprocess.Popen([*EDMD, "simulate", "--collisions", "100000000", "--quiet",
                              "--out", str(out)], stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.time() + 30
        while not os.path.exists(f"{out}.lock") and time.time() < deadline:
            time.sleep(0.05)
        line = one_line_error(cli(*SHORT, "--out", str(out)), "in use by another run",
                              f"pid {first.pid}")
        assert str(out) in line
    finally:
        first.send_signal(signal.SIGTERM)
        first.wait(30)
    # SIGTERM cleans up like Ctrl-C: no temporary file, no lock left.
    assert not os.path.exists(f"{out}.lock") and not os.path.exists(f"{out}.part")
    assert first.returncode != 0


def test_a_stale_lock_of_a_killed_run_is_not_in_the_way(tmp_path):
    out = tmp_path / "run.h5"
    (tmp_path / "run.h5.lock").write_text("999999\n")  # flock died with its process
    assert cli(*SHORT, "--out", str(out)).returncode == 0
    assert out.exists() and not (tmp_path / "run.h5.lock").exists()


def test_lock_is_exclusive_within_a_process_too(tmp_path):
    out = tmp_path / "run.h5"
    with claimed(out, None):
        with pytest.raises(OutputError, match="in use by another run"):
            with claimed(out, None):
                pass
    with claimed(out, None):  # released on exit
        pass


def checkpoint_of(spec, collisions, path, keep=False):
    """A checkpoint of `spec` after `collisions` (with keep, also the simulation)."""
    from edmd.sim import geometry
    from edmd.sim.engine import Simulation

    sim = Simulation(spec, *geometry.initial_state(spec))
    sim.start()
    sim.run_to(collisions, stop_at_boundary=True)
    sim.save_checkpoint(path)
    return (sim, path) if keep else path


def test_a_checkpoint_of_another_run_is_refused_and_left_in_place(tmp_path):
    """Was: silently ignored, then deleted."""
    checkpoint = checkpoint_of(RunSpec(collisions=200000, seed=2, segment_collisions=1000),
                               2000, tmp_path / "c.checkpoint")
    before = checkpoint.read_bytes()
    line = one_line_error(cli(*SHORT, "--seed", "5", "--out", str(tmp_path / "a.h5"),
                              "--checkpoint", str(checkpoint)),
                          "checkpoint of another run", "seed 2 in it, 5 asked", "left in place")
    assert str(checkpoint) in line
    assert checkpoint.read_bytes() == before and not (tmp_path / "a.h5").exists()


@pytest.mark.parametrize("damage", ["truncated", "random bytes"])
def test_a_damaged_checkpoint_is_refused_in_one_line_and_left_in_place(tmp_path, damage):
    checkpoint = tmp_path / "run.h5.checkpoint"
    spec = RunSpec(collisions=2000, segment_collisions=1000)
    from edmd.sim import geometry
    from edmd.sim.engine import Simulation

    sim = Simulation(spec, *geometry.initial_state(spec))
    sim.start()
    sim.run_to(2000, stop_at_boundary=True)
    sim.save_checkpoint(checkpoint)
    data = checkpoint.read_bytes()
    bad = data[:3000] if damage == "truncated" else os.urandom(len(data))
    checkpoint.write_bytes(bad)
    for _ in range(2):  # every rerun says the same, nothing is deleted
        one_line_error(cli(*SHORT, "--segment-collisions", "1000",
                           "--out", str(tmp_path / "run.h5")),
                       str(checkpoint), "left in place", "delete it to start the run afresh")
        assert checkpoint.read_bytes() == bad


def test_a_kill_during_a_checkpoint_write_leaves_the_previous_one_usable(tmp_path):
    """The checkpoint is written to <checkpoint>.part, fsynced and renamed: a kill during
    the write leaves a torn .part beside an intact previous checkpoint; the rerun resumes
    from that one and ends bit-identical to an uninterrupted run."""
    from edmd.sim import geometry
    from edmd.sim.engine import Simulation

    spec = RunSpec(collisions=4000, segment_collisions=1000)
    reference = edmd.simulate(spec)
    checkpoint = tmp_path / "run.checkpoint"
    sim = Simulation(spec, *geometry.initial_state(spec))
    sim.start()
    sim.run_to(4000, stop_at_boundary=True)
    sim.save_checkpoint(checkpoint)
    sim.run_to(4000, stop_at_boundary=True)
    sim.save_checkpoint(f"{checkpoint}.next")
    torn = open(f"{checkpoint}.next", "rb").read()
    (tmp_path / "run.checkpoint.part").write_bytes(torn[: len(torn) // 3])
    from edmd.sim.runner import simulate

    resumed = simulate(spec, out=tmp_path / "run.h5", checkpoint=checkpoint)
    np.testing.assert_array_equal(resumed.final_positions, reference.final_positions)
    np.testing.assert_array_equal(resumed.log_E, reference.log_E)
    assert not checkpoint.exists()


def test_ctrl_c_ends_in_one_line_and_leaves_no_part_file(tmp_path):
    out = tmp_path / "run.h5"
    # SIGINT as at a terminal, also when the tests run from a shell's background job (which
    # starts them with SIGINT ignored); and no 10^8-collision run left behind if it fails.
    proc = subprocess.Popen([*EDMD, "simulate", "--collisions", "100000000", "--quiet",
                             "--checkpoint-every", "0.2", "--out", str(out)],
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.time() + 60
        while not os.path.exists(f"{out}.checkpoint") and time.time() < deadline:
            time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 130
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert "interrupted" in err and "resumes from the checkpoint" in err
    assert not list(tmp_path.glob("*.part")) and not list(tmp_path.glob("*.lock"))


def test_a_full_disk_ends_in_one_line_and_leaves_no_part_file(tmp_path, monkeypatch, capsys):
    """The third dataset of the run file fails to be written, as on a full disk."""
    import edmd.sim.runfile as io
    from edmd import cli

    written = []
    write_dataset = io.write_dataset

    def full(group, name, data):
        if len(written) == 2:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        written.append(name)
        return write_dataset(group, name, data)

    monkeypatch.setattr(io, "write_dataset", full)
    out = tmp_path / "run.h5"
    assert cli.main([*SHORT, "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert err.startswith(f"edmd simulate: error: {out}: no space left on device while "
                          "writing the run file; free space and run the same command again")
    assert not list(tmp_path.iterdir())  # no result, no .part, no lock


# A disk that fills while HDF5 writes: the write of the file itself fails. (HDF5 2.0 met
# that with tracebacks of its objects and a segmentation fault, exit status 139, so the
# case runs in a process of its own.) `FULL_AFTER` bytes reach the disk, then no more.
FULL_DISK = """
import errno, os, sys
import edmd.sim.runfile as io
from edmd import cli

io.SLAB_BYTES = int(os.environ.get("SLAB_BYTES", io.SLAB_BYTES))
room = [int(os.environ["FULL_AFTER"])]
pwrite = io._Sink._pwrite

def pwrite_until_full(self, data, offset):
    if not self.path.endswith(os.environ["FULL_SUFFIX"]):
        return pwrite(self, data, offset)
    if room[0] <= 0:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    n = pwrite(self, data[:room[0]], offset)  # a short write, then the disk is full
    room[0] -= n
    return n

io._Sink._pwrite = pwrite_until_full
sys.exit(cli.main(sys.argv[1:]))
"""


@pytest.mark.parametrize("full_after, slab", [(0, None), (3000, None), (200_000, 65536)])
def test_a_disk_full_during_the_hdf5_write_ends_in_one_line(tmp_path, full_after, slab):
    """Full from the start, after the first few blocks, and midway through a dataset
    written in slabs: one line, exit 1, no .part, and no crash."""
    out = tmp_path / "run.h5"
    env = {**os.environ, "FULL_AFTER": str(full_after), "FULL_SUFFIX": "run.h5.part",
           **({"SLAB_BYTES": str(slab)} if slab else {})}
    result = subprocess.run([sys.executable, "-c", FULL_DISK, *SHORT, "--collisions",
                             "100000", "--out", str(out)], capture_output=True, text=True,
                            env=env, timeout=300)
    assert result.returncode == 1, (result.returncode, result.stderr[-2000:])
    line = one_line_error(result, f"{out}: no space left on device while writing the run "
                          "file", "free space and run the same command again")
    assert "HDF5" not in line and "errno" not in line
    assert not list(tmp_path.iterdir())  # no result, no .part, no lock
    # With room for it, the same command writes the run.
    assert cli(*SHORT, "--collisions", "100000", "--out", str(out)).returncode == 0


def test_a_failed_checkpoint_write_is_reported_once_and_the_run_goes_on(tmp_path,
                                                                           monkeypatch, capsys):
    """The first checkpoint is written, then the disk is full: one line on stderr, the run
    ends as an uninterrupted one, and the checkpoint on disk stays the first one."""
    import edmd.sim.runfile as io
    from edmd.sim.runner import simulate

    spec = RunSpec(collisions=40000, segment_collisions=2000)
    reference = edmd.simulate(spec)
    checkpoint = tmp_path / "run.h5.checkpoint"
    pwrite = io._Sink._pwrite
    files, kept, failed = [], [], []

    def full_after_the_first(self, data, offset):
        if not self.path.endswith(".checkpoint.part"):
            return pwrite(self, data, offset)
        if self not in files:  # a new checkpoint write begins
            files.append(self)
            if len(files) > 1:
                kept.append(checkpoint.read_bytes())
        if len(files) > 1:
            failed.append(offset)
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return pwrite(self, data, offset)

    monkeypatch.setattr(io._Sink, "_pwrite", full_after_the_first)
    run = simulate(spec, out=tmp_path / "run.h5", checkpoint=checkpoint, checkpoint_every_s=0)
    assert len(files) > 3 and failed  # several attempts failed ...
    assert len(set(kept)) == 1  # ... each with the first checkpoint in place
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err  # said once
    assert err[0].startswith(f"edmd: {checkpoint}: no space left on device while writing the "
                             "checkpoint; the run goes on, keeping the previous checkpoint "
                             "(step ")
    np.testing.assert_array_equal(run.final_positions, reference.final_positions)
    np.testing.assert_array_equal(run.log_E, reference.log_E)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.h5"]  # no .part, no lock


def test_a_checkpoint_write_on_a_full_disk_raises_one_write_error(tmp_path, monkeypatch):
    import edmd.sim.runfile as io

    sim, checkpoint = checkpoint_of(RunSpec(collisions=4000, segment_collisions=1000), 4000,
                                    tmp_path / "c.checkpoint", keep=True)
    before = checkpoint.read_bytes()

    def full(self, data, offset):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(io._Sink, "_pwrite", full)
    sim.run_to(4000, stop_at_boundary=True)
    with pytest.raises(WriteError) as err:
        sim.save_checkpoint(checkpoint)
    assert err.value.errno == errno.ENOSPC
    assert str(err.value) == f"{checkpoint}: no space left on device while writing the checkpoint"
    assert checkpoint.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.checkpoint"]


def test_ctrl_c_inside_an_hdf5_write_waits_for_it_to_end(tmp_path, monkeypatch):
    """A signal that arrives while HDF5 writes is acted on once HDF5 is out of the way:
    KeyboardInterrupt, no .part, the handler as it was."""
    import edmd.sim.runfile as io

    pwrite = io._Sink._pwrite
    sent = []

    def interrupted(self, data, offset):
        if not sent:
            sent.append(os.kill(os.getpid(), signal.SIGINT))
        return pwrite(self, data, offset)

    monkeypatch.setattr(io._Sink, "_pwrite", interrupted)
    handler = signal.getsignal(signal.SIGINT)
    with pytest.raises(KeyboardInterrupt):
        io.write_run(tmp_path / "run.h5", edmd.simulate(RunSpec(collisions=2000)))
    assert sent and signal.getsignal(signal.SIGINT) is handler
    assert not list(tmp_path.iterdir())


def special_files(tmp_path):
    """A FIFO, and a character device like /dev/null when this process may make one."""
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    found = {"FIFO": fifo}
    try:
        os.mknod(tmp_path / "null", 0o666 | stat.S_IFCHR, os.makedev(1, 3))
        found["character device"] = tmp_path / "null"
    except OSError:  # not root, or a container without CAP_MKNOD
        pass
    return found


def is_special(path, kind):
    mode = os.stat(path).st_mode
    return stat.S_ISFIFO(mode) if kind == "FIFO" else stat.S_ISCHR(mode)


def test_an_output_or_checkpoint_that_is_a_fifo_or_device_is_refused(tmp_path):
    """Was: 'wrote /dev/null', exit 0, and the device replaced by a regular file."""
    for kind, path in special_files(tmp_path).items():
        for option in ("--out", "--checkpoint"):
            args = (["--out", str(path)] if option == "--out" else
                    ["--out", str(tmp_path / "run.h5"), "--checkpoint", str(path)])
            what = "output" if option == "--out" else "checkpoint"
            line = one_line_error(cli(*SHORT, *args), f"{path}: the {what} path is a",
                                  kind, "not a regular file")
            assert is_special(path, kind), (kind, option, line)
        assert not (tmp_path / "run.h5").exists()
    assert not list(tmp_path.glob("*.part")) and not list(tmp_path.glob("*.lock"))


def test_write_run_never_replaces_a_fifo(tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(OutputError, match="FIFO"):
        edmd.sim.runfile.write_run(fifo, edmd.simulate(RunSpec(collisions=2000)))
    assert stat.S_ISFIFO(os.stat(fifo).st_mode) and sorted(os.listdir(tmp_path)) == ["fifo"]


def test_dev_null_as_output_is_refused_and_stays_a_device(tmp_path):
    # The check itself writes nothing: made first, and the command runs only if it refuses.
    with pytest.raises(OutputError, match="character device"):
        with claimed("/dev/null", None):
            pass
    if not (os.access("/dev/null", os.W_OK) and stat.S_ISCHR(os.stat("/dev/null").st_mode)):
        pytest.skip("no writable /dev/null device here")
    one_line_error(cli(*SHORT, "--out", "/dev/null"), "/dev/null: the output path is a "
                   "character device, not a regular file")
    one_line_error(cli(*SHORT, "--out", str(tmp_path / "run.h5"), "--checkpoint",
                       "/dev/null"), "/dev/null: the checkpoint path is a character device")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    assert not os.path.exists("/dev/null.part") and not os.path.exists("/dev/null.lock")


def test_claiming_a_locked_output_leaves_its_part_file_alone(tmp_path):
    """The writability probe runs under the lock: a second run on the same output does not
    delete the temporary file the first one is writing."""
    out = tmp_path / "run.h5"
    with claimed(out, None):
        (tmp_path / "run.h5.part").write_bytes(b"being written")
        with pytest.raises(OutputError, match="in use by another run"):
            with claimed(out, None):
                pass
        assert (tmp_path / "run.h5.part").read_bytes() == b"being written"


def test_info_into_a_closed_pipe_is_quiet(tmp_path):
    out = tmp_path / "run.h5"
    assert cli(*SHORT, "--out", str(out)).returncode == 0
    read, write = os.pipe()
    os.close(read)  # `edmd info run.h5 | head` after head has exited
    result = subprocess.run([*EDMD, "info", str(out)], stdout=write, stderr=subprocess.PIPE,
                            text=True)
    os.close(write)
    assert result.stderr == "" and result.returncode == 141
