# Sweeps beyond the paper (config sweeps:): where do its claims hold?
#   snakemake --cores 2 sweeps           (not part of the default target)
# Each sweep expands into scenes (workflow/rules/sweep_scenes.smk); a point equal to a config
# scene reuses that scene's runs and tables. New points are batched into jobs of near-equal
# cost (sweeps.<name>.jobs): a job simulates its points with edmd.simulate and analyses them
# with the stage functions of the analysis rules (edmd.pipeline.stages), in one process
# (workflow/scripts/sweep_batch.py): a sweep has hundreds of points, and a job per point
# and stage would pay its imports and the JIT thousands of times.


checkpoint sweep_batch:
    input:
        code=code_of("sweep_batch.py"),
    output:
        job=directory(sweep_job_dir("{sweep}", "{job}")),
    log:
        f"{LOGS}/sweeps/{{sweep}}/{{job}}.log",
    benchmark:
        benchmark_tsv("sweep_batch", "{sweep}/{job}")
    wildcard_constraints:
        sweep=SWEEP_NAMES,
        job=r"job\d+",
    conda:
        "../envs/edmd.yaml"
    resources:
        # Minutes: 10 plus the job at a pessimistic 1e6 collisions (with their analysis) a
        # minute; measured about 3e7 per CPU minute for N = 256 ... 16384 (docs/cluster.md).
        runtime=lambda wildcards: 10
        + math.ceil(
            sum(sweep_cost(s) for s in SWEEP_JOBS[wildcards.sweep][wildcards.job])
            / 1e6
        ),
        mem_mb=4000,
    params:
        points=lambda wildcards: {
            scene: sweep_point(wildcards.sweep, scene)
            for scene in SWEEP_JOBS[wildcards.sweep][wildcards.job]
        },
        disks_per_cell=lambda wildcards: config["sweeps"][wildcards.sweep][
            "disks_per_cell"
        ],
        precision=lambda wildcards: config["sweeps"][wildcards.sweep].get(
            "precision", {}
        ),
        max_seeds=lambda wildcards: config["sweeps"][wildcards.sweep]["max_seeds"],
    script:
        "../scripts/sweep_batch.py"


# The seeds a precision asks for beyond the first round (sweeps.<name>.precision): one job
# per first-round job with a point that needs more, known once that job ran.
rule sweep_more:
    input:
        job=sweep_job_dir("{sweep}", "{job}"),
        code=code_of("sweep_more.py"),
    output:
        job=directory(sweep_more_dir("{sweep}", "{job}")),
    log:
        f"{LOGS}/sweeps/{{sweep}}/{{job}}_more.log",
    benchmark:
        benchmark_tsv("sweep_more", "{sweep}/{job}")
    wildcard_constraints:
        sweep=SWEEP_NAMES,
        job=r"job\d+",
    conda:
        "../envs/edmd.yaml"
    resources:
        # Minutes: as a first-round job at the most seeds (max_seeds) of its points.
        runtime=lambda wildcards: 10
        + math.ceil(
            sum(sweep_cost(s) for s in SWEEP_JOBS[wildcards.sweep][wildcards.job])
            * config["sweeps"][wildcards.sweep]["max_seeds"]
            / min(
                scene_config(s)["seeds"]
                for s in SWEEP_JOBS[wildcards.sweep][wildcards.job]
            )
            / 1e6
        ),
        mem_mb=4000,
    params:
        points=lambda wildcards: {
            scene: sweep_point(wildcards.sweep, scene)
            for scene in SWEEP_JOBS[wildcards.sweep][wildcards.job]
        },
        disks_per_cell=lambda wildcards: config["sweeps"][wildcards.sweep][
            "disks_per_cell"
        ],
        precision=lambda wildcards: config["sweeps"][wildcards.sweep]["precision"],
        max_seeds=lambda wildcards: config["sweeps"][wildcards.sweep]["max_seeds"],
    script:
        "../scripts/sweep_more.py"


