"""No traceback for a config the schema accepts: configs drawn within the schema over
config/ci.yaml (sizes kept tiny, values at and near their bounds) either are refused by the
config checks with one line naming the key, or their paper scene runs through every
analysis stage the workflow would run for it (edmd.pipeline.stages) without an error.

The checks are the ones the Snakefile calls when it reads the workflow (check_config, then
the sweeps' expansion), so a config that passes them starts jobs. A run may still stop for a
physical reason no check can foresee (inelastic collapse at normal_restitution < 1): the
engine's one-line SimulationError, which the simulate job prints as it is."""

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from edmd import simulate
from edmd.pipeline import stages
from edmd.pipeline.config import ConfigError, check_config
from edmd.pipeline.scenes import run_spec, scene_info
from edmd.pipeline.sweep_plan import expand_sweeps
from edmd.sim.engine import SimulationError
from edmd.sim.spec import RunSpec

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"
CI = yaml.safe_load((ROOT / "config/ci.yaml").read_text())


def bounded(lo, hi, *inner):
    """Integers at the bounds and inside."""
    return st.sampled_from([lo, hi, *inner]) | st.integers(lo, hi)


scene_edits = st.fixed_dictionaries({}, optional={
    "geometry": st.sampled_from(["tight", "literal"]),
    "boundary": st.sampled_from(["walls", "periodic"]),
    "phi": st.sampled_from([1.0, 1.0001, 1.02, 1.1, 2.0, 5.0]),
    "tangential_restitution": st.sampled_from([0.0, 0.3, 0.5, 1.0]),
    "normal_restitution": st.sampled_from([0.01, 0.9, 1.0]),
    "lx": bounded(1, 6, 2),
    "ly": bounded(2, 6),
    "seeds": bounded(1, 3),
    "first_seed": bounded(0, 5),
    "transient": st.sampled_from([0, 1, 64, 128, 1280]),
    "collisions": st.sampled_from([1, 64, 640, 2560]),
    "count_walls": st.booleans(),
})
analysis_edits = st.fixed_dictionaries({}, optional={
    "dissipation": st.fixed_dictionaries({}, optional={"windows": bounded(1, 40)}),
    "spectrum": st.fixed_dictionaries({}, optional={
        "sample_every": st.sampled_from([1, 2, 10, 64]),
        "window": st.sampled_from(["hann", "boxcar"]),
        "fit_bins": bounded(3, 40),
        "null_repeats": bounded(1, 3),
        "null_windows": bounded(1, 50),
        "null_seed": st.sampled_from([0, 4294967295])}),
    "pdf": st.fixed_dictionaries({}, optional={
        "bins": bounded(5, 200), "range": st.sampled_from([0.5, 6.0, 1000.0])}),
    "displacement": st.fixed_dictionaries({}, optional={
        "lag_snapshots": bounded(1, 50), "grid": bounded(2, 20),
        "shuffles": bounded(1, 3), "levels": bounded(1, 12)}),
    "lorentzian": st.fixed_dictionaries({}, optional={"segment": bounded(8, 4096)}),
})
observable_edits = st.fixed_dictionaries({}, optional={
    "energy": st.fixed_dictionaries({"stride": st.sampled_from([1, 2, 64])}),
    "snapshots": st.fixed_dictionaries({"every": st.sampled_from([1, 16, 64, 640])}),
    "traces": st.fixed_dictionaries({"every": st.sampled_from([1, 4, 64]),
                                     "disks": bounded(1, 40)}),
})


def checked(config):
    """The Snakefile's checks: None (accepted) or the one-line message. A bad sweep stops
    only the sweeps' targets: its message is checked here, and the default target goes on."""
    try:
        check_config(config, SCHEMA)
    except ConfigError as err:
        return str(err)
    try:
        expand_sweeps(config["sweeps"], config["scenes"], SCHEMA, config["analysis"])
    except ConfigError as err:
        assert "\n" not in str(err) and str(err).startswith("sweeps."), str(err)
    return None


def run_stages(config, folder):
    """Every stage the workflow runs for the tight paper scene, on its own run files."""
    name = config["readings"]["tight"]["paper"]
    scene = config["scenes"][name]
    info, spec = scene_info(name, scene), run_spec(scene)
    seeds = range(scene["first_seed"], scene["first_seed"] + scene["seeds"])
    runs = [str(folder / f"seed{s}.h5") for s in seeds]
    for seed, path in zip(seeds, runs):
        simulate(RunSpec(**spec, seed=seed), out=path)
    obs, a = scene["observables"], config["analysis"]
    inputs = dict(runs=runs, series=str(folder / "energy.npz"))

    def stage(name, settings):
        return stages.STAGES[name](inputs, dict(settings, info=info, spec=spec))

    if "energy" not in obs:
        return
    stages.write(stage("dissipation", a["dissipation"]), {"series": inputs["series"]})
    stage("energy_spectrum", a["spectrum"])
    if "snapshots" in obs:
        stage("velocity_pdf", a["pdf"])
        stage("displacement_field", a["displacement"])
    if "traces" in obs:
        stage("single_disk_spectrum", a["lorentzian"])


@settings(max_examples=30, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(scene=scene_edits, analysis=analysis_edits, observables=observable_edits,
       elastic_twin=st.booleans())
def test_a_config_within_the_schema_is_refused_in_one_line_or_runs_every_stage(
        tmp_path_factory, scene, analysis, observables, elastic_twin):
    config = copy.deepcopy(CI)
    config["scene_defaults"].update(scene)
    if observables:
        config["scene_defaults"]["observables"] = observables
    for key, values in analysis.items():
        config.setdefault("analysis", {}).setdefault(key, {}).update(values)
    if not elastic_twin:  # a sweep without an e = 1 point
        config["sweeps"]["e_phi"]["grid"]["tangential_restitution"] = [0.5]
    message = checked(config)
    if message is not None:
        assert "\n" not in message and "Traceback" not in message
        assert message.split(" ", 1)[0].split(".")[0] in (
            "scenes", "scene_defaults", "analysis", "readings", "sweeps", "figures", "claims",
            "limits"), message
        return
    try:
        with np.errstate(all="ignore"):
            run_stages(config, tmp_path_factory.mktemp("runs"))
    except SimulationError as err:
        assert "\n" not in str(err) and config["scenes"]["paper_tight"]["normal_restitution"] < 1


@pytest.mark.parametrize("edit", [
    {"seeds": 1}, {"lx": 1, "ly": 2}, {"tangential_restitution": 0.0},
    {"tangential_restitution": 1.0}, {"normal_restitution": 0.5}])
def test_the_boundaries_run_every_stage(tmp_path, edit):
    config = copy.deepcopy(CI)
    config["scene_defaults"].update(edit)
    message = checked(config)
    assert message is None or "\n" not in message
    if message is None:
        try:
            run_stages(config, tmp_path)
        except SimulationError as err:
            assert "\n" not in str(err) and edit.get("normal_restitution", 1) < 1
