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


def planned(dry_run_text):
    """{rule: job count} of a dry run's job stats."""
    table = dry_run_text.split("Job stats:")[1].split("total")[0]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)}


def test_one_simulate_job_per_seed_and_one_analysis_job_per_scene(dry_run):
    """The rule graph follows the science: a job per seed of every scene, a job per scene of
    each analysis stage that serves it, a job per figure."""
    from edmd.pipeline.scenes import expand_scenes

    config = yaml.safe_load((ROOT / "config/ci.yaml").read_text())
    scenes = expand_scenes(config["scenes"], config["readings"], config.get("scene_defaults"))
    jobs = planned(dry_run)
    assert jobs["simulate"] == sum(s["seeds"] for s in scenes.values())
    with_energy = [s for s in scenes.values() if "energy" in s["observables"]]
    assert jobs["dissipation"] == len(with_energy)
    assert jobs["table"] == 5 and jobs["claims"] == 1
    assert all(jobs[name] == 1 for name in FIGURES)
    wildcards = re.findall(r"wildcards: scene=(\w+), seed=(\d+)", dry_run)
    assert len(set(wildcards)) == jobs["simulate"]


def test_the_rule_graph_names_the_stages():
    result = snakemake("--rulegraph", "--configfile", "config/ci.yaml")
    assert result.returncode == 0, result.stderr[-2000:]
    rules = set(re.findall(r'label = "(\w+)"', result.stdout))
    assert {"simulate", "dissipation", "energy_spectrum", "velocity_pdf",
            "displacement_field", "single_disk_spectrum", "table", "claims", *FIGURES} <= rules
    assert not [r for r in rules if re.search(r"_\d+$", r)], rules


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
