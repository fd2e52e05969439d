"""Sweeps: expansion into scenes (src/edmd/pipeline/sweep_plan.py), the clustering measure
(analysis/clustering.py), the shear-instability length (analysis/instability.py) and the tidy
rows with their verdicts (sweep_measures.py)."""

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from edmd.analysis.clustering import (
    cell_grid,
    clustering_summary,
    low_k_structure_factor,
    occupancy_variance_ratio,
)
from edmd.analysis.instability import (
    alpha_effective,
    box_over_critical,
    contact_value,
    critical_wavenumber,
    viscosity_factor,
)
from edmd.pipeline.config import ConfigError, check_config
from edmd.pipeline.sweep_table import point_measures, tidy_rows
from edmd.pipeline.sweep_plan import expand_sweeps, job_batches, scaled_analysis, scene_name

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"
CI = yaml.safe_load((ROOT / "config/ci.yaml").read_text())
PAPER = yaml.safe_load((ROOT / "config/config.yaml").read_text())


def checked(config):
    return check_config(copy.deepcopy(config), SCHEMA)


def plan_of(sweeps, config=CI):
    c = checked({**config, "sweeps": {}})
    return expand_sweeps(sweeps, c["scenes"], SCHEMA, c["analysis"]), c


GRID = {"g": {"base": "paper_tight",
              "grid": {"tangential_restitution": [0.25, 0.5, 1.0], "phi": [1.1, 2.0]}}}


# ----------------------------------------------------------------------------- expansion
def test_the_shipped_sweeps_expand():
    for config in (CI, PAPER):
        c = checked(config)
        plan = expand_sweeps(c["sweeps"], c["scenes"], SCHEMA, c["analysis"])
        assert set(plan.points) == {"e_phi", "size"}
        for points in plan.points.values():
            assert len({p.scene for p in points}) == len(points)


def test_a_grid_expands_into_exactly_its_combinations():
    plan, c = plan_of(GRID)
    points = plan.points["g"]
    values = [(p.values["tangential_restitution"], p.values["phi"]) for p in points]
    assert values == [(e, phi) for e in (0.25, 0.5, 1.0) for phi in (1.1, 2.0)]
    for p in points:
        scene = c["scenes"].get(p.scene) or plan.scenes[p.scene]
        assert scene["tangential_restitution"] == p.values["tangential_restitution"]
        assert scene["phi"] == p.values["phi"]
        # everything else is the base's
        base = c["scenes"]["paper_tight"]
        assert {k: v for k, v in scene.items() if k not in ("tangential_restitution", "phi")} \
            == {k: v for k, v in base.items() if k not in ("tangential_restitution", "phi")}


def test_names_derive_from_the_values_and_are_stable():
    assert scene_name({"tangential_restitution": 0.5, "phi": 1.1, "geometry": "literal"},
                      ["tangential_restitution", "phi", "geometry"]) == "sw_e0p5_phi1p1_literal"
    a, _ = plan_of(GRID)
    b, _ = plan_of(copy.deepcopy(GRID))
    assert [p.scene for p in a.points["g"]] == [p.scene for p in b.points["g"]]


def test_a_point_equal_to_a_paper_scene_reuses_it():
    plan, c = plan_of(GRID)
    reused = [p for p in plan.points["g"] if p.reused]
    # e = 0.5, phi = 1.1 is paper_tight itself: no new scene, no second simulation.
    assert [(p.scene, p.values) for p in reused] == [
        ("paper_tight", {"tangential_restitution": 0.5, "phi": 1.1})]
    assert "paper_tight" not in plan.scenes
    assert all(p.scene in plan.scenes for p in plan.points["g"] if not p.reused)
    batches = job_batches(plan, "g", 2, lambda s: 1.0)
    assert "paper_tight" not in sum(batches.values(), [])


def test_controls_are_the_elastic_twins():
    plan, _ = plan_of(GRID)
    by = {(p.values["tangential_restitution"], p.values["phi"]): p for p in plan.points["g"]}
    assert by[(0.5, 2.0)].control == by[(1.0, 2.0)].scene
    assert by[(0.25, 1.1)].control == by[(1.0, 1.1)].scene
    assert by[(1.0, 1.1)].control is None


