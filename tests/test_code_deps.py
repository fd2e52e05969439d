"""Code is an input: each rule depends on exactly the package files its script imports.

The import graph is read with ast (edmd.pipeline.code_inputs); the Snakemake tests build a
copy of the repository whose every output exists and is up to date (empty files, old
sources), then edit one module at a time and ask `snakemake -n` what would rerun. The same
up-to-date copy shows that Snakemake itself regenerates a deleted run file that a job needs.
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from edmd.pipeline.code_inputs import package_files_of
from worktree import copy_working_tree

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = ROOT / "workflow/scripts"
OLD, NEW = 1_600_000_000, 1_700_000_000


def names(script):
    return {str(p.relative_to(ROOT)) for p in package_files_of(SCRIPTS / script)}


def test_the_import_graph_of_scripts():
    simulate = names("simulate.py")
    assert {"src/edmd/sim/kernels.py", "src/edmd/sim/engine.py", "src/edmd/sim/runner.py",
            "src/edmd/sim/runfile.py", "src/edmd/__init__.py"} <= simulate
    assert not any("analysis" in f or "plots" in f for f in simulate)
    claims = names("claims.py")
    assert {"src/edmd/pipeline/claims.py", "workflow/scripts/script_common.py",
            "src/edmd/pipeline/files.py"} <= claims
    # edmd/__init__ imports the engine lazily, inside edmd.simulate: not the claims' code.
    assert "src/edmd/sim/kernels.py" not in claims and "src/edmd/sim/runner.py" not in claims
    stage = names("stage.py")
    assert {"src/edmd/pipeline/stages.py", "src/edmd/analysis/pdf.py",
            "src/edmd/analysis/spectra.py"} <= stage
    assert "src/edmd/sim/kernels.py" not in stage and "src/edmd/plots/pdf.py" not in stage
    figures = names("figure.py")
    assert "src/edmd/plots/edmd.mplstyle" in figures  # data files of imported packages
    assert "src/edmd/analysis/billiard.py" in figures and "src/edmd/sim/geometry.py" in figures


def small_package(root, **extra):
    """A package edmd under root: a lazy import in __init__, engine -> util, and `extra`
    files (name with "/" for subpackages: text)."""
    package = root / "edmd"
    files = {"__init__.py": "def run():\n    from .engine import go\n",
             "engine.py": "from . import util\n", "util.py": "", **extra}
    for name, text in files.items():
        (package / name).parent.mkdir(parents=True, exist_ok=True)
        (package / name).write_text(text)
    return package


def test_relative_and_lazy_imports(tmp_path):
    package = small_package(tmp_path, **{"sub/__init__.py": "from ..util import x\n",
                                         "sub/leaf.py": "def f():\n    from edmd import engine\n"})
    script = tmp_path / "s.py"
    script.write_text("from edmd.sub import leaf\n")
    found = {str(p.relative_to(tmp_path)) for p in package_files_of(script, package_dir=package)}
    assert found == {"edmd/__init__.py", "edmd/sub/__init__.py", "edmd/sub/leaf.py",
                     "edmd/util.py", "edmd/engine.py"}
    script.write_text("import edmd\n")
    assert {str(p.relative_to(tmp_path)) for p in package_files_of(
        script, package_dir=package)} == {"edmd/__init__.py"}
    script.write_text("from edmd import run\n")  # the lazy import comes with the function
    assert "edmd/engine.py" in {str(p.relative_to(tmp_path)) for p in package_files_of(
        script, package_dir=package)}


def snakemake(work, *args):
    return subprocess.run([sys.executable, "-m", "snakemake", "-n", "--configfile",
                           "config/ci.yaml", *args], cwd=work, capture_output=True,
                          text=True, timeout=300)


def planned(result):
    """{rule: count} of the jobs a dry run lists."""
    assert result.returncode == 0, result.stderr[-2000:] + result.stdout[-2000:]
    if "Nothing to be done" in result.stdout + result.stderr:
        return {}
    table = result.stdout.split("Job stats:")[1].split("total")[0]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)}


@pytest.fixture(scope="module")
def up_to_date(tmp_path_factory):
    """A copy of the working tree in which every output of the CI config exists, newer
    than every source, with no Snakemake metadata (so only mtimes decide)."""
    work = copy_working_tree(tmp_path_factory.mktemp("uptodate"), mtime=OLD)
    summary = subprocess.run([sys.executable, "-m", "snakemake", "--summary", "--configfile",
                              "config/ci.yaml"], cwd=work, capture_output=True, text=True,
                             timeout=300)
    rows = [line.split("\t") for line in summary.stdout.splitlines()[1:] if line.strip()]
    assert rows, summary.stderr
    for path, *_ in rows:
        target = work / path
        target.parent.mkdir(parents=True, exist_ok=True)
        target.touch()
        os.utime(target, (NEW, NEW))
    shutil.rmtree(work / ".snakemake", ignore_errors=True)
    assert planned(snakemake(work)) == {}
    return work


@pytest.fixture(scope="module")
def every_job(up_to_date):
    """{rule: count} of the whole DAG."""
    return planned(snakemake(up_to_date, "--forceall"))


def edited(work, module):
    path = work / module
    os.utime(path, (NEW + 100, NEW + 100))
    try:
        return planned(snakemake(work))
    finally:
        os.utime(path, (OLD, OLD))


def test_editing_the_claims_module_reruns_the_claims(up_to_date):
    """Was: 'Nothing to be done', a stale claims.csv."""
    # The claims and the report's story, which states their verdicts.
    assert edited(up_to_date, "src/edmd/pipeline/claims.py") == {"claims": 1, "story": 1,
                                                                  "all": 1}


def test_editing_an_analysis_module_reruns_its_stages_and_what_follows(up_to_date, every_job):
    jobs = edited(up_to_date, "src/edmd/analysis/pdf.py")
    # pdf.py is imported by the stage functions: every stage job, no simulation.
    assert jobs.get("velocity_pdf") == every_job["velocity_pdf"] and jobs.get("claims") == 1
    assert "simulate" not in jobs


def test_editing_the_engine_reruns_every_simulation(up_to_date, every_job):
    jobs = edited(up_to_date, "src/edmd/sim/kernels.py")
    assert every_job["simulate"] >= 1 and jobs.get("simulate") == every_job["simulate"]
    assert jobs.get("claims") == 1


def test_a_deleted_run_file_is_simulated_again_by_snakemake_when_a_job_reads_it(up_to_date):
    """Each seed's run file is an output of its own: a job that reads it and reruns
    (here forced) first regenerates it; nothing else is simulated."""
    victim = up_to_date / "results/runs/elastic_tight/seed3.h5"
    victim.unlink()
    try:
        result = snakemake(up_to_date, "--forcerun", "dissipation")
        jobs = planned(result)
        assert jobs.get("simulate") == 1 and jobs.get("claims") == 1
        assert "output: results/runs/elastic_tight/seed3.h5" in result.stdout
    finally:
        victim.touch()
        os.utime(victim, (NEW, NEW))
