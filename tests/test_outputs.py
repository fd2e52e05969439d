"""Outputs and checkpoints: checked and claimed before the first collision, never lost.

Each case is one a hostile user tried: the checkpoint equal to the output, an output that
is a directory or cannot be created, two runs on one output, a checkpoint of another run
or a damaged one, a kill during a checkpoint write, Ctrl-C, a full disk, a closed pipe.
"""

import errno
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import edmd
from edmd.sim.runfile import CheckpointError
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


def test_a_checkpoint_of_another_run_is_refused_and_left_in_place(tmp_path):
    """Was: silently ignored, then deleted."""
    from edmd.sim import geometry
    from edmd.sim.engine import Simulation

    other = RunSpec(collisions=200000, seed=2, segment_collisions=1000)
    sim = Simulation(other, *geometry.initial_state(other))
    sim.start()
    sim.run_to(2000, stop_at_boundary=True)
    checkpoint = tmp_path / "c.checkpoint"
    sim.save_checkpoint(checkpoint)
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
    import edmd.sim.runfile as io
    from edmd import cli

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(io, "write_dataset", full)
    out = tmp_path / "run.h5"
    assert cli.main([*SHORT, "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "No space left on device" in err
    assert not list(tmp_path.iterdir())  # no result, no .part, no lock


def test_info_into_a_closed_pipe_is_quiet(tmp_path):
    out = tmp_path / "run.h5"
    assert cli(*SHORT, "--out", str(out)).returncode == 0
    read, write = os.pipe()
    os.close(read)  # `edmd info run.h5 | head` after head has exited
    result = subprocess.run([*EDMD, "info", str(out)], stdout=write, stderr=subprocess.PIPE,
                            text=True)
    os.close(write)
    assert result.stderr == "" and result.returncode == 141