def test_a_point_shared_by_two_sweeps_is_one_scene():
    sweeps = {"a": GRID["g"], "b": {"base": "paper_tight", "grid": {"phi": [2.0]}}}
    plan, _ = plan_of(sweeps)
    (b,) = plan.points["b"]
    a = [p for p in plan.points["a"] if p.values == {"tangential_restitution": 0.5, "phi": 2.0}]
    assert b.scene == a[0].scene


def test_per_disk_keys_scale_with_n():
    sweeps = {"s": {"base": "paper_tight", "points": [{"lx": 8, "ly": 8}, {"lx": 16, "ly": 16}],
                    "per_disk": ["transient", "collisions", "observables.energy.stride",
                                 "observables.snapshots.every"]}}
    plan, c = plan_of(sweeps)
    base = c["scenes"]["paper_tight"]  # N = 64 in the CI config
    small, large = plan.points["s"]
    assert small.reused and small.scene == "paper_tight"
    s = plan.scenes[large.scene]
    assert s["transient"] == base["transient"] * 4 and s["collisions"] == base["collisions"] * 4
    assert s["observables"]["energy"]["stride"] == 4
    assert s["observables"]["snapshots"]["every"] == base["observables"]["snapshots"]["every"] * 4
    a = scaled_analysis(c["analysis"], plan, "s", base, s)
    assert a["spectrum"]["sample_every"] == 4 * c["analysis"]["spectrum"]["sample_every"]


def test_per_disk_axis_values_are_collisions_per_disk():
    sweeps = {"s": {"base": "paper_tight", "grid": {"transient": [20, 320]},
                    "per_disk": ["transient"]}}
    plan, c = plan_of(sweeps)
    n = 64
    assert [(plan.scenes.get(p.scene) or c["scenes"][p.scene])["transient"]
            for p in plan.points["s"]] == [20 * n, 320 * n]


@pytest.mark.parametrize("sweep, message", [
    ({"base": "paper_tight", "grid": {"phi": [1.1, 0.9]}},
     "sweeps.s.grid (phi=0.9).phi = 0.9: must be a number in [1, 100]"),
    ({"base": "paper_tight", "grid": {"tangential_restitution": [0.5, 1.5]}},
     "sweeps.s.grid (tangential_restitution=1.5).tangential_restitution = 1.5: must be a "
     "number in [0, 1]"),
    ({"base": "paper_tight", "grid": {"phi": [1.0]}},
     "sweeps.s.grid (phi=1.0).phi = 1.0: must be > 1 for the tight geometry"),
    ({"base": "paper_tight", "grid": {"tangential_restitutoin": [0.5]}},
     "unknown key (did you mean 'tangential_restitution'?)"),
    ({"base": "paper_tigth", "grid": {"phi": [1.1]}}, "sweeps.s.base = 'paper_tigth'"),
    ({"base": "paper_tight", "grid": {"phi": [1.1, 1.1]}}, "repeats a value"),
    # bounded before anything is expanded: was a DAG that took minutes to plan
    ({"base": "paper_tight", "grid": {"phi": [1.1 + k / 100 for k in range(50)],
                                      "lx": list(range(4, 64))}},
     "sweeps.s: 3000 points (grid x points) is more than 2000"),
    ({"base": "paper_tight", "points": [{"phi": 2.0}, {"phi": 2.0}]}, "repeats points[0]"),
    ({"base": "paper_tight", "points": [{"lx": 7, "ly": 7}],
      "per_disk": ["observables.energy.stride"]},
     "sweeps.s.points[0] (observables.energy.stride=0.015625 per disk): 0.015625 x N = "
     "0.765625 collisions for N = 49; must be a positive integer"),
])
def test_a_bad_axis_value_names_the_sweep_the_key_and_the_range(sweep, message):
    with pytest.raises(ConfigError) as err:
        plan_of({"s": sweep})
    assert message in str(err.value)


@pytest.mark.parametrize("key, value", [
    ("observables.snapshots.every", 10**6),  # the sampling check
    ("phi", 1.0),                            # the engine's RunSpec check
    ("seeds", 0),                            # the schema
])
def test_a_point_gets_the_message_its_scene_would_get_in_the_config(key, value):
    # One validation path: a sweep point and a config scene with the same bad value are
    # refused with the same words, only the location differs.
    config = copy.deepcopy(CI)
    scene = config["scenes"]["paper_tight"]
    *parents, last = key.split(".")
    for part in parents:
        scene = scene.setdefault(part, {})
    scene[last] = value
    with pytest.raises(ConfigError) as in_config:
        checked(config)
    with pytest.raises(ConfigError) as in_sweep:
        plan_of({"s": {"base": "paper_tight", "grid": {key: [value]}}})
    where = f"sweeps.s.grid ({key}={value})."
    assert str(in_sweep.value).startswith(where + key)
    assert str(in_sweep.value)[len(where):] == str(in_config.value)[len("scenes.paper_tight."):]


