"""The workflow: its DAG reaches every figure and the claims table, and its verdict rules."""

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ["fig1_box", "fig2_energy", "fig3_scaled_energy", "fig4_spectrum", "fig5_pdf",
           "fig6_displacement", "fig7_billiard", "figS1_lorentzian", "figS2_rotation"]


def snakemake(*args):
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def dry_run():
    result = snakemake("-n", "--forceall", "--configfile", "config/ci.yaml")
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stdout


def test_dry_run_of_the_ci_config_succeeds(dry_run):
    assert "This was a dry-run" in dry_run


def test_every_figure_and_the_claims_table_are_reachable_from_rule_all(dry_run):
    outputs = set()
    for line in dry_run.splitlines():
        if line.strip().startswith("output:"):
            outputs.update(p.strip() for p in line.split(":", 1)[1].split(","))
    for name in FIGURES:
        for ext in ("pdf", "png"):
            assert f"results/figures/{name}.{ext}" in outputs
    assert {"results/tables/claims.csv", "results/tables/claims.md"} <= outputs


def test_seeds_per_job_fans_simulations_out(tmp_path):
    # seeds_per_job: 1 and batches_per_job: 1 give one simulate job per seed (the cluster
    # layout).
    config = yaml.safe_load((ROOT / "config/ci.yaml").read_text())
    config["seeds_per_job"] = 1
    config["batches_per_job"] = 1
    path = tmp_path / "fanout.yaml"
    path.write_text(yaml.safe_dump(config))
    result = snakemake("-n", "--forceall", "--configfile", str(path))
    assert result.returncode == 0, result.stderr
    jobs = re.search(r"^simulate\s+(\d+)$", result.stdout, re.M)
    seeds = sum(scene["seeds"] for scene in checked("ci")["scenes"].values())
    assert jobs and int(jobs.group(1)) == seeds


def test_batches_per_job_runs_several_batches_in_one_job(tmp_path):
    # The local layout: every scene's batches (4 seeds each in config/ci.yaml) in jobs of
    # batches_per_job batches, across scenes.
    config = yaml.safe_load((ROOT / "config/ci.yaml").read_text())
    config["batches_per_job"] = 5
    path = tmp_path / "bundled.yaml"
    path.write_text(yaml.safe_dump(config))
    result = snakemake("-n", "--forceall", "--configfile", str(path))
    assert result.returncode == 0, result.stderr
    jobs = dict(re.findall(r"^(simulate_\d+)\s+(\d+)$", result.stdout, re.M))
    batches = len(checked("ci")["scenes"])  # one batch per scene: seeds = seeds_per_job
    assert len(jobs) == -(-batches // 5) and set(jobs.values()) == {"1"}


def _figure_jobs(dry_run_text):
    """{figure job: (its figures, its inputs)} from a dry run's job listing."""
    jobs, rule = {}, None
    for line in dry_run_text.splitlines():
        m = re.match(r"^(?:local)?rule (\w+):", line)
        if m:
            rule = m.group(1)
            continue
        key, _, value = line.strip().partition(": ")
        if rule and (rule.startswith("figures_") or rule.startswith("fig")) and key in (
                "input", "output"):
            entry = jobs.setdefault(rule, [set(), set()])
            paths = {p.strip() for p in value.split(",")}
            if key == "output":
                entry[0].update(Path(p).stem for p in paths if p.startswith("results/figures/"))
            else:
                entry[1].update(p for p in paths if p.startswith("results/"))
    return jobs


@pytest.mark.parametrize("n, rotating", [(1, True), (2, True), (3, True), (5, True),
                                         (8, True), (3, False), (8, False)])
def test_figure_jobs_draw_every_figure_once(tmp_path, n, rotating):
    # figure_jobs n: n jobs, each figure in exactly one (without rotating scenes, eight
    # figures: 8 is one job per figure); from two on, fig1 and fig7 (which read no
    # analysis) are a job of their own that can run beside the analyses.
    config = yaml.safe_load((ROOT / "config/ci.yaml").read_text())
    config["figure_jobs"] = n
    if not rotating:  # an empty list: config/config.yaml, merged beneath, names scenes
        for reading in config["readings"].values():
            reading["rotating"] = []
    path = tmp_path / "figures.yaml"
    path.write_text(yaml.safe_dump(config))
    result = snakemake("-n", "--forceall", "--configfile", str(path))
    assert result.returncode == 0, result.stderr
    jobs = _figure_jobs(result.stdout)
    drawn = [name for figures, _ in jobs.values() for name in figures]
    expected = FIGURES if rotating else [f for f in FIGURES if f != "figS2_rotation"]
    assert len(jobs) == n and sorted(drawn) == sorted(expected)
    assert all(figures for figures, _ in jobs.values())
    if 2 <= n < len(expected):
        alone = [(figures, inputs) for figures, inputs in jobs.values()
                 if "fig1_box" in figures]
        assert alone == [({"fig1_box", "fig7_billiard"}, set())]


def test_a_bad_config_is_rejected_with_the_key_named(tmp_path):
    config = yaml.safe_load((ROOT / "config/ci.yaml").read_text())
    config["scenes"]["paper_tight"]["tangential_restitution"] = 1.5
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(config))
    result = snakemake("-n", "--configfile", str(path))
    assert result.returncode != 0
    assert "tangential_restitution" in result.stdout + result.stderr


