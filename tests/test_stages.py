"""The stage functions (edmd.pipeline.stages) check that each input was made for the scene
they analyse: a valid file of another scene is refused, naming it, never used."""

import numpy as np
import pytest

from edmd import simulate
from edmd.pipeline import stages
from edmd.pipeline.files import DamagedFileError
from edmd.pipeline.scenes import run_spec, scene_info
from edmd.sim.runfile import RunFileError
from edmd.sim.spec import RunSpec

SCENE = dict(geometry="tight", boundary="walls", lx=4, ly=4, phi=1.1,
             tangential_restitution=0.5, normal_restitution=1.0, moment_of_inertia=0.0,
             count_walls=False, seeds=2, first_seed=1, transient=64, collisions=128,
             observables={"energy": {"stride": 1}})


def params(name, scene):
    return dict(info=scene_info(name, scene), spec=run_spec(scene), windows=4)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Run files of two scenes that differ in e only."""
    folder = tmp_path_factory.mktemp("runs")
    files = {}
    for name, e in (("paper", 0.5), ("other", 0.8)):
        scene = dict(SCENE, tangential_restitution=e)
        files[name] = [folder / f"{name}_seed{s}.h5" for s in (1, 2)]
        for seed, path in zip((1, 2), files[name]):
            simulate(RunSpec(**run_spec(scene), seed=seed), out=path)
    return files


def test_the_stage_reads_the_runs_of_its_scene(runs):
    results = stages.dissipation({"runs": runs["paper"]}, params("paper", SCENE))
    assert results["row"][0]["scene"] == "paper" and results["row"][0]["eps"] > 0
    assert str(results["series"]["scene"]) == "paper"
    # ln E lost over the transient and over the observation, means over the runs.
    log_e, start = results["series"]["log_E"], SCENE["transient"] // int(results["series"]["stride"])
    row = results["row"][0]
    assert row["log_drop_transient"] == pytest.approx(np.mean(log_e[:, 0] - log_e[:, start]))
    assert row["log_drop"] == pytest.approx(np.mean(log_e[:, start] - log_e[:, -1]))
    assert row["log_drop"] > 0 and row["log_drop_transient"] > 0


def test_a_run_file_of_another_scene_is_refused_naming_it(runs):
    mixed = [runs["paper"][0], runs["other"][1]]
    with pytest.raises(RunFileError) as err:
        stages.dissipation({"runs": mixed}, params("paper", SCENE))
    message = str(err.value)
    assert message.startswith(f"{runs['other'][1]}: not a run of scene paper")
    assert "tangential_restitution 0.8 in it, 0.5 asked" in message


def test_an_energy_series_of_another_scene_is_refused(runs, tmp_path):
    other = dict(SCENE, tangential_restitution=0.8)
    series = tmp_path / "energy.npz"
    stages.write(stages.dissipation({"runs": runs["other"]}, params("other", other)),
                 {"series": str(series)})
    with pytest.raises(DamagedFileError, match="the energy series of scene other, not of "
                                               "paper"):
        stages.load_series(series, ["eps"], scene_info("paper", SCENE))