def test_a_bad_sweep_stops_the_sweeps_before_any_job_and_not_the_default_target(tmp_path):
    """Was: a sweep's error stopped `snakemake` although no sweep was asked for."""
    import subprocess

    config = copy.deepcopy(CI)
    config["sweeps"]["e_phi"]["grid"]["phi"] = [1.1, 0.5]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(config))
    snakemake = Path(__import__("sys").executable).parent / "snakemake"

    def dry_run(*targets):
        return subprocess.run([str(snakemake), "-n", *targets, "--configfile", str(path)],
                              cwd=ROOT, capture_output=True, text=True)

    done = dry_run("sweeps")
    assert done.returncode != 0
    text = done.stderr + done.stdout
    assert "Config error: sweeps.e_phi.grid (" in text and "phi=0.5" in text
    assert ").phi = 0.5: must be a number in [1, 100]" in text
    assert dry_run("paper").returncode != 0
    done = dry_run()
    assert done.returncode == 0, done.stderr[-2000:]


def test_jobs_balance_their_cost():
    plan, _ = plan_of({"s": {"base": "paper_tight", "grid": {"phi": [1.2, 1.3, 1.4, 1.5]}}})
    cost = {p.scene: c for p, c in zip(plan.points["s"], (8, 1, 1, 6))}
    jobs = job_batches(plan, "s", 2, cost.get)
    loads = sorted(sum(cost[s] for s in scenes) for scenes in jobs.values())
    assert loads == [8, 8]
    assert sorted(sum(jobs.values(), [])) == sorted(cost)


# ----------------------------------------------------------------------------- clustering
def test_a_commensurate_lattice_has_no_occupancy_variance():
    a = 1.0
    x, y = np.meshgrid((np.arange(16) + 0.5) * a, (np.arange(16) + 0.5) * a)
    pos = np.column_stack([x.ravel(), y.ravel()])
    assert occupancy_variance_ratio(pos, 16.0, 16.0, (4, 4)) == 0.0
    assert low_k_structure_factor(pos, 16.0, 16.0) == pytest.approx(0.0, abs=1e-20)


def test_uniform_random_positions_give_one():
    rng = np.random.default_rng(3)
    pos = rng.random((4000, 256, 2)) * [20.0, 10.0]
    r = occupancy_variance_ratio(pos, 20.0, 10.0, (8, 4))
    sk = low_k_structure_factor(pos, 20.0, 10.0)
    # Expectation exactly 1 (multinomial counts); 4000 snapshots resolve it to ~1%.
    assert r.mean() == pytest.approx(1.0, abs=4 * r.std() / np.sqrt(r.size))
    assert sk.mean() == pytest.approx(1.0, abs=4 * sk.std() / np.sqrt(sk.size))


def test_all_disks_in_one_cell_give_n():
    rng = np.random.default_rng(4)
    pos = rng.random((256, 2)) * 2.5  # all inside the first of 4 x 4 cells of 10 x 10
    assert occupancy_variance_ratio(pos, 10.0, 10.0, (4, 4)) == pytest.approx(256.0)
    # Half the cells full, half empty: variance lambda^2, ratio lambda / (1 - 1/M).
    centres = [((i + 0.5) * 2.5, (j + 0.5) * 2.5) for i in range(2) for j in range(4)]
    half = np.repeat(np.array(centres), 32, axis=0)  # 8 of 16 cells hold 32 each
    assert occupancy_variance_ratio(half, 10.0, 10.0, (4, 4)) == pytest.approx(
        16.0 / (1 - 1 / 16))
    # A dense cluster of the same size raises S(k_min) far above the ideal gas's 1.
    assert low_k_structure_factor(pos, 10.0, 10.0) > 50


def test_cell_grid_holds_about_the_asked_disks():
    assert cell_grid(256, 36.3, 30.8, 16) == (4, 4)
    nx, ny = cell_grid(4096, 100.0, 50.0, 16)
    assert abs(nx / ny - 2) < 0.2 and abs(nx * ny - 256) <= 16