def checked(name):
    """A shipped config with its scenes completed and the schema's defaults filled in."""
    from edmd.pipeline.config import check_config

    return check_config(yaml.safe_load((ROOT / f"config/{name}.yaml").read_text()),
                        ROOT / "workflow/schemas/config.schema.yaml")


def test_paper_and_ci_configs_name_the_same_scenes_and_readings():
    paper, ci = checked("config"), checked("ci")
    assert paper["readings"] == ci["readings"]
    assert set(paper["scenes"]) == set(ci["scenes"])
    for name, scene in paper["scenes"].items():
        assert set(scene["observables"]) == set(ci["scenes"][name]["observables"])


def test_both_geometry_readings_have_an_elastic_control():
    config = checked("config")
    assert set(config["readings"]) == {"tight", "literal"}
    for reading, pair in config["readings"].items():
        paper, control = config["scenes"][pair["paper"]], config["scenes"][pair["control"]]
        assert paper["geometry"] == control["geometry"] == reading
        assert paper["tangential_restitution"] == 0.5
        assert control["tangential_restitution"] == 1.0
        # The paper's observation: 40 x 256 collisions, snapshots every 256 (= N) collisions.
        assert paper["collisions"] == 40 * 256
        assert paper["observables"]["snapshots"]["every"] == paper["lx"] * paper["ly"]


def test_rotating_scenes_at_the_papers_parameters():
    """Both readings have rough disks that rotate at phi = 1.1, alpha = 1, kappa = 1/2, with
    beta = -0.5 (infinite-inertia limit e = 0.5) among them, and an elastic rotating control."""
    from edmd.pipeline.scenes import roughness

    config = checked("config")
    for reading, pair in config["readings"].items():
        scenes = [config["scenes"][s] for s in pair["rotating"]]
        assert len(scenes) >= 2 and -0.5 in [roughness(s) for s in scenes]
        for s in scenes:
            assert (s["geometry"], s["phi"], s["normal_restitution"],
                    s["moment_of_inertia"]) == (reading, 1.1, 1.0, 0.5)
        control = config["scenes"][pair["rotating_control"]]
        assert control["roughness"] == 1.0 and control["normal_restitution"] == 1.0
        # Like with like: the rotating control is the reading's control with rotation.
        plain = config["scenes"][pair["control"]]
        assert {k: v for k, v in control.items() if k not in ("moment_of_inertia", "roughness")
                } == {k: v for k, v in plain.items() if k != "moment_of_inertia"}


# ----------------------------------------------------------------- verdict rules
# The verdict rules and the rows of the claims table live in src/edmd/pipeline/claims.py and are
# tested in tests/test_claims.py; here only that the rule's script uses them.
def test_claims_script_uses_the_package_rules():
    text = (ROOT / "workflow/scripts/claims.py").read_text()
    assert "from edmd.pipeline.claims import" in text and "def verdict_" not in text
