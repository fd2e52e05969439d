# Scenes, seeds, paths and input functions: the one place that knows where files live.
# Data flows one way: config -> scenes -> runs -> analysis -> tables -> figures -> claims.
# Scripts never read the config; they receive what they need through params.

import math
import os
import sys

# Jobs run tools of this venv (jupyter-nbconvert for the notebook rule) even when the venv
# is not activated, e.g. `.venv/bin/snakemake` as in the README.
os.environ["PATH"] = os.pathsep.join(
    [os.path.dirname(sys.executable), os.environ.get("PATH", "")]
)

from snakemake.exceptions import WorkflowError

from edmd.pipeline import scenes as scene_keys
from edmd.pipeline.code_inputs import package_files_of
from edmd.pipeline.config import ConfigError, check_config

# Every key and value is checked before anything runs, once (src/edmd/pipeline/config.py):
# one line naming the dotted key, its value and what is allowed; unknown keys get the
# nearest name. check_config also completes the scenes (scene_defaults; a control or
# stationary scene from its reading's paper scene; src/edmd/pipeline/scenes.py) and fills in
# the schema's defaults.
try:
    check_config(
        config, os.path.join(workflow.current_basedir, "../schemas/config.schema.yaml")
    )
except ConfigError as err:
    sys.exit(f"Config error: {err}")

SCENES = config["scenes"]
# Scenes that config `sweeps:` expand into (workflow/rules/sweep_scenes.smk fills this in),
# and the movies' scenes (workflow/rules/movies.smk).
SWEEP_SCENES = {}
MOVIE_SCENES = {}


def scene_config(scene):
    for scenes in (SCENES, SWEEP_SCENES, MOVIE_SCENES):
        if scene in scenes:
            return scenes[scene]
    raise WorkflowError(f"no scene {scene!r} in the config (scenes:, sweeps:, movies:)")


READINGS = config["readings"]
ANALYSIS = config["analysis"]

# Every results path is built here, from these folders and the functions below.
RUNS = "results/runs"
ANALYSIS_DIR = "results/analysis"
TABLES = "results/tables"
FIGURES = "results/figures"
LOGS = "results/logs"
BENCH = "results/benchmarks"
PAPER = "results/paper"
NOTEBOOKS = "results/notebooks"
SWEEPS = "results/sweeps"  # one folder per sweep job: its points' stage tables
SWEEP_FIGURES = f"{FIGURES}/sweeps"
SWEEP_BENCHMARK = f"{BENCH}/sweeps.csv"  # where the sweep jobs' time went
SWEEP_SECTION = f"{PAPER}/sweeps.tex"  # the manuscript's section on the sweeps
CLAIMS_MAP = f"{TABLES}/claims_map.md"
SWEEP_MECHANISM = f"{TABLES}/sweeps_mechanism.csv"


def sweep_table(sweep):
    """The tidy table of a sweep: one row per point and measure."""
    return f"{TABLES}/sweep_{sweep}.csv"


def sweep_job_dir(sweep, job):
    return f"{SWEEPS}/{sweep}/{job}"


def benchmark_tsv(rule, job):
    """Where Snakemake's `benchmark:` directive records a job (wall, CPU, peak memory)."""
    return f"{BENCH}/jobs/{rule}/{job}.tsv"


# ----------------------------------------------------------------------------- package code
# The code trigger does not see modules a script imports: each rule lists, as inputs, the
# package files its script imports, read from the import graph (edmd.pipeline.code_inputs).
# Editing a module reruns exactly the rules whose scripts reach it.


def code_of(*scripts):
    """Package files (and helper modules) imported by workflow/scripts/<script>, as paths
    relative to the working directory."""
    here = os.path.join(workflow.basedir, "workflow", "scripts")
    package = os.path.join(workflow.basedir, "src", "edmd")
    files = package_files_of(
        *(os.path.join(here, s) for s in scripts), package_dir=package
    )
    return [os.path.relpath(f, workflow.basedir) for f in files]


# ----------------------------------------------------------------------------- scenes


def scenes_recording(observable, role=("paper", "control", "stationary")):
    """Scenes of the readings (in the given roles) that record `observable`."""
    chosen = []
    for pair in READINGS.values():
        for r in role if isinstance(role, tuple) else (role,):
            scene = pair.get(r)  # stationary is optional
            if scene is None:
                continue
            if observable in SCENES[scene]["observables"] and scene not in chosen:
                chosen.append(scene)
    return chosen


PAPER_SCENES = [pair["paper"] for pair in READINGS.values()]
ENERGY_SCENES = scenes_recording("energy")
SPECTRUM_SCENES = scenes_recording("energy", role=("paper", "stationary"))
SNAPSHOT_SCENES = scenes_recording("snapshots")
TRACE_SCENES = scenes_recording("traces")