def test_clustering_summary_halves_and_errors():
    rng = np.random.default_rng(5)
    runs = []
    for _ in range(6):
        n_col = np.arange(10) * 10
        pos = rng.random((10, 64, 2)) * 8.0
        pos[5:, :, :] *= 0.5  # second half: everything in a quarter of the box
        runs.append((n_col, pos, 8.0, 8.0))
    row = clustering_summary(runs, transient=0, collisions=100, disks_per_cell=4)
    assert row["occupancy_first"] == pytest.approx(1.0, abs=0.3)
    # a quarter of 16 cells holding everything: lambda M / 4 ... well above 1
    assert row["occupancy_second"] > 2.5
    assert row["seeds"] == 6 and math.isfinite(row["occupancy_second_err"])


# ----------------------------------------------------------------------------- instability
def test_dilute_limits_of_the_hard_disk_enskog_factors():
    assert contact_value(0.0) == 1.0
    assert viscosity_factor(0.0) == 1.0
    # Henderson at phi = 0.5: (1 - 7/32) / 0.25
    assert contact_value(0.5) == pytest.approx((1 - 7 / 32) / 0.25)


@pytest.mark.parametrize("phi", [0.05, 0.3, 0.6])
def test_enskog_viscosity_is_the_two_dimensional_elastic_garzo_dufty_form(phi):
    # Garzo & Dufty (1999) at d = 2, alpha = 1: kinetic part (1 + phi chi)^2 / chi, collisional
    # part (d / (d + 2)) 2^(2d+2) / (pi (d + 2)) chi phi^2 = (8 / pi) chi phi^2.
    chi = contact_value(phi)
    assert viscosity_factor(phi) == pytest.approx((1 + phi * chi) ** 2 / chi
                                                  + 8 / math.pi * chi * phi**2)


def test_critical_wavenumber_of_the_dilute_gas():
    # Dilute: k_c = sigma n sqrt(pi N eps); N eps = (1 - e^2) / 2 for the tangential rule.
    n, e = 1e-6, 0.5
    k = critical_wavenumber((1 - e * e) / 2, n, 1e-9)
    assert k == pytest.approx(2.0 * n * math.sqrt(math.pi * (1 - e * e) / 2), rel=1e-6)
    # a smooth disk with the same cooling: 1 - alpha^2 = N eps
    assert alpha_effective((1 - e * e) / 2) == pytest.approx(math.sqrt((1 + e * e) / 2))


def test_the_box_over_critical_scales_with_the_box_and_sqrt_eps():
    a = box_over_critical(36.3, 30.8, 256, 1e-3)
    assert box_over_critical(36.3, 30.8, 256, 4e-3) == pytest.approx(2 * a)
    assert box_over_critical(36.3, 30.8, 256, 0.0) == 0.0
    # same density, twice the side: twice the ratio
    assert box_over_critical(72.6, 61.6, 1024, 1e-3 / 4) == pytest.approx(2 * a, rel=1e-3)


# ----------------------------------------------------------------------------- tidy rows
def _tables(eps=0.004, first=0.005, second=0.003, vn=5.0, vn_control=1.0):
    d = dict(eps=eps, eps_err=1e-5, eps_dilute_limit=(1 - 0.25) / 512, eps_first_half=first,
             eps_first_half_err=1e-5, eps_second_half=second, eps_second_half_err=1e-5,
             r_squared_min=0.99, seeds=10, transient=5120, e=0.5, r=1.0, log_drop=10.2)
    s = dict(slope=-2.0, slope_err=0.05, null_slope=-2.0, null_slope_err=0.05,
             drift_null_slope=-2.0, drift_null_slope_err=0.05, drift_window=1280)
    pdf = lambda k: dict(kurtosis_normalised=k, kurtosis_normalised_err=0.05,  # noqa: E731
                         kurtosis_pooled=k, kurtosis_pooled_err=0.05)
    x = lambda v: dict(vortex_number=v, vortex_number_err=0.2, vortex_null_mean=1.0,  # noqa
                       eddy_ratio=1.0, eddy_ratio_err=0.1, coherence_ratio=1, coherence_ratio_err=0.1,
                       lag_snapshots=4, lag_collisions=1024)
    return {"dissipation": {"a": d, "c": dict(d, eps=0.0, eps_err=0.0, e=1.0)}, "spectra": {"a": s},
            "pdf": {"a": pdf(2.0), "c": pdf(0.0)},
            "displacement": {"a": x(vn), "c": x(vn_control)}, "lorentzian": {}}


