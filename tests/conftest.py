import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from worktree import copy_working_tree

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def run_snakemake(work, *args, configs=("config/ci.yaml",), timeout=1200):
    """`snakemake <args> --configfile <configs>` in `work`, on its own package copy."""
    env = {**os.environ, "PYTHONPATH": str(Path(work) / "src")}
    return subprocess.run([sys.executable, "-m", "snakemake", *args, "--configfile",
                           *map(str, configs)], cwd=work, env=env, capture_output=True,
                          text=True, timeout=timeout)


@pytest.fixture(scope="session")
def ci_results(tmp_path_factory):
    """The reduced pipeline (config/ci.yaml: every figure, the claims, the manuscript's
    numbers and the movies) run once, in a copy of the working tree, for the end-to-end tests
    (marker `pipeline`). Tests that change it take a copy (`ci_copy`)."""
    work = copy_working_tree(tmp_path_factory.mktemp("ci"))
    result = run_snakemake(work, "all", "movies", "results/paper/numbers.tex", "--cores", "2")
    assert result.returncode == 0, result.stderr[-3000:]
    return work


@pytest.fixture
def ci_copy(ci_results, tmp_path):
    """A copy of the finished reduced pipeline (results, Snakemake's records, sources), with
    modification times kept, so Snakemake sees it as up to date."""
    work = tmp_path / "work"
    shutil.copytree(ci_results, work, symlinks=True)
    return work