# Rough disks that rotate (readings.<reading>.rotating and their rotating_control): analysed
# like the paper's scenes, shown in figS2_rotation and in the claims table.
ROTATING_PAPER_SCENES = [s for p in READINGS.values() for s in p.get("rotating", [])]
ROTATING_SCENES = ROTATING_PAPER_SCENES + [
    p["rotating_control"] for p in READINGS.values() if p.get("rotating")
]
# Fig. S2 per reading: the paper's scene and the rotating ones; with the controls for the
# PDFs and eddies.
FIGS2_ENERGY_SCENES = [
    s
    for p in READINGS.values()
    if p.get("rotating")
    for s in [p["paper"], *p["rotating"]]
]
FIGS2_SNAPSHOT_SCENES = [
    s
    for p in READINGS.values()
    if p.get("rotating")
    for s in [p["paper"], p["control"], *p["rotating"], p["rotating_control"]]
]


def with_rotating(scenes, observable, rotating=ROTATING_SCENES):
    """`scenes` and the rotating scenes that record `observable`."""
    extra = [s for s in rotating if observable in SCENES[s]["observables"]]
    return scenes + [s for s in extra if s not in scenes]


# The scenes each analysis stage serves (its table has one row per scene): the figures'
# scenes plus the rotating ones.
STAGE_SCENES = {
    "dissipation": with_rotating(ENERGY_SCENES, "energy"),
    "energy_spectrum": with_rotating(SPECTRUM_SCENES, "energy", ROTATING_PAPER_SCENES),
    "velocity_pdf": with_rotating(SNAPSHOT_SCENES, "snapshots"),
    "displacement_field": with_rotating(SNAPSHOT_SCENES, "snapshots"),
    "single_disk_spectrum": with_rotating(TRACE_SCENES, "traces"),
}
# The table of each stage (results/tables/<table>.csv, one row per scene), by the names the
# claims use, and the array file each stage writes per scene.
STAGE_TABLES = {
    "dissipation": "dissipation",
    "spectra": "energy_spectrum",
    "pdf": "velocity_pdf",
    "displacement": "displacement_field",
    "lorentzian": "single_disk_spectrum",
}
STAGE_ARRAYS = {
    "dissipation": "energy",
    "energy_spectrum": "spectrum",
    "velocity_pdf": "pdf",
    "displacement_field": "displacement",
    "single_disk_spectrum": "lorentzian",
}


def scene_seeds(scene):
    s = scene_config(scene)
    return list(range(s["first_seed"], s["first_seed"] + s["seeds"]))


def run_file(scene, seed):
    """The run file of one seed (docs/run-file.md)."""
    return f"{RUNS}/{scene}/seed{seed}.h5"


def run_files(scene):
    """The run files of a scene, in seed order: what an analysis stage reads."""
    return [run_file(scene, seed) for seed in scene_seeds(scene)]


def run_spec(scene):
    """The RunSpec fields of a scene (without the seed): src/edmd/pipeline/scenes.py."""
    return scene_keys.run_spec(scene_config(scene))


def scene_info(scene):
    """What every table row, figure title and caption states about a scene."""
    return scene_keys.scene_info(scene, scene_config(scene))


def stage_params(**settings):
    """What a stage receives: the scene's description and run (which every run file it
    reads must hold) and its settings from `analysis:`."""
    return dict(
        info=lambda wildcards: scene_info(wildcards.scene),
        spec=lambda wildcards: run_spec(wildcards.scene),
        **settings,
    )


def scene_infos(scenes):
    return {scene: scene_info(scene) for scene in scenes}


def readings_params():
    return {reading: dict(pair) for reading, pair in READINGS.items()}


# ----------------------------------------------------------------------------- inputs
def analysis_file(scene, name):
    return f"{ANALYSIS_DIR}/{scene}/{name}"


def stage_array(stage, scene):
    """The array file (.npz) a stage writes for a scene."""
    return analysis_file(scene, f"{STAGE_ARRAYS[stage]}.npz")


def stage_arrays(stage, scenes):
    return [stage_array(stage, scene) for scene in scenes]


def stage_table(table):
    return f"{TABLES}/{table}.csv"


def figure_files(name):
    """The PDF and PNG of a figure."""
    return [f"{FIGURES}/{name}.pdf", f"{FIGURES}/{name}.png"]


def report_figure(name, caption):
    """PDF and PNG of a figure; the PNG goes into `snakemake --report` with its caption."""
    rst = f"../report/{caption}.rst"
    pdf, png = figure_files(name)
    return [pdf, report(png, rst, category="Figures", labels={"figure": name})]


# The figures of the default target (Fig. S2 only with rotating scenes).
FIGURE_NAMES = [
    "fig1_box",
    "fig2_energy",
    "fig3_scaled_energy",
    "fig4_spectrum",
    "fig5_pdf",
    "fig6_displacement",
    "fig7_billiard",
    "figS1_lorentzian",
    *(["figS2_rotation"] if ROTATING_PAPER_SCENES else []),
]


def all_figures():
    return [f for name in FIGURE_NAMES for f in figure_files(name)]
