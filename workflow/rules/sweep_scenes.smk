# The scenes, jobs and paths of the sweeps (config sweeps:, src/edmd/pipeline/sweep_plan.py);
# their rules are in workflow/rules/sweeps.smk. Expanded (and checked) when the workflow is
# read. The sweeps are not in the default target: a bad sweep stops, before any job, only
# the targets that need it (sweeps, paper), with its one-line message.

from edmd.pipeline.files import read_table
from edmd.pipeline.sweep_plan import (
    SweepPlan,
    cooling_pairs,
    expand_sweeps,
    is_elastic,
    job_batches,
    scaled_analysis,
)

SWEEP_ERROR = None
try:
    SWEEP_PLAN = expand_sweeps(
        config["sweeps"],
        SCENES,
        os.path.join(workflow.current_basedir, "../schemas/config.schema.yaml"),
        ANALYSIS,
    )
except ConfigError as err:
    SWEEP_ERROR = f"Config error: {err}"
    SWEEP_PLAN = SweepPlan()


def sweeps_checked(inputs):
    """An input function that stops with the sweeps' config error, if there is one."""

    def checked(wildcards):
        if SWEEP_ERROR:
            raise WorkflowError(SWEEP_ERROR)
        return inputs()

    return checked


SWEEP_SCENES.update(SWEEP_PLAN.scenes)

# The sweep wildcard matches only the sweeps' names (never e.g. results/tables/sweep_x.csv
# of something else).
SWEEP_NAMES = "|".join(SWEEP_PLAN.points) or "(?!)"


def sweep_cost(scene):
    """Collisions simulated for a scene, plus its observation again for the analysis."""
    s = scene_config(scene)
    return s["seeds"] * (s["transient"] + 2 * s["collisions"])


# A scene shared by two sweeps runs in the jobs of the first that lists it.
SWEEP_JOBS, SCENE_JOB = {}, {}
for _sweep in SWEEP_PLAN.points:
    _fresh = [p.scene for p in SWEEP_PLAN.points[_sweep] if p.scene not in SCENE_JOB]
    _plan = SWEEP_PLAN.points[_sweep]
    SWEEP_PLAN.points[_sweep] = [p for p in _plan if p.scene in _fresh or p.reused]
    SWEEP_JOBS[_sweep] = job_batches(
        SWEEP_PLAN, _sweep, config["sweeps"][_sweep]["jobs"], sweep_cost
    )
    SWEEP_PLAN.points[_sweep] = _plan
    for _job, _scenes in SWEEP_JOBS[_sweep].items():
        for _scene in _scenes:
            SCENE_JOB[_scene] = (_sweep, _job)


def sweep_point(sweep, scene):
    """What sweep_batch and sweep_table need of a point."""
    s = scene_config(scene)
    base = scene_config(SWEEP_PLAN.bases[sweep])
    return dict(
        spec=run_spec(scene),
        seeds=scene_seeds(scene),
        info=scene_info(scene),
        observables=sorted(s["observables"]),
        elastic=is_elastic(s),
        walls=s["boundary"] == "walls",
        analysis=scaled_analysis(ANALYSIS, SWEEP_PLAN, sweep, base, s),
    )


def sweep_points(sweep):
    """{scene: point} of a sweep, with the values it set and its control."""
    out = {}
    for p in SWEEP_PLAN.points[sweep]:
        out[p.scene] = dict(
            sweep_point(sweep, p.scene),
            values=p.values,
            n_disks=p.n_disks,
            reused=p.reused,
            control=p.control,
        )
    return out


def sweep_jobs(sweep):
    """(sweep, job) of the jobs holding a sweep's points (some may be an earlier sweep's)."""
    return sorted(
        {SCENE_JOB[p.scene] for p in SWEEP_PLAN.points[sweep] if not p.reused}
    )


def sweep_more_dir(sweep, job):
    """The seeds a first-round job's points need beyond it (sweeps.<name>.precision)."""
    return f"{SWEEPS}/{sweep}/{job}_more"


def sweep_result_dirs(sweep):
    """The folders of a sweep's rows: each first-round job, then, where its precision asked
    for more seeds (its seeds.csv, known once it ran: a checkpoint), the job adding them.
    """
    dirs = []
    for s, job in sweep_jobs(sweep):
        first = checkpoints.sweep_batch.get(sweep=s, job=job).output.job
        dirs.append(first)
        sizes = read_table(os.path.join(first, "seeds.csv"))
        if any(row["seeds"] > row["first_round"] for row in sizes):
            dirs.append(sweep_more_dir(s, job))
    return dirs


# Equal cooling (sweeps.<name>.equal_cooling): {sweep: {point scene: reference scene}}.
COOLING = {
    sweep: cooling_pairs(
        SWEEP_PLAN, sweep, {**SCENES, **SWEEP_PLAN.scenes}, cfg["equal_cooling"]
    )
    for sweep, cfg in config["sweeps"].items()
    if cfg.get("equal_cooling") and sweep in SWEEP_PLAN.points
}