def _points():
    info = dict(geometry="tight", phi=1.1, e=0.5, r=1.0, n_disks=256, seeds=10,
                transient=5120, collisions=10240)
    return [dict(scene="a", control="c", elastic=False, reused=False, n_disks=256, info=info),
            dict(scene="c", control=None, elastic=True, reused=False, n_disks=256,
                 info=dict(info, e=1.0))]


def test_measures_of_a_point():
    m = point_measures(_points()[0], _tables(), {}, (36.3, 30.8))
    assert m["eps_over_dilute"][0] == pytest.approx(0.004 / (0.75 / 512))
    assert m["eps_drift"][0] == pytest.approx(-0.5)
    assert m["vortex_over_null"][0] == 5.0 and m["vortex_over_control"][0] == 5.0
    assert m["kurtosis_normalised"][2] == 0.0  # the control's value is its null
    assert m["shear_box_over_critical"][0] == pytest.approx(
        box_over_critical(36.3, 30.8, 256, 0.004))


def test_tidy_rows_carry_the_claims_verdicts():
    rows = tidy_rows("s", _points(), _tables(), {}, {"a": (36.3, 30.8), "c": (36.3, 30.8)},
                     dict(sigmas=2.0, eps_drift_max=0.2, slope_tolerance=0.3, tau_tolerance=0.2,
                          slow_weight_max=0.1))
    by = {(r["scene"], r["measure"]): r for r in rows}
    assert by[("a", "eps_drift")]["verdict"] == "not reproduced"  # -50 % drift
    assert by[("a", "eps")]["verdict"] == "reproduced"
    assert by[("a", "slope")]["verdict"] == "reproduced"
    assert by[("a", "slope_excess_shuffled")]["verdict"] == "not reproduced"
    assert by[("a", "kurtosis_normalised")]["verdict"] == "reproduced"
    assert by[("a", "vortex_number")]["verdict"] == "reproduced"
    assert by[("c", "eps")]["verdict"] == "control"
    assert len(rows) == 2 * len({r["measure"] for r in rows})


# ----------------------------------------------------------------------------- summary
def _tidy(points):
    """Tidy rows of synthetic points: (e, phi, geometry, n, measures {m: (value, verdict)})."""
    rows = []
    for k, (e, phi, geometry, n, measures) in enumerate(points):
        for m, (value, verdict) in measures.items():
            rows.append(dict(sweep="s", scene=f"p{k}", geometry=geometry, phi=phi, e=e,
                             n_disks=float(n), transient_per_disk=20.0, seeds=10.0,
                             family="equal collisions per disk", log_drop=10.0,
                             cooling_factor=1.0, reference_n=math.nan, measure=m, value=float(value), error=0.01, null=1.0,
                             verdict=verdict))
    return rows


def test_mechanism_stats_see_a_monotone_relation():
    from edmd.pipeline.claims_map import mechanism_stats, points

    rng = np.random.default_rng(6)
    growth = rng.random(30)
    pts = _tidy([(0.5, 1.1 + k, "tight", 256,
                  {"clustering_growth": (g, ""), "eps_drift": (-2 * g, "reproduced"),
                   "clustering": (1 + g, ""), "kurtosis_normalised": (rng.random(), ""),
                   "shear_box_over_critical": (0.5 + 3 * g, ""),
                   "vortex_over_control": (1 + g, ""),
                   "vortex_number": (1.0, "reproduced" if g > 1 / 6 else "not reproduced")})
                 for k, g in enumerate(growth)])
    stats = mechanism_stats(points(pts))
    assert stats["drift_r"] == pytest.approx(-1.0) and stats["drift_p"] < 1e-6
    assert stats["drift_r_within_e"] == pytest.approx(-1.0) and stats["drift_groups"] == 1
    assert stats["eddy_r"] == pytest.approx(1.0)
    # onset at shear_box_over_critical = 1, i.e. g = 1/6: all above reproduced, none below
    assert stats["eddy_above_reproduced"] == 1.0 and stats["eddy_below_reproduced"] == 0.0
    assert stats["eddy_above_n"] + stats["eddy_below_n"] == 30


