"""The console command: help, one-line errors, resumable runs."""

import os
import signal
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
