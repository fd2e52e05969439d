# Scenes, seeds, paths and input functions: the one place that knows where files live.
# Data flows one way: config -> scenes -> runs -> analysis tables -> figures -> claims.
# Scripts never read the config; they receive what they need through params.

import glob
import math

from snakemake.utils import validate

validate(config, "../schemas/config.schema.yaml")

SCENES = config["scenes"]
READINGS = config["readings"]
ANALYSIS = config["analysis"]

RUNS = "results/runs"
TABLES = "results/tables"
FIGURES = "results/figures"
LOGS = "results/logs"

FIGURE_NAMES = [
    "fig1_box",
    "fig2_energy",
    "fig3_scaled_energy",
    "fig4_spectrum",
    "fig5_pdf",
    "fig6_displacement",
    "fig7_billiard",
    "figS1_lorentzian",
]


class ConfigError(ValueError):
    pass


# ----------------------------------------------------------------------------- package code
# The code trigger does not see modules a script imports: list them as inputs.
def package_files(*patterns):
    files = []
    for pattern in patterns:
        files.extend(sorted(glob.glob(f"src/edmd/{pattern}")))
    return files


ENGINE_SRC = [
    f
    for f in package_files("*.py")
    if not f.endswith(("cli.py", "__main__.py", "info.py"))
]
IO_SRC = package_files("io.py", "model.py")
SCRIPT_HELPERS = ["workflow/scripts/script_common.py"]
ANALYSIS_SRC = IO_SRC + package_files("analysis/*.py") + SCRIPT_HELPERS
PLOTS_SRC = package_files("plots/*.py", "plots/*.mplstyle") + SCRIPT_HELPERS


# ----------------------------------------------------------------------------- scenes
def check_scenes():
    for reading, pair in READINGS.items():
        for role, scene in pair.items():
            if scene not in SCENES:
                raise ConfigError(
                    f"readings.{reading}.{role} = {scene!r}: no such scene "
                    f"(scenes are {', '.join(SCENES)})"
                )
            if SCENES[scene]["geometry"] != reading:
                raise ConfigError(
                    f"readings.{reading}.{role} = {scene!r}: that scene has geometry "
                    f"{SCENES[scene]['geometry']!r}, expected {reading!r}"
                )
            if "energy" not in SCENES[scene]["observables"]:
                raise ConfigError(
                    f"scenes.{scene}.observables: must record energy "
                    "(eps scales every observable)"
                )
        control = SCENES[pair["control"]]
        if control["tangential_restitution"] != 1.0:
            raise ConfigError(
                f"scenes.{pair['control']}.tangential_restitution = "
                f"{control['tangential_restitution']}: the control must be elastic (1.0)"
            )


check_scenes()


def scenes_recording(observable, role=("paper", "control")):
    """Scenes of the readings (in the given roles) that record `observable`."""
    chosen = []
    for pair in READINGS.values():
        for r in role if isinstance(role, tuple) else (role,):
            scene = pair[r]
            if observable in SCENES[scene]["observables"] and scene not in chosen:
                chosen.append(scene)
    return chosen


PAPER_SCENES = [pair["paper"] for pair in READINGS.values()]
ENERGY_SCENES = scenes_recording("energy")
SPECTRUM_SCENES = scenes_recording("energy", role="paper")
SNAPSHOT_SCENES = scenes_recording("snapshots")
TRACE_SCENES = scenes_recording("traces")


def scene_seeds(scene):
    s = SCENES[scene]
    return list(range(s["first_seed"], s["first_seed"] + s["seeds"]))


def seed_batches(scene):
    seeds = scene_seeds(scene)
    k = config["seeds_per_job"]
    return [seeds[i : i + k] for i in range(0, len(seeds), k)]


def batch_name(seeds):
    return f"seeds{seeds[0]}-{seeds[-1]}"


def batch_dirs(scene):
    return [f"{RUNS}/{scene}/{batch_name(b)}" for b in seed_batches(scene)]


def batch_seeds(wildcards):
    first, last = (int(x) for x in wildcards.batch.removeprefix("seeds").split("-"))
    return list(range(first, last + 1))


def trace_disks(n_disks, count):
    count = min(count, n_disks)
    return sorted(
        {int(round(i * (n_disks - 1) / max(count - 1, 1))) for i in range(count)}
    )


def run_spec(scene):
    """The RunSpec fields of a scene (without the seed): see src/edmd/model.py."""
    s = SCENES[scene]
    obs = s["observables"]
    total = s["transient"] + s["collisions"]
    spec = dict(
        geometry=s["geometry"],
        boundary=s["boundary"],
        lx=s["lx"],
        ly=s["ly"],
        phi=s["phi"],
        tangential_restitution=s["tangential_restitution"],
        normal_restitution=s["normal_restitution"],
        collisions=total,
        count_walls=s["count_walls"],
        log_energy_stride=obs["energy"]["stride"] if "energy" in obs else 0,
        snapshot_every=obs["snapshots"]["every"] if "snapshots" in obs else 0,
        snapshot_start=s["transient"] if "snapshots" in obs else 0,
        trace_every=obs["traces"]["every"] if "traces" in obs else 0,
        trace_start=s["transient"] if "traces" in obs else 0,
        trace_disks=(
            trace_disks(s["lx"] * s["ly"], obs["traces"]["disks"])
            if "traces" in obs
            else []
        ),
    )
    return spec


def scene_info(scene):
    """What every figure caption states about a scene."""
    s = SCENES[scene]
    return dict(
        scene=scene,
        geometry=s["geometry"],
        phi=s["phi"],
        e=s["tangential_restitution"],
        r=s["normal_restitution"],
        n_disks=s["lx"] * s["ly"],
        seeds=s["seeds"],
        transient=s["transient"],
        collisions=s["collisions"],
    )


def scene_infos(scenes):
    return {scene: scene_info(scene) for scene in scenes}


def readings_params():
    return {reading: dict(pair) for reading, pair in READINGS.items()}


# ----------------------------------------------------------------------------- inputs
def runs_of(scenes):
    """Named inputs runs_<scene>: the batch folders holding seed<n>.h5 files."""

    def inputs(wildcards):
        return {f"runs_{scene}": batch_dirs(scene) for scene in scenes}

    return inputs


def analysis_file(scene, name):
    return f"results/analysis/{scene}/{name}"


def figure_outputs(name):
    return multiext(f"{FIGURES}/{name}", ".pdf", ".png")


def all_figures():
    return expand(f"{FIGURES}/{{name}}.{{ext}}", name=FIGURE_NAMES, ext=["pdf", "png"])