def test_claims_map_lists_the_verdicts_point_by_point():
    from edmd.pipeline.claims_map import claims_map_markdown

    rows = _tidy([(0.5, 1.1, "tight", 256, {"eps_drift": (-0.3, "not reproduced")}),
                  (0.5, 2.0, "tight", 256, {"eps_drift": (0.0, "reproduced")}),
                  (1.0, 2.0, "tight", 256, {"eps_drift": (math.nan, "control")})])
    text = claims_map_markdown({"s": rows})
    section = text.split("## E decays exponentially")[1].split("##")[0]
    assert "reproduced: 1 points (e in {0.5}, phi in {2}, tight)" in section
    assert "| 0.5 | N | R |" in section
    assert "| 1 |" not in section  # controls are not judged


def test_the_latex_section_quotes_the_tables():
    from edmd.pipeline.claims_map import latex_section

    rows = _tidy([(0.5, 1.1, "tight", 256, {"eps_drift": (-0.3, "not reproduced")})])
    stats = dict(kurt_growth_r=0.7, kurt_growth_p=1e-5, kurt_growth_n=60,
                 drift_r_within_e=-0.5, kurt_r_within_e=0.4, drift_groups=5, kurt_groups=5,
                 drift_r=-0.62, drift_p=3e-14, drift_n=120, kurt_r=0.1, kurt_p=0.5, kurt_n=9,
                 eddy_r=0.5, eddy_p=1e-9, eddy_n=128, eddy_below_n=0, eddy_above_n=128,
                 eddy_below_reproduced=math.nan, eddy_above_reproduced=0.81, ratio_min=0.9,
                 ratio_max=12.4)
    tex = latex_section({"s": rows}, stats, {"s_dissipation": "a caption"})
    assert r"Spearman -0.62, p = $3.0\times 10^{-14}$" in tex
    assert "no significant rank correlation says that the excess kurtosis" in tex
    assert ("the growth of the kurtosis follows the growth of the clustering, with a positive "
            "rank correlation (Spearman 0.70") in tex
    assert "0 / 1 / 0" in tex  # the exponential claim: 0 reproduced, 1 not, 0 inconclusive
    assert r"\includegraphics[width=\textwidth]{sweeps/s_dissipation.pdf}" in tex


# ----------------------------------------------------------------------------- precision
SIZE = {"s": {"base": "paper_tight", "points": [{"lx": 8, "ly": 8}, {"lx": 16, "ly": 16}],
              "grid": {"tangential_restitution": [0.5, 1.0]},
              "per_disk": ["transient", "collisions", "observables.energy.stride",
                           "observables.snapshots.every", "observables.traces.every"],
              "precision": {"kurtosis_normalised": 0.1}, "max_seeds": 40,
              "equal_cooling": [256]}}


def test_a_sized_sweep_runs_its_own_scenes_and_pairs_each_n_with_its_reference():
    from edmd.pipeline.sweep_plan import cooling_pairs

    plan, c = plan_of(SIZE)
    points = plan.points["s"]
    # The N = 64 point has paper_tight's content, but its ensemble is sized: a scene of
    # its own, its control the sized elastic twin.
    assert not any(p.reused for p in points)
    assert all(p.scene.endswith("_sized") for p in points)
    assert plan.same_as == {p.scene: "paper_tight" for p in points
                            if p.n_disks == 64 and p.values["tangential_restitution"] == 0.5}
    by = {(p.n_disks, p.values["tangential_restitution"]): p for p in points}
    assert by[(256, 0.5)].control == by[(256, 1.0)].scene
    pairs = cooling_pairs(plan, "s", {**c["scenes"], **plan.scenes}, [256])
    assert pairs == {by[(256, 0.5)].scene: by[(64, 0.5)].scene}


@pytest.mark.parametrize("change, message", [
    ({"precision": {"kurtosis": 0.1}}, "precision.kurtosis: not a measure of the sweep table"),
    ({"precision": {"kurtosis_normalised": 0.1}, "max_seeds": 2},
     "max_seeds = 2: with precision, must be at least the first round's 4 seeds"),
    ({"equal_cooling": [1024]}, "equal_cooling: N = 1024 is not a size of the sweep other "
                                "than its base's 64 \\(64, 256\\)"),
    ({"equal_cooling": [64]}, "N = 64 is not a size of the sweep other than its base's 64"),
])
def test_a_bad_precision_names_the_sweep_and_the_key(change, message):
    with pytest.raises(ConfigError, match=message):
        plan_of({"s": {**SIZE["s"], **change}})