# A point of a sweep over N observed over the same energy decay as its point at the base's N
# (sweeps.<name>.equal_cooling): its lengths read off ln E of probe runs of both.
rule sweep_cooling:
    input:
        unpack(dissipation_inputs),
        code=code_of("sweep_cooling.py"),
    output:
        job=directory(cooling_dir("{sweep}", "{scene}")),
    log:
        f"{LOGS}/sweeps/{{sweep}}/cooling_{{scene}}.log",
    benchmark:
        benchmark_tsv("sweep_cooling", "{sweep}/{scene}")
    wildcard_constraints:
        sweep=SWEEP_NAMES,
        scene="|".join(s for pairs in COOLING.values() for s in pairs) or "(?!)",
    conda:
        "../envs/edmd.yaml"
    resources:
        # Minutes: runs of about 100x the point's own (N = 4096, tight: 158x its observation)
        # at a pessimistic 3e6 collisions a minute (measured: 1.6e6 per CPU second).
        runtime=lambda wildcards: 10 + math.ceil(30 * sweep_cost(wildcards.scene) / 1e6),
        mem_mb=4000,
    params:
        source=lambda wildcards: wildcards.scene,
        reference=lambda wildcards: COOLING[wildcards.sweep][wildcards.scene],
        name=lambda wildcards: f"{wildcards.scene}_cool",
        scene=lambda wildcards: scene_config(wildcards.scene),
        point=lambda wildcards: sweep_point(wildcards.sweep, wildcards.scene),
        lengths=lambda wildcards: SWEEP_PLAN.per_disk[wildcards.sweep],
        disks_per_cell=lambda wildcards: config["sweeps"][wildcards.sweep][
            "disks_per_cell"
        ],
    script:
        "../scripts/sweep_cooling.py"


rule sweep_table:
    input:
        unpack(sweep_table_inputs),
        code=code_of("sweep_table.py"),
    output:
        table=sweep_table("{sweep}"),
    log:
        f"{LOGS}/sweeps/{{sweep}}_table.log",
    wildcard_constraints:
        sweep=SWEEP_NAMES,
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        points=lambda wildcards: sweep_points(wildcards.sweep),
        reused=lambda wildcards: SWEEP_PLAN.scene_names(wildcards.sweep, reused=True),
        # The run files of its points that are paper scenes and record snapshots.
        runs=lambda wildcards: {
            scene: run_files(scene)
            for scene in sweep_reused_snapshots(wildcards.sweep)
        },
        thresholds=config["claims"],
        precision=lambda wildcards: config["sweeps"][wildcards.sweep].get(
            "precision", {}
        ),
        disks_per_cell=lambda wildcards: config["sweeps"][wildcards.sweep][
            "disks_per_cell"
        ],
    script:
        "../scripts/sweep_table.py"


rule sweeps:
    input:
        sweeps_checked(
            lambda: [
                *sweep_tables(),
                *sweep_figure_files(),
                CLAIMS_MAP,
                SWEEP_BENCHMARK,
            ]
        ),


# One figure per sweep and measure family: heat maps over (e, phi), or measures against N
# for a sweep over the system size (edmd.plots.sweeps).
rule sweep_map:
    input:
        table=sweep_table("{sweep}"),
        code=code_of("sweep_maps.py"),
    output:
        sweep_report_figure("{sweep}_{family}", "sweep_map"),
    log:
        f"{LOGS}/sweeps/{{sweep}}_{{family}}.log",
    wildcard_constraints:
        sweep=SWEEP_NAMES,
        family="|".join([*SWEEP_FAMILIES, "size"]),
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        kind=lambda wildcards: sweep_kind(wildcards.sweep),
        measures=lambda wildcards: sweep_families(wildcards.sweep)[wildcards.family],
        paper_scenes=SWEEP_PAPER_SCENES,
    script:
        "../scripts/sweep_maps.py"


rule sweep_summary:
    input:
        tables=sweep_tables(),
        code=code_of("sweep_summary.py"),
    output:
        claims_map=report(
            CLAIMS_MAP,
            caption="../report/claims_map.rst",
            category="Sweeps",
        ),
        stats=SWEEP_MECHANISM,
        figure=sweep_report_figure("mechanism", "sweep_mechanism"),
    log:
        f"{LOGS}/sweeps/summary.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        sweeps=list(SWEEP_PLAN.points),
        paper_scenes=SWEEP_PAPER_SCENES,
        sigmas=config["claims"]["sigmas"],
    script:
        "../scripts/sweep_summary.py"


# Where a sweep's time went: per job, the wall time (its benchmark: record) against the simulation
# and analysis time measured inside the job (timing.csv); the rest is per-job overhead.
rule sweep_benchmark:
    input:
        unpack(sweep_job_records),
        tables=sweep_tables(),
        code=code_of("sweep_benchmark.py"),
    output:
        SWEEP_BENCHMARK,
    log:
        f"{LOGS}/sweeps/benchmark.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=5,
        mem_mb=500,
    params:
        folder=SWEEPS,
    script:
        "../scripts/sweep_benchmark.py"


# The manuscript's section on the sweeps (paper/ms.tex inputs it; numbers from the tables).
rule sweep_paper:
    input:
        tables=sweep_tables(),
        stats=SWEEP_MECHANISM,
        code=code_of("sweep_paper.py"),
    output:
        SWEEP_SECTION,
    log:
        f"{LOGS}/paper/sweeps.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        sweeps=list(SWEEP_PLAN.points),
        figures=sweep_figure_names(),
        sigmas=config["claims"]["sigmas"],
    script:
        "../scripts/sweep_paper.py"
