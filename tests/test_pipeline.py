"""The reduced pipeline end to end (config/ci.yaml, run once: the `ci_results` fixture of
conftest.py): what it makes, what an edit reruns, and how a damaged or deleted input is
handled. Marker `pipeline`: CI runs these in a step of their own (README, "Tests")."""

import hashlib
import re
from pathlib import Path

import pytest
import yaml

from conftest import run_snakemake
from edmd.pipeline.scenes import expand_scenes

pytestmark = pytest.mark.pipeline
ROOT = Path(__file__).resolve().parents[1]


def fingerprint(folder):
    """{path: (size, mtime_ns, sha1)} of every file under `folder`."""
    out = {}
    for path in sorted(Path(folder).rglob("*")):
        if path.is_file():
            st = path.stat()
            out[str(path.relative_to(folder))] = (st.st_size, st.st_mtime_ns,
                                                  hashlib.sha1(path.read_bytes()).hexdigest())
    return out


def planned_scenes(dry_run_text):
    """{rule: set of scenes} of the jobs a dry run lists (jobs without a scene: {None})."""
    jobs = {}
    for block in re.split(r"\n(?=\S*rule \w+:)", dry_run_text):
        rule = re.search(r"rule (\w+):", block)
        if rule:
            scene = re.search(r"wildcards: .*?scene=(\w+)", block)
            jobs.setdefault(rule.group(1), set()).add(scene.group(1) if scene else None)
    return jobs


def test_the_reduced_pipeline_makes_every_figure_and_the_claims(ci_results):
    results = ci_results / "results"
    for name in ("fig1_box", "fig2_energy", "fig4_spectrum", "figS2_rotation"):
        assert (results / f"figures/{name}.png").stat().st_size > 10_000
    claims = (results / "tables/claims.md").read_text()
    assert claims.count("**reproduced**") >= 10
    logs = list((results / "logs/simulate").rglob("*.log"))
    assert logs and all("collisions at" in p.read_text() for p in logs)
    # Every job recorded itself (Snakemake's benchmark: directive).
    assert len(list((results / "benchmarks/jobs/simulate").rglob("*.tsv"))) == len(logs)


def test_editing_one_scene_plans_only_the_scenes_made_from_it(ci_results, tmp_path):
    """Was: every scene's analysis reran. The scenes that change are computed from the
    config (pipeline.scenes), independently of the workflow."""
    config = yaml.safe_load((ROOT / "config/ci.yaml").read_text())
    edit = tmp_path / "edit.yaml"
    edit.write_text("scenes:\n  paper_tight: {tangential_restitution: 0.8}\n")
    before = expand_scenes(config["scenes"], config["readings"], config.get("scene_defaults"))
    config["scenes"]["paper_tight"]["tangential_restitution"] = 0.8
    after = expand_scenes(config["scenes"], config["readings"], config.get("scene_defaults"))
    changed = {name for name in after if after[name] != before[name]}
    assert {"paper_tight", "stationary_tight", "rough_tight"} <= changed
    assert not {"elastic_tight", "paper_literal"} & changed

    result = run_snakemake(ci_results, "-n", configs=("config/ci.yaml", edit))
    assert result.returncode == 0, result.stderr[-2000:]
    jobs = planned_scenes(result.stdout)
    assert jobs["simulate"] == changed and jobs["dissipation"] == changed
    for stage in ("velocity_pdf", "displacement_field", "single_disk_spectrum"):
        assert jobs[stage] <= changed
    assert "fig1_box" not in jobs and "fig7_billiard" not in jobs
    assert {"fig2_energy", "fig5_pdf", "claims"} <= set(jobs)


def test_a_deleted_run_file_is_regenerated_and_the_claims_are_identical(ci_copy):
    claims = (ci_copy / "results/tables/claims.csv").read_bytes()
    victim = ci_copy / "results/runs/paper_tight/seed3.h5"
    victim.unlink()
    result = run_snakemake(ci_copy, "--cores", "2", "--forcerun",
                           "results/analysis/paper_tight/energy.npz")
    assert result.returncode == 0, result.stderr[-3000:]
    assert victim.exists()
    assert (ci_copy / "results/tables/claims.csv").read_bytes() == claims


