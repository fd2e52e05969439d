# Scenes, seeds, paths and input functions: the one place that knows where files live.
# Data flows one way: config -> scenes -> runs -> analysis tables -> figures -> claims.
# Scripts never read the config; they receive what they need through params.

import base64
import math
import os
import sys

# Jobs run tools of this venv (jupyter-nbconvert for the notebook rule) even when the venv
# is not activated, e.g. `.venv/bin/snakemake` as in the README.
os.environ["PATH"] = os.pathsep.join(
    [os.path.dirname(sys.executable), os.environ.get("PATH", "")]
)

from edmd.pipeline import scenes as scene_keys
from edmd.pipeline.config import ConfigError, check_config

# Every key and value is checked before anything runs, once (src/edmd/pipeline/config.py): one
# line naming the dotted key, its value and what is allowed; unknown keys get the nearest
# name. check_config also completes the scenes (scene_defaults; a control or stationary scene
# from its reading's paper scene; src/edmd/pipeline/scenes.py) and fills in the schema's defaults.
try:
    check_config(
        config, os.path.join(workflow.current_basedir, "../schemas/config.schema.yaml")
    )
except ConfigError as err:
    sys.exit(f"Config error: {err}")

SCENES = config["scenes"]
# Scenes that config `sweeps:` expand into (workflow/rules/sweeps.smk fills this in): the
# scene helpers below look a name up in both.
SWEEP_SCENES = {}


def scene_config(scene):
    return SCENES[scene] if scene in SCENES else SWEEP_SCENES[scene]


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


def benchmark_tsv(rule, job="all"):
    """The usage TSV (wall, CPU, peak memory) one job of a rule writes of itself, its named
    output `usage` (workflow/scripts/job_usage.py; bench_rule_times collects them)."""
    return f"{BENCH}/{rule}/{job}.tsv"


# In the order figure jobs take them (figure_jobs): first the figures that need no analysis
# or only the energy series (dissipation), then those of the later stages; so with two jobs
# the first draws while the second core still runs the other analysis stages.
# The analysis stages (workflow/rules/analyse.smk), each one job with a usage TSV.
ANALYSIS_RULES = [
    "dissipation",
    "energy_spectrum",
    "velocity_pdf",
    "displacement_field",
    "single_disk_spectrum",
]

# In the order their inputs are ready: none (fig1, fig7), the energy series (fig2, fig3),
# then the displacement, PDF, spectrum and single-disk stages; figS2 needs all of them.
FIGURE_NAMES = [
    "fig1_box",
    "fig7_billiard",
    "fig2_energy",
    "fig3_scaled_energy",
    "fig6_displacement",
    "fig5_pdf",
    "fig4_spectrum",
    "figS1_lorentzian",
]

# Which ready job Snakemake starts first when cores are short (higher first): the
# simulations gate everything, the energy series (dissipation) gates three analyses, the
# longest single-core jobs start before the short ones (the single-disk and energy spectra,
# then the figures that read no analysis, then the PDFs; their times on the paper's config
# are in results/benchmarks/rule_times.csv), so that all are done together when the
# figures, which take every core, can start.
PRIORITY = {
    "simulate": 50,
    "dissipation": 40,
    "single_disk_spectrum": 30,
    "displacement_field": 30,
    "energy_spectrum": 27,
    "figures_without_inputs": 25,
    "velocity_pdf": 20,
    "claims": 15,
    "figures": 10,
}


def release_exit_timers(log):
    """After every scheduling pass Snakemake arms a 1-s timer of its job rate limiter, a
    non-daemon thread: the process waited for the last one, up to a second after the run
    had ended (the Snakefile's onsuccess and onerror call this). Once the run is over
    nothing needs it."""
    import threading

    for thread in threading.enumerate():
        if isinstance(thread, threading.Timer):
            thread.cancel()


# ----------------------------------------------------------------------------- package code
# The code trigger does not see modules a script imports: each rule lists, as inputs, the
# package files its script imports, read from the import graph (edmd.pipeline.code_inputs). Editing a
# module reruns exactly the rules whose scripts reach it.
from edmd.pipeline.code_inputs import ImportCache, package_files_of

# Each file's imports, kept between runs (saved by the Snakefile once every rule is read).
IMPORT_CACHE = ImportCache(os.path.join(".snakemake", "edmd", "imports.json"))


