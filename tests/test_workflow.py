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
           "fig6_displacement", "fig7_billiard", "figS1_lorentzian"]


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
    # seeds_per_job: 1 gives one simulate job per seed (the cluster layout).
    config = yaml.safe_load((ROOT / "config/ci.yaml").read_text())
    config["seeds_per_job"] = 1
    path = tmp_path / "fanout.yaml"
    path.write_text(yaml.safe_dump(config))
    result = snakemake("-n", "--forceall", "--configfile", str(path))
    assert result.returncode == 0, result.stderr
    jobs = re.search(r"^simulate\s+(\d+)$", result.stdout, re.M)
    seeds = sum(scene["seeds"] for scene in config["scenes"].values())
    assert jobs and int(jobs.group(1)) == seeds


def test_a_bad_config_is_rejected_with_the_key_named(tmp_path):
    config = yaml.safe_load((ROOT / "config/ci.yaml").read_text())
    config["scenes"]["paper_tight"]["tangential_restitution"] = 1.5
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(config))
    result = snakemake("-n", "--configfile", str(path))
    assert result.returncode != 0
    assert "tangential_restitution" in result.stdout + result.stderr


def test_paper_and_ci_configs_name_the_same_scenes_and_readings():
    paper = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    ci = yaml.safe_load((ROOT / "config/ci.yaml").read_text())
    assert paper["readings"] == ci["readings"]
    assert set(paper["scenes"]) == set(ci["scenes"])
    for name, scene in paper["scenes"].items():
        assert set(scene["observables"]) == set(ci["scenes"][name]["observables"])


def test_both_geometry_readings_have_an_elastic_control():
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    assert set(config["readings"]) == {"tight", "literal"}
    for reading, pair in config["readings"].items():
        paper, control = config["scenes"][pair["paper"]], config["scenes"][pair["control"]]
        assert paper["geometry"] == control["geometry"] == reading
        assert paper["tangential_restitution"] == 0.5
        assert control["tangential_restitution"] == 1.0
        # The paper's observation: 40 x 256 collisions, snapshots every 256 (= N) collisions.
        assert paper["collisions"] == 40 * 256
        assert paper["observables"]["snapshots"]["every"] == paper["lx"] * paper["ly"]


# ----------------------------------------------------------------- verdict rules
@pytest.fixture(scope="module")
def claims():
    spec = importlib.util.spec_from_file_location("claims", ROOT / "workflow/scripts/claims.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_slope_verdict(claims):
    assert claims.verdict_slope(-2.05, 0.05, -2, 0.3, 2) == claims.REPRODUCED
    assert claims.verdict_slope(-1.0, 0.05, -2, 0.3, 2) == claims.NOT_REPRODUCED
    # An error bar wider than the tolerance cannot confirm "close to -2".
    assert claims.verdict_slope(-2.0, 0.5, -2, 0.3, 2) == claims.INCONCLUSIVE
    assert claims.verdict_slope(float("nan"), 0.1, -2, 0.3, 2) == claims.INCONCLUSIVE


def test_non_gaussian_verdict(claims):
    assert claims.verdict_non_gaussian(1.5, 0.3, 0.01, 0.02, 2) == claims.REPRODUCED
    assert claims.verdict_non_gaussian(0.02, 0.02, 0.0, 0.02, 2) == claims.NOT_REPRODUCED
    assert claims.verdict_non_gaussian(0.3, 0.4, 0.0, 0.02, 2) == claims.INCONCLUSIVE


def test_exponential_and_constant_rate_verdicts(claims):
    assert claims.verdict_exponential(0.999, 0.99) == claims.REPRODUCED
    assert claims.verdict_exponential(0.95, 0.99) == claims.NOT_REPRODUCED
    assert claims.verdict_constant_rate(1e-3, 1e-5, 1e-3, 1e-5, 1.05e-3, 1e-5, 2, 0.2) == \
        claims.REPRODUCED
    assert claims.verdict_constant_rate(1e-3, 1e-5, 1.3e-3, 1e-5, 0.7e-3, 1e-5, 2, 0.2) == \
        claims.NOT_REPRODUCED


def test_eddy_and_lorentzian_verdicts(claims):
    assert claims.verdict_eddies(3.0, 0.2, 1.0, 0.1, 2) == claims.REPRODUCED
    assert claims.verdict_eddies(1.0, 0.2, 1.0, 0.1, 2) == claims.NOT_REPRODUCED
    assert claims.verdict_eddies(3.0, 0.2, 3.1, 0.1, 2) == claims.INCONCLUSIVE
    assert claims.verdict_same_tau(100, 3, 105, 3, 0.1, 0.1, 0.2, 2) == claims.REPRODUCED
    assert claims.verdict_same_tau(100, 3, 200, 3, 0.1, 0.1, 0.2, 2) == claims.NOT_REPRODUCED
    # A poor Lorentzian fit is not "Lorentzian", whatever tau says.
    assert claims.verdict_same_tau(100, 3, 100, 3, 0.9, 0.1, 0.2, 2) == claims.NOT_REPRODUCED


def test_claims_rows_cover_every_claim_for_both_readings(claims):
    readings = {"tight": {"paper": "p", "control": "c"}}
    d = {"p": dict(seeds=2.0, r_squared_min=0.999, eps=1e-3, eps_err=1e-5,
                   eps_first_half=1e-3, eps_first_half_err=1e-5, eps_second_half=1e-3,
                   eps_second_half_err=1e-5, eps_dilute_limit=1.46e-3)}
    s = {"p": dict(slope=-2.0, slope_err=0.05, null_slope=-2.0, null_slope_err=0.02)}
    pdf = {k: dict(kurtosis_normalised=v, kurtosis_normalised_err=0.05, kurtosis_pooled=v,
                   kurtosis_pooled_err=0.05) for k, v in (("p", 1.0), ("c", 0.0))}
    x = {k: dict(eddy_ratio=v, eddy_ratio_err=0.1, coherence_ratio=v,
                 coherence_ratio_err=0.1) for k, v in (("p", 3.0), ("c", 1.0))}
    lz = {k: dict(tau=100.0, tau_err=2.0, rms_log_residual=0.05) for k in ("p", "c")}
    thresholds = dict(sigmas=2.0, fit_quality_min=0.99, eps_drift_max=0.2,
                      slope_tolerance=0.3, tau_tolerance=0.2)
    rows = claims.build_rows(readings, dict(dissipation=d, spectra=s, pdf=pdf,
                                            displacement=x, lorentzian=lz), thresholds)
    assert len(rows) == 7
    verdicts = [r["verdict"] for r in rows]
    assert verdicts.count(claims.REPRODUCED) == 6  # all but "differs from the null"