def test_tidy_rows_say_when_seeds_limit_a_measure():
    points = _points()
    rows = tidy_rows("s", points, _tables(), {}, {"a": (36.3, 30.8), "c": (36.3, 30.8)},
                     dict(sigmas=2.0, eps_drift_max=0.2, slope_tolerance=0.3, tau_tolerance=0.2,
                          slow_weight_max=0.1), precision={"kurtosis_normalised": 0.01})
    row = next(r for r in rows if r["scene"] == "a" and r["measure"] == "kurtosis_normalised")
    seeds, error = points[0]["info"]["seeds"], row["error"]
    assert row["seeds_needed"] == math.ceil(seeds * (error / 0.01) ** 2 - 1e-9) > seeds
    assert row["note"] == (f"{seeds} seeds give ± {error:.2g}; {row['seeds_needed']} needed "
                           "for ± 0.01")
    assert row["family"] == "equal collisions per disk" and row["precision"] == 0.01
    assert row["log_drop"] == _tables()["dissipation"]["a"]["log_drop"]


def _size_rows(error, cooling_shift):
    """Kurtosis rows of a size sweep: 0.1 + 250 / N at equal collisions per disk, that plus
    `cooling_shift` at equal cooling (N > 256), each with the given error."""
    rows = []
    for n in (256, 1024, 4096, 16384):
        for family, shift in (("equal collisions per disk", 0.0), ("equal cooling",
                                                                   cooling_shift)):
            if family == "equal cooling" and n == 256:
                continue  # the reference is its own
            rows.append(dict(sweep="size", scene=f"n{n}{family[-1]}", geometry="tight", phi=1.1,
                             e=0.5, n_disks=float(n), transient_per_disk=20.0, seeds=40.0,
                             family=family, log_drop=11.0, cooling_factor=1.0,
                             reference_n=256.0 if family == "equal cooling" else math.nan,
                             measure="kurtosis_normalised", value=0.1 + 250 / n + shift,
                             error=error, null=0.0, verdict="reproduced", note=""))
    return rows


def test_the_size_conclusion_follows_the_numbers():
    from edmd.pipeline.claims_map import claims_map_markdown, latex_section

    resolved = claims_map_markdown({"size": _size_rows(0.05, 0.0)})
    assert "At equal collisions per disk, the excess kurtosis of v~_x falls with N" in resolved
    assert "Size or age: size: the trend with N holds at equal cooling" in resolved
    loose = claims_map_markdown({"size": _size_rows(0.8, 0.0)})
    assert "falls with N" not in loose
    assert "no trend with N resolved" in loose and "Size or age: neither" in loose
    aged = claims_map_markdown({"size": _size_rows(0.05, 0.6)})
    assert "Size or age: both" in aged and "N = 1024: +0.60 ± 0.07" in aged
    assert "| 1024 | 0.34 ± 0.05 (40 seeds) | 11.00 | 0.94 ± 0.05 (40 seeds) |" in aged
    stats = dict.fromkeys(["drift_r", "drift_p", "kurt_r", "kurt_p", "eddy_r", "eddy_p",
                           "drift_r_within_e", "kurt_r_within_e", "kurt_growth_r",
                           "kurt_growth_p", "ratio_min", "ratio_max",
                           "eddy_above_reproduced", "eddy_below_reproduced"], math.nan)
    stats.update(dict.fromkeys(["drift_n", "kurt_n", "drift_groups", "kurt_groups",
                                "kurt_growth_n", "eddy_above_n", "eddy_below_n"], 0))
    tex = latex_section({"size": _size_rows(0.05, 0.6)}, stats, {})
    assert r"\paragraph{Size or age (size, tight reading).}" in tex
    assert "Size or age: both" in tex


def test_an_inconclusive_pdf_claim_says_how_many_seeds_would_resolve_it():
    from edmd.pipeline.claims import resolution_note

    thresholds = dict(sigmas=2.0, kurtosis_resolution=0.5)
    # 10 seeds, error 0.42: 2 errors = 0.84 > 0.5; error 0.25 needs 10 (0.42/0.25)^2 -> 29.
    assert resolution_note(0.42, 10, thresholds) == (
        "inconclusive: 10 seeds give ± 0.42; 29 needed for 2 errors within 0.5")
    assert resolution_note(0.2, 10, thresholds) == ""  # resolved: not limited by seeds