def test_a_damaged_run_file_is_refused_in_one_line_and_kept(ci_copy):
    claims = (ci_copy / "results/tables/claims.csv").read_bytes()
    victim = ci_copy / "results/runs/paper_tight/seed2.h5"
    victim.write_bytes(victim.read_bytes()[:2000])  # truncated
    result = run_snakemake(ci_copy, "--cores", "1", "--forcerun",
                           "results/analysis/paper_tight/energy.npz")
    assert result.returncode != 0
    lines = [line for line in result.stderr.splitlines() if line.startswith("edmd: ")]
    assert lines and "results/runs/paper_tight/seed2.h5: " in lines[0], result.stderr[-3000:]
    assert "truncated or corrupt" in lines[0] and "delete it and run snakemake again" in lines[0]
    assert victim.exists(), "nothing is deleted that the user did not ask to delete"
    # The remedy it names works.
    victim.unlink()
    result = run_snakemake(ci_copy, "--cores", "2", "--forcerun",
                           "results/analysis/paper_tight/energy.npz")
    assert result.returncode == 0, result.stderr[-3000:]
    assert (ci_copy / "results/tables/claims.csv").read_bytes() == claims


def test_a_damaged_analysis_array_is_refused_in_one_line(ci_copy):
    """Plausible bytes over the middle of an intermediate array (was: used, claims changed
    with exit code 0)."""
    victim = ci_copy / "results/analysis/paper_tight/energy.npz"
    data = bytearray(victim.read_bytes())
    data[len(data) // 2:len(data) // 2 + 512] = bytes(range(256)) * 2
    victim.write_bytes(bytes(data))
    result = run_snakemake(ci_copy, "--cores", "1", "--forcerun",
                           "results/analysis/paper_tight/spectrum.npz")
    assert result.returncode != 0
    lines = [line for line in result.stderr.splitlines() if line.startswith("edmd: ")]
    assert lines and "results/analysis/paper_tight/energy.npz: damaged" in lines[0], (
        result.stderr[-3000:])
    assert "delete it and run snakemake again" in lines[0] and victim.exists()


def test_a_failing_late_rule_leaves_earlier_results_intact(ci_copy):
    before = fingerprint(ci_copy / "results")
    script = ci_copy / "workflow/scripts/claims.py"
    original = script.read_text()
    # The claims step (the last rule) breaks; the code trigger reruns only it.
    script.write_text("raise RuntimeError('claims broken on purpose')\n" + original)
    result = run_snakemake(ci_copy, "--cores", "2")
    assert result.returncode != 0 and "claims" in result.stderr
    after = fingerprint(ci_copy / "results")
    claims = {"tables/claims.csv", "tables/claims.md"}
    for path, print_ in before.items():
        if path in claims or path.startswith(("logs/", "benchmarks/jobs/claims")):
            continue
        assert after.get(path) == print_, f"{path} was changed or deleted"
    assert not claims & set(after), "the failing job's outputs should be removed"
    script.write_text(original)
    result = run_snakemake(ci_copy, "--cores", "2")
    assert result.returncode == 0, result.stderr[-3000:]
    assert fingerprint(ci_copy / "results")["tables/claims.csv"][2] == before[
        "tables/claims.csv"][2]


def test_a_valid_file_of_another_scene_is_refused_naming_it(ci_copy):
    """Was: used silently (tight eps moved; Fig. 5's tight panel showed the literal PDF)."""
    runs = ci_copy / "results/runs"
    (runs / "paper_tight/seed1.h5").write_bytes((runs / "paper_literal/seed1.h5").read_bytes())
    result = run_snakemake(ci_copy, "--cores", "1", "--forcerun",
                           "results/analysis/paper_tight/energy.npz")
    assert result.returncode != 0
    assert ("edmd: results/runs/paper_tight/seed1.h5: not a run of scene paper_tight "
            "(geometry 'literal' in it, 'tight' asked") in result.stderr, result.stderr[-3000:]


def test_an_analysis_array_of_another_scene_is_refused_naming_it(ci_copy):
    analysis = ci_copy / "results/analysis"
    (analysis / "paper_tight/pdf.npz").write_bytes(
        (analysis / "paper_literal/pdf.npz").read_bytes())
    result = run_snakemake(ci_copy, "--cores", "1", "results/figures/fig5_pdf.png")
    assert result.returncode != 0
    assert ("edmd: results/analysis/paper_tight/pdf.npz: holds scene paper_literal, not "
            "paper_tight") in result.stderr, result.stderr[-3000:]