def code_of(*scripts):
    """Package files (and helper modules) imported by workflow/scripts/<script>, as paths
    relative to the working directory."""
    here = os.path.join(workflow.basedir, "workflow", "scripts")
    package = os.path.join(workflow.basedir, "src", "edmd")
    files = package_files_of(
        *(os.path.join(here, s) for s in scripts),
        package_dir=package,
        cache=IMPORT_CACHE,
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
if ROTATING_PAPER_SCENES:
    FIGURE_NAMES.append("figS2_rotation")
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


# What the analysis stages serve: the figures' scenes plus the rotating ones.
ANALYSED_ENERGY_SCENES = with_rotating(ENERGY_SCENES, "energy")
ANALYSED_SPECTRUM_SCENES = with_rotating(
    SPECTRUM_SCENES, "energy", ROTATING_PAPER_SCENES
)
ANALYSED_SNAPSHOT_SCENES = with_rotating(SNAPSHOT_SCENES, "snapshots")
ANALYSED_TRACE_SCENES = with_rotating(TRACE_SCENES, "traces")


def scene_seeds(scene):
    s = scene_config(scene)
    return list(range(s["first_seed"], s["first_seed"] + s["seeds"]))


def seed_batches(scene):
    seeds = scene_seeds(scene)
    k = config["seeds_per_job"]
    return [seeds[i : i + k] for i in range(0, len(seeds), k)]


def batch_name(seeds):
    return f"seeds{seeds[0]}-{seeds[-1]}"


def batch_dirs(scene):
    return [f"{RUNS}/{scene}/{batch_name(b)}" for b in seed_batches(scene)]


def run_file(scene, batch, seed):
    """The run file of one seed (docs/run-file.md), inside its batch folder."""
    return f"{RUNS}/{scene}/{batch}/seed{seed}.h5"


def simulate_jobs():
    """{job: [(scene, batch folder name), ...]}: every scene's seed batches in config order,
    config batches_per_job to a job (appending a scene changes only the last jobs). With
    batches_per_job: 1 a job (of the per-batch simulate rule) is named <scene>/<batch>,
    otherwise simulate_<k>.
    """
    batches = [(scene, batch_name(b)) for scene in SCENES for b in seed_batches(scene)]
    k = config["batches_per_job"]
    if k == 1:
        return {f"{scene}/{batch}": [(scene, batch)] for scene, batch in batches}
    return {
        f"simulate_{n + 1}": batches[i : i + k]
        for n, i in enumerate(range(0, len(batches), k))
    }


def simulate_batch(scene, batch):
    """What a simulation job needs of one batch: the run description, seeds, run files."""
    first, last = (int(x) for x in batch.removeprefix("seeds").split("-"))
    seeds = list(range(first, last + 1))
    return dict(
        spec=run_spec(scene),
        seeds=seeds,
        files=[run_file(scene, batch, s) for s in seeds],
    )


def seeds_of(batches):
    """Seeds simulated by a job of these (scene, batch) pairs."""
    return sum(len(simulate_batch(scene, batch)["seeds"]) for scene, batch in batches)


def simulate_runtime(batches):
    """Minutes: 10 plus the batches at a pessimistic 2e6 collisions per minute (measured
    about 1.5e7 for N = 256)."""
    collisions = sum(
        len(simulate_batch(scene, batch)["seeds"]) * run_spec(scene)["collisions"]
        for scene, batch in batches
    )
    return 10 + math.ceil(collisions / 2e6)


def run_batches(scenes):
    """{run file: its batch folder}, every seed of the scenes in seed order."""
    return {
        run_file(scene, batch_name(b), seed): f"{RUNS}/{scene}/{batch_name(b)}"
        for scene in scenes
        for b in seed_batches(scene)
        for seed in b
    }


def run_files(scenes):
    """{scene: its run files in seed order}: what an analysis stage reads."""
    batches = run_batches(scenes)
    return {s: [f for f in batches if f.startswith(f"{RUNS}/{s}/")] for s in scenes}


def run_spec(scene):
    """The RunSpec fields of a scene (without the seed): src/edmd/pipeline/scenes.py."""
    return scene_keys.run_spec(scene_config(scene))


def scene_info(scene):
    """What every table row, figure title and caption states about a scene."""
    return scene_keys.scene_info(scene, scene_config(scene))


def incomplete_batch_folders():
    """Batch folders (directory() outputs) that exist but lack a seed file. Snakemake
    would take them for up to date; folders it marks incomplete itself (a job still
    writing, or killed) are left to it."""
    incomplete = os.path.join(".snakemake", "incomplete")
    found = []
    for scene in SCENES:
        for folder, seeds in zip(batch_dirs(scene), seed_batches(scene)):
            if not os.path.isdir(folder):
                continue
            marker = base64.urlsafe_b64encode(folder.encode()).decode()
            if os.path.exists(os.path.join(incomplete, marker)):
                continue
            batch = os.path.basename(folder)
            missing = [
                run_file(scene, batch, s)
                for s in seeds
                if not os.path.exists(run_file(scene, batch, s))
            ]
            if missing:
                found.append((folder, f"lacks {os.path.basename(missing[0])}"))
    return found


# ----------------------------------------------------------------------------- holes
# Missing pieces are never taken for up to date. Snakemake does not rerun a job whose
# output was deleted while the files downstream of it still exist ("Nothing to be done"),
# nor notice a seed file deleted inside a batch folder (a directory() output). The readers
# remove a damaged input (workflow/scripts/run_guard.py); the Snakefile calls refuse_holes
# after rule all, so that such a hole stops the run before any job, with the command that
# regenerates it and what depends on it. While a target of rule all is missing, Snakemake
# rebuilds the chain to it itself.


def holes():
    """(path, why) of pipeline outputs that Snakemake would not regenerate: batch folders
    missing a seed file; and, once every target of rule all exists (Snakemake then
    rebuilds nothing), missing batch folders (of the configured seeds_per_job), analysis
    outputs and tables."""
    found = incomplete_batch_folders()
    targets = {str(f) for f in workflow.get_rule("all").input}
    if not all(os.path.exists(f) for f in targets):
        return found
    for scene in SCENES:
        folder = f"{RUNS}/{scene}"
        present = set(os.listdir(folder)) if os.path.isdir(folder) else set()
        batches = batch_dirs(scene)
        # Batch folders of another seeds_per_job: the analyses' params (their run files)
        # changed, so Snakemake reruns them and simulates the new batches itself.
        if present - {os.path.basename(f) for f in batches}:
            continue
        found += [(f, "is missing") for f in batches if not os.path.exists(f)]
    # Only the stages the default target needs, found through the rules that write its
    # inputs; the outputs of other targets (sweeps, benchmarks) that never ran are no hole.
    producers = {
        str(f): r for r in workflow.rules if not r.has_wildcards() for f in r.output
    }
    needed, todo = [], list(targets)
    while todo:
        r = producers.get(todo.pop())
        if r is not None and r not in needed:
            needed.append(r)
            todo += [str(f) for f in r.input if isinstance(f, str)]
    pipeline = (f"{ANALYSIS_DIR}/", f"{TABLES}/")
    for r in needed:
        # Not the job's own usage TSV (under results/benchmarks/): a record, not a result.
        outputs = [str(f) for f in r.output if not str(f).startswith(f"{BENCH}/")]
        if not all(f.startswith(pipeline) for f in outputs):
            continue
        found += [
            (f, "is missing")
            for f in outputs
            if not os.path.exists(f) and f not in targets
        ]
    return found


def refuse_holes(argv):
    """Stop with one line if holes() finds any, unless the command forces reruns itself."""
    inspecting = (
        "--delete-all-output",
        "--delete-temp-output",
        "--summary",
        "--detailed-summary",
        "--lint",
        "--report",
        "--list",
        "--dag",
        "--rulegraph",
        "--filegraph",
        "--unlock",
        "--cleanup-metadata",
        "--touch",
        "--generate-unit-tests",
    )
    if any(a.startswith(("-F", "-R", "--force", *inspecting)) for a in argv):
        return
    found = holes()
    if found:
        paths = " ".join(p for p, _ in found)
        path, why = found[0]
        sys.exit(
            f"Missing result: {path} {why}{f' (and {len(found) - 1} more)' if len(found) > 1 else ''}; "
            f"Snakemake would not regenerate it: run snakemake again with --forcerun {paths}"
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
    return f"{ANALYSIS_DIR}/{scene}/{name}"


def figure_files(name):
    """The PDF and PNG of a figure."""
    return [f"{FIGURES}/{name}.pdf", f"{FIGURES}/{name}.png"]


def report_figure(name, caption):
    """PDF and PNG of a figure; the PNG goes into `snakemake --report` with its caption."""
    rst = f"../report/{caption}.rst"
    pdf, png = figure_files(name)
    return [pdf, report(png, rst, category="Figures", labels={"figure": name})]


def all_figures():
    return expand(f"{FIGURES}/{{name}}.{{ext}}", name=FIGURE_NAMES, ext=["pdf", "png"])


def figure_job_inputs(names):
    """Named inputs of a figure job: every file of its figures, keyed <figure>_<key>."""
    files = {
        f"{name}_{key}": paths
        for name in names
        for key, paths in FIGURE_INPUTS[name].items()
    }
    return lambda wildcards: files
