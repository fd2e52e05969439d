"""The usage TSV a job writes of itself (workflow/scripts/job_usage.py): its wall time from
the process's start, its CPU time with that of its forked workers, and a digest that
edmd.pipeline.files.read_table checks."""

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from edmd.pipeline.files import DamagedFileError
from edmd.pipeline.files import read_table

SCRIPTS = Path(__file__).resolve().parents[1] / "workflow" / "scripts"

JOB = textwrap.dedent("""
    import multiprocessing, sys, time, types
    sys.path.insert(0, {scripts!r})
    from job_usage import record_usage

    def burn(seconds):
        end = time.process_time() + seconds
        while time.process_time() < end:
            pass

    if __name__ == "__main__":
        record_usage(types.SimpleNamespace(output=types.SimpleNamespace(usage={path!r})))
        time.sleep(0.3)  # wall time without CPU
        burn(0.3)
        ctx = multiprocessing.get_context("fork")
        worker = ctx.Process(target=burn, args=(0.4,))
        worker.start()
        worker.join()
""")


def test_a_job_records_its_wall_time_and_the_cpu_time_of_its_workers(tmp_path):
    path = tmp_path / "bench" / "rule" / "all.tsv"
    subprocess.run([sys.executable, "-c", JOB.format(scripts=str(SCRIPTS), path=str(path))],
                   check=True, timeout=60)
    (row,) = read_table(path, delimiter="\t")
    assert set(row) == {"s", "cpu_time", "max_rss"}
    # 0.3 s asleep + 0.3 s own CPU + 0.4 s in the worker, one after another.
    assert row["s"] >= 1.0
    assert 0.7 <= row["cpu_time"] < row["s"]
    assert row["max_rss"] > 1.0  # MB: a Python process and its worker


def test_a_damaged_usage_record_is_refused(tmp_path):
    path = tmp_path / "all.tsv"
    subprocess.run([sys.executable, "-c", JOB.format(scripts=str(SCRIPTS), path=str(path))],
                   check=True, timeout=60)
    data = path.read_bytes()
    path.write_bytes(data.replace(b"\t", b"\t9", 1))
    with pytest.raises(DamagedFileError, match="all.tsv"):
        read_table(path, delimiter="\t")
