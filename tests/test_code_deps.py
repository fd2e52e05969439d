"""Code is an input: each rule depends on exactly the package files its script imports.

The import graph is read with ast (edmd.pipeline.code_inputs); the Snakemake test builds a copy of the
repository whose every output exists and is up to date (empty files, old sources), then
edits one module at a time and asks `snakemake -n` what would rerun. The same up-to-date
copy shows that deleted intermediate results are never taken for up to date.
"""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from edmd.pipeline.code_inputs import ImportCache, package_files_of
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
            "workflow/scripts/run_guard.py", "src/edmd/pipeline/files.py"} <= claims
    # edmd/__init__ imports the engine lazily, inside edmd.simulate: not the claims' code.
    assert "src/edmd/sim/kernels.py" not in claims and "src/edmd/sim/runner.py" not in claims
    pdf = names("velocity_pdf.py")
    assert "src/edmd/analysis/pdf.py" in pdf and "src/edmd/analysis/spectra.py" not in pdf
    figures = names("figures.py")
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


def test_the_import_cache_gives_what_parsing_gives_and_follows_edits(tmp_path):
    package = small_package(tmp_path, **{"extra.py": ""})
    script = tmp_path / "s.py"
    script.write_text("from edmd import run\n")
    cache_file = tmp_path / "cache/imports.json"

    def found(cache=None):
        return {str(p.relative_to(tmp_path))
                for p in package_files_of(script, package_dir=package, cache=cache)}

    expected = found()
    assert expected == {"edmd/__init__.py", "edmd/engine.py", "edmd/util.py"}
    cache = ImportCache(cache_file)
    assert found(cache) == expected
    cache.save()
    # A second run reads every file's imports from the cache, and gives the same files.
    reread = ImportCache(cache_file)
    assert set(reread.entries) == {str(script)} | {
        str(package / f) for f in ("__init__.py", "engine.py", "util.py")}
    assert found(reread) == expected and not reread.changed
    # An edited module is parsed again: its new import is found.
    engine = package / "engine.py"
    engine.write_text("from . import util\nfrom . import extra\n")
    os.utime(engine, ns=(OLD * 10**9, OLD * 10**9))
    assert found(reread) == expected | {"edmd/extra.py"} and reread.changed
    # A damaged cache, or one written by another version of the parser, is not used.
    cache_file.write_text('{"parser": "')
    assert ImportCache(cache_file).entries == {}
    data = json.loads(json.dumps(dict(parser="another", files=reread.entries)))
    cache_file.write_text(json.dumps(data))
    assert ImportCache(cache_file).entries == {}
    # An entry that lies about a file's imports is believed only for that file's stamp.
    reread.save()
    data = json.loads(cache_file.read_text())
    data["files"][str(engine)]["names"] = []
    cache_file.write_text(json.dumps(data))
    engine.write_text("from . import util\nfrom . import extra\n\n")  # new size
    assert found(ImportCache(cache_file)) == expected | {"edmd/extra.py"}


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
    for path, _, rule, *_ in rows:
        target = work / path
        batch = re.search(r"/seeds(\d+)-(\d+)$", path)
        if rule.startswith("simulate") and batch:  # a batch folder (not the job's usage TSV)
            first, last = map(int, batch.groups())
            target.mkdir(parents=True, exist_ok=True)
            for name in [f"seed{s}.h5" for s in range(first, last + 1)] + [
                    ".snakemake_timestamp"]:
                (target / name).touch()
                os.utime(target / name, (NEW, NEW))
        else:
            target.parent.mkdir(parents=True, exist_ok=True)
            target.touch()
        os.utime(target, (NEW, NEW))
    shutil.rmtree(work / ".snakemake", ignore_errors=True)
    assert planned(snakemake(work)) == {}
    return work


def edited(work, module):
    path = work / module
    os.utime(path, (NEW + 100, NEW + 100))
    try:
        return planned(snakemake(work))
    finally:
        os.utime(path, (OLD, OLD))


def test_editing_the_claims_module_reruns_the_claims(up_to_date):
    """Was: 'Nothing to be done', a stale claims.csv."""
    assert edited(up_to_date, "src/edmd/pipeline/claims.py") == {"claims": 1, "all": 1}


def test_editing_an_analysis_module_reruns_its_stage_and_what_follows(up_to_date):
    jobs = edited(up_to_date, "src/edmd/analysis/pdf.py")
    assert jobs.get("velocity_pdf") == 1 and jobs.get("claims") == 1
    assert simulations(jobs) == 0 and "dissipation" not in jobs


def simulations(jobs):
    """Simulate jobs planned: rule simulate, or simulate_<k> (config batches_per_job)."""
    return sum(n for rule, n in jobs.items() if re.fullmatch(r"simulate(_\d+)?", rule))


def test_editing_the_engine_reruns_every_simulation(up_to_date):
    jobs = edited(up_to_date, "src/edmd/sim/kernels.py")
    every = simulations(planned(snakemake(up_to_date, "--forceall")))
    assert every >= 1 and simulations(jobs) == every and jobs.get("claims") == 1


def test_a_seed_file_deleted_from_its_batch_stops_the_run_naming_it(up_to_date):
    """Was: 'Nothing to be done' (the batch folder is a directory() output)."""
    victim = up_to_date / "results/runs/elastic_tight/seeds1-4/seed3.h5"
    victim.unlink()
    try:
        result = snakemake(up_to_date)
        assert result.returncode != 0
        line = result.stderr.strip().splitlines()[-1]
        assert "results/runs/elastic_tight/seeds1-4 lacks seed3.h5" in line
        assert "--forcerun results/runs/elastic_tight/seeds1-4" in line
        # The remedy it names works: that batch and what depends on it rerun.
        jobs = planned(snakemake(up_to_date, "--forcerun", "results/runs/elastic_tight/seeds1-4"))
        assert simulations(jobs) == 1 and jobs.get("claims") == 1
    finally:
        victim.touch()
        os.utime(victim, (NEW, NEW))


def test_a_deleted_intermediate_stops_the_run_with_the_remedy(up_to_date):
    victim = up_to_date / "results/analysis/paper_tight/energy.npz"
    victim.unlink()
    try:
        result = snakemake(up_to_date)
        assert result.returncode != 0
        assert "results/analysis/paper_tight/energy.npz is missing" in result.stderr
        jobs = planned(snakemake(up_to_date, "--forcerun",
                                 "results/analysis/paper_tight/energy.npz"))
        assert jobs.get("dissipation") == 1 and simulations(jobs) == 0
    finally:
        victim.touch()
        os.utime(victim, (NEW, NEW))


def test_another_seeds_per_job_is_not_taken_for_a_hole(up_to_date):
    """Batch folders of another batching stand beside the configured ones: the analyses'
    params (their run files) changed, which Snakemake reruns by itself; no refusal."""
    result = snakemake(up_to_date, "--config", "seeds_per_job=2")
    assert result.returncode == 0, result.stderr[-2000:]
    assert "Missing result" not in result.stderr
