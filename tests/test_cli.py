"""The console command: help, one-line errors, resumable runs."""

import os
import signal
import stat
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

EDMD = [sys.executable, "-m", "edmd.cli"]


def run_cli(*args, **kwargs):
    return subprocess.run([*EDMD, *args], capture_output=True, text=True, **kwargs)


def datasets(path):
    out = {}
    with h5py.File(path) as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                     if isinstance(obj, h5py.Dataset) else None)
    return out


def test_help_documents_every_option_with_default():
    text = run_cli("simulate", "--help").stdout
    for option in ("--geometry", "--phi", "--e", "--r", "--lx", "--ly", "--boundary",
                   "--count-walls", "--seed", "--collisions", "--snapshot-every", "--out"):
        assert option in text
    assert "(default: 1.1)" in text and "(default: tight)" in text


@pytest.mark.parametrize("args, words", [
    (["--phi", "0.9"], ["--phi", "0.9", "> 1"]),
    (["--e", "1.5"], ["--tangential-restitution", "1.5", "[0, 1]"]),
    (["--r", "0"], ["--normal-restitution", "(0, 1]"]),
    (["--collisions", "0"], ["--collisions", "positive integer"]),
    (["--geometry", "square"], ["--geometry", "tight or literal or random"]),
    (["--boundary", "open"], ["--boundary", "walls or periodic"]),
    (["--phi", "x"], ["--phi", "invalid float"]),
    (["--trace-every", "10"], ["--trace-disks", "non-empty"]),
    (["--trace-every", "10", "--trace-disks", "999"], ["--trace-disks", "[0, 255]"]),
    (["--snapshot-every", "5", "--snapshot-start", "100", "--collisions", "50"],
     ["--snapshot-start", "smaller than collisions"]),
])
def test_bad_value_is_one_line_naming_the_option(tmp_path, args, words):
    out = tmp_path / "x.h5"
    result = run_cli("simulate", *args, "--out", str(out))
    assert result.returncode != 0
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    for word in words:
        assert word in lines[0]
    assert "Traceback" not in result.stderr
    assert not out.exists()


def test_info_summarises_a_run(tmp_path):
    out = tmp_path / "run.h5"
    assert run_cli("simulate", "--collisions", "2000", "--out", str(out), "--quiet").returncode == 0
    text = run_cli("info", str(out)).stdout
    assert "geometry tight" in text and "eps =" in text and "collisions/s" in text
    bad = tmp_path / "bad.h5"
    bad.write_bytes(out.read_bytes()[:1000])  # truncated
    result = run_cli("info", str(bad))
    assert result.returncode == 1 and "truncated or corrupt" in result.stderr
    assert "Traceback" not in result.stderr


def test_kill_and_resume_is_bit_identical(tmp_path):
    """kill -9 mid-run, rerun the same command: it resumes from the checkpoint and the
    datasets equal those of an uninterrupted run."""
    args = ["simulate", "--collisions", "6000000", "--log-energy-stride", "100",
            "--snapshot-every", "500000", "--segment-collisions", "20000", "--quiet"]
    reference = tmp_path / "reference.h5"
    assert run_cli(*args, "--out", str(reference)).returncode == 0

    out = tmp_path / "run.h5"
    checkpoint = f"{out}.checkpoint"
    proc = subprocess.Popen([*EDMD, *args, "--out", str(out), "--checkpoint-every", "0.05"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    while not os.path.exists(checkpoint) and time.time() < deadline:
        time.sleep(0.02)
    time.sleep(0.3)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert os.path.exists(checkpoint), "no checkpoint was written before the kill"
    assert not out.exists(), "the run finished before it could be killed; lengthen it"
    resumed = run_cli(*args[:-1], "--out", str(out))
    assert resumed.returncode == 0
    assert "resumed from" in resumed.stderr
    assert not os.path.exists(checkpoint)
    a, b = datasets(reference), datasets(out)
    assert a.keys() == b.keys()
    for name in a:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


def test_info_refuses_a_fifo_or_a_device_without_blocking(tmp_path):
    """Was: `edmd info fifo` waited forever for a writer."""
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    for path, kind in ((fifo, "a FIFO (named pipe)"), ("/dev/null", "a character device")):
        if not os.path.exists(path):
            continue
        result = run_cli("info", str(path), timeout=60)
        assert result.returncode == 1 and result.stdout == ""
        assert result.stderr == f"edmd info: error: {path}: is {kind}, not a run file\n"
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


def big_run_file(tmp_path):
    """A run file whose description needs petabytes of memory (10^12 collisions, a snapshot
    at each): more than any machine, as a run of a larger machine is more than this one's.
    The file itself is small (write_run does not check the description)."""
    from edmd import simulate
    from edmd.sim.runfile import write_run
    from edmd.sim.spec import RunSpec

    run = simulate(RunSpec(collisions=2000))
    run.spec = RunSpec(collisions=10**12, snapshot_every=1, log_energy_stride=0)
    with pytest.raises(ValueError, match="GB of memory"):
        run.spec.validate()
    path = tmp_path / "big.h5"
    write_run(path, run)
    return path


def test_a_run_too_big_for_this_machine_is_read_not_called_damaged(tmp_path):
    """Was: '<file>: damaged or not an edmd run file (this run needs about ... GB of
    memory ...); delete it'. Reading applies no memory bound to the run's description."""
    from edmd.sim.runfile import read_run

    path = big_run_file(tmp_path)
    assert read_run(path).spec.collisions == 10**12
    result = run_cli("info", str(path))
    assert result.returncode == 0, result.stderr
    assert "steps 1000000000000" in result.stdout and result.stderr == ""


def test_a_file_too_large_to_load_is_refused_as_too_large_with_its_size(tmp_path,
                                                                        monkeypatch, capsys):
    import edmd.sim.runfile as io
    from edmd import cli

    path = big_run_file(tmp_path)
    monkeypatch.setattr(io, "memory_limit", lambda: 10_000)  # a machine of 10 kB
    with pytest.raises(io.RunFileTooLarge) as err:
        io.read_run(path)
    message = str(err.value)
    assert message.startswith(f"{path}: too large to load on this machine: its datasets take ")
    assert " kB in memory (" in message and "more than the 9.77 kB of memory here" in message
    assert "damaged" not in message and "delete" not in message
    with pytest.raises(io.RunFileTooLarge):
        io.read_datasets(path, ["initial/positions", "final/positions", "energy/log_E"])
    assert io.read_datasets(path, ["initial/positions"])["initial/positions"].shape == (256, 2)
    # `edmd info` loads no arrays: it summarises the file all the same.
    assert cli.main(["info", str(path)]) == 0
    out = capsys.readouterr()
    assert out.err == "" and "steps 1000000000000" in out.out and "counters {" in out.out