def sweep_job_records(wildcards):
    """Every sweep job's folder and its benchmark: record (the first rounds, the seeds their
    precision added, the runs at equal cooling)."""
    folders, tsv = [], []
    for sweep in SWEEP_PLAN.points:
        for folder in sweep_result_dirs(sweep):
            s, job = folder.split("/")[-2:]
            kind = "sweep_more" if job.endswith("_more") else "sweep_batch"
            job = job.removesuffix("_more")
            if folder not in folders:
                folders.append(folder)
                tsv.append(benchmark_tsv(kind, f"{s}/{job}"))
        for scene in COOLING.get(sweep, {}):
            folders.append(cooling_dir(sweep, scene))
            tsv.append(benchmark_tsv("sweep_cooling", f"{sweep}/{scene}"))
    return dict(jobs=folders, tsv=tsv)


def cooling_dir(sweep, scene):
    return f"{SWEEPS}/{sweep}/cooling/{scene}"


def cooling_dirs(sweep):
    return [cooling_dir(sweep, scene) for scene in COOLING.get(sweep, {})]


def dissipation_inputs(wildcards):
    """What holds eps of a sweep's points: the paper's table (if the sweep reuses its
    scenes) and the sweep's folders (their dissipation.csv; later folders win)."""
    sweep = wildcards.sweep
    paper = SWEEP_PLAN.scene_names(sweep, True)
    return dict(
        paper=[stage_table("dissipation")] if paper else [],
        folders=sweep_result_dirs(sweep),
    )


def sweep_reused_snapshots(sweep):
    """The sweep's points that are paper scenes recording snapshots (their clustering is
    measured from the paper's run files)."""
    return [
        scene
        for scene in SWEEP_PLAN.scene_names(sweep, reused=True)
        if "snapshots" in SCENES[scene]["observables"]
    ]


def sweep_table_inputs(wildcards):
    sweep = wildcards.sweep
    inputs = {"jobs": sweep_result_dirs(sweep), "cooling": cooling_dirs(sweep)}
    if SWEEP_PLAN.scene_names(sweep, reused=True):
        inputs.update({f"paper_{k}": stage_table(k) for k in STAGE_TABLES})
        for scene in sweep_reused_snapshots(sweep):
            inputs[f"runs_{scene}"] = run_files(scene)
    return inputs


def sweep_tables():
    return [sweep_table(sweep) for sweep in SWEEP_PLAN.points]


# Figures of the sweeps: a sweep over N gets measures against N; others heat maps over
# (e, phi), one figure per measure family (edmd.plots.sweeps).
SWEEP_FAMILIES = {
    "dissipation": ["eps_over_dilute", "eps_drift"],
    "spectrum": ["slope", "slope_excess_shuffled", "slope_excess_drift"],
    "pdf": ["kurtosis_normalised", "kurtosis_pooled"],
    "eddies": ["vortex_over_null", "vortex_over_control", "shear_box_over_critical"],
    "relaxation": ["tau", "clustering", "clustering_growth"],
}
SIZE_MEASURES = [
    "eps_over_dilute",
    "eps_drift",
    "slope_excess_drift",
    "kurtosis_normalised",
    "vortex_over_control",
    "tau_free_times",
    "clustering",
    "clustering_growth",
    "shear_box_over_critical",
]


def sweep_kind(sweep):
    return "size" if len({p.n_disks for p in SWEEP_PLAN.points[sweep]}) > 1 else "map"


def sweep_families(sweep):
    if sweep_kind(sweep) == "size":
        return {"size": SIZE_MEASURES}
    return SWEEP_FAMILIES


def sweep_figure_names():
    return [f"{s}_{f}" for s in SWEEP_PLAN.points for f in sweep_families(s)]


def sweep_figure_files():
    return expand(
        f"{SWEEP_FIGURES}/{{name}}.{{ext}}",
        name=[*sweep_figure_names(), "mechanism"],
        ext=["pdf", "png"],
    )


def sweep_report_figure(name, caption):
    """PDF and PNG of a sweep figure; the PNG goes into the HTML report."""
    png = report(
        f"{SWEEP_FIGURES}/{name}.png",
        f"../report/{caption}.rst",
        category="Sweeps",
        labels={"figure": name},
    )
    return [f"{SWEEP_FIGURES}/{name}.pdf", png]


# The paper's point in every map: the scenes of the readings (the paper's and the stationary
# protocol).
SWEEP_PAPER_SCENES = [
    scene
    for pair in READINGS.values()
    for role in ("paper", "stationary")
    for scene in [pair.get(role)]
    if scene
]
# ... and the sized points that run one of them again with more seeds.
SWEEP_PAPER_SCENES += [
    sized for sized, scene in SWEEP_PLAN.same_as.items() if scene in SWEEP_PAPER_SCENES
]
