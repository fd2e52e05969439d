# Benchmarks: `snakemake --cores 2 benchmarks` writes under results/benchmarks/ a CSV
# and a figure (PDF, PNG) per item of "Run time against error", plus the stress runs.
# The physics parameters come from each reading's paper scene in the config; the benchmark
# sizes are below (the config schema has no benchmarks section).

BENCH_CONFIG = dict(
    estimators=dict(
        seeds=48,
        first_seed=1000,
        lengths=[2560, 5120, 10240, 20480, 40960, 81920],
        runs=[1, 2, 4, 8, 10, 16, 24],
        subsets=200,
        snapshot_every=256,
        segment_points=1024,
        paper_length=10240,
        paper_runs=10,
    ),
    accuracy=dict(
        seeds=8,
        first_seed=1,
        collisions=30000,
        record_every=50,
        brute_force_seeds=2,
        brute_force_collisions=12000,
        threshold=1e-6,
        perturbation=1e-12,
        fit_lo=1e-10,
        fit_hi=1e-4,
    ),
    engine=dict(
        n_values=[64, 256, 4096, 65536, 1_000_000],
        area_fractions=[0.05, 0.2, 0.39, 0.55, 0.72],
        queue_n=[256, 65536, 1_000_000],
        queues=["tree", "heap"],
        brute_force_collisions=300,
    ),
    # Old code against new (bench_neighbours): elastic periodic states run on from the
    # lattice (`melt` collisions per disk; at area fraction 0.72 the lattice stays a
    # crystal) and the paper's walled inelastic box; then `timed` collisions per disk.
    neighbours=dict(
        baseline="a78f850",
        n_values=[256, 4096, 65536, 1_000_000],
        area_fractions=[0.02, 0.05, 0.45, 0.72],
        rounds=3,
        melt={256: 50, 4096: 10, 65536: 3, 1_000_000: 1.5},
        timed={256: 2000, 4096: 200, 65536: 12, 1_000_000: 1},
    ),
    stress=dict(
        long=dict(collisions=100_000_000, chunks=100, budget_mb=1000, lx=None, ly=None),
        large=dict(collisions=20_000_000, chunks=10, budget_mb=1500, lx=1000, ly=1000),
    ),
)


# Per reading: the RunSpec fields of its paper scene and the scene's transient.
BENCH_SCENES = {
    reading: dict(
        spec=run_spec(pair["paper"]), transient=SCENES[pair["paper"]]["transient"]
    )
    for reading, pair in READINGS.items()
}
# Stress runs: the paper scene of the tight reading (or the first), resized, observers off.
STRESS_SCENE = READINGS.get("tight", next(iter(READINGS.values())))["paper"]
STRESS_SPECS = {
    kind: dict(
        run_spec(STRESS_SCENE),
        collisions=size["collisions"],
        log_energy_stride=max(1, size["collisions"] // 10000),
        snapshot_every=0,
        snapshot_start=0,
        trace_every=0,
        trace_start=0,
        trace_disks=[],
        **({"lx": size["lx"], "ly": size["ly"]} if size["lx"] else {}),
    )
    for kind, size in BENCH_CONFIG["stress"].items()
}


rule bench_estimators:
    input:
        code_of("bench_estimators.py"),
    output:
        table=f"{BENCH}/estimators.csv",
        figure=multiext(f"{BENCH}/estimators", ".pdf", ".png"),
    log:
        f"{LOGS}/benchmarks/estimators.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=60,
        mem_mb=4000,
    params:
        **BENCH_CONFIG["estimators"],
        scenes=BENCH_SCENES,
        sample_every=ANALYSIS["spectrum"]["sample_every"],
        window=ANALYSIS["spectrum"]["window"],
        fit_bins=ANALYSIS["spectrum"]["fit_bins"],
    script:
        "../scripts/bench_estimators.py"


rule bench_accuracy:
    input:
        code_of("bench_accuracy.py"),
    output:
        runs=f"{BENCH}/accuracy/{{reading}}_runs.csv",
        records=f"{BENCH}/accuracy/{{reading}}_deviation.csv",
    log:
        f"{LOGS}/benchmarks/accuracy_{{reading}}.log",
    wildcard_constraints:
        reading="|".join(READINGS),
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=60,
        mem_mb=4000,
    params:
        **BENCH_CONFIG["accuracy"],
        reading=lambda wildcards: wildcards.reading,
        spec=lambda wildcards: BENCH_SCENES[wildcards.reading]["spec"],
    script:
        "../scripts/bench_accuracy.py"


rule bench_accuracy_summary:
    input:
        runs=expand(f"{BENCH}/accuracy/{{reading}}_runs.csv", reading=READINGS),
        records=expand(f"{BENCH}/accuracy/{{reading}}_deviation.csv", reading=READINGS),
        code=code_of("bench_accuracy_summary.py"),
    output:
        table=f"{BENCH}/accuracy.csv",
        figure=multiext(f"{BENCH}/accuracy", ".pdf", ".png"),
    log:
        f"{LOGS}/benchmarks/accuracy.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    script:
        "../scripts/bench_accuracy_summary.py"


rule bench_engine:
    input:
        code_of("bench_engine.py"),
    output:
        table=f"{BENCH}/engine.csv",
        figure=multiext(f"{BENCH}/engine", ".pdf", ".png"),
    log:
        f"{LOGS}/benchmarks/engine.log",
    conda:
        "../envs/edmd.yaml"
    threads: 1
    resources:
        runtime=60,
        mem_mb=4000,
    params:
        **BENCH_CONFIG["engine"],
    script:
        "../scripts/bench_engine.py"


rule bench_neighbours:
    input:
        code_of("bench_neighbours.py"),
        worker="src/edmd/benchmarks/ab_worker.py",  # run as a script, not imported
    output:
        table=f"{BENCH}/neighbour_search.csv",
        markdown=f"{BENCH}/neighbour_search.md",
    log:
        f"{LOGS}/benchmarks/neighbour_search.log",
    conda:
        "../envs/edmd.yaml"
    threads: 1
    resources:
        runtime=120,
        mem_mb=6000,
    params:
        **BENCH_CONFIG["neighbours"],
    script:
        "../scripts/bench_neighbours.py"


rule bench_stress:
    input:
        code_of("bench_stress.py"),
    output:
        table=f"{BENCH}/stress_{{kind}}.csv",
        summary=f"{BENCH}/stress_{{kind}}_summary.csv",
        figure=multiext(f"{BENCH}/stress_{{kind}}", ".pdf", ".png"),
    log:
        f"{LOGS}/benchmarks/stress_{{kind}}.log",
    wildcard_constraints:
        kind="long|large",
    conda:
        "../envs/edmd.yaml"
    resources:
        mem_mb=lambda wildcards: BENCH_CONFIG["stress"][wildcards.kind]["budget_mb"],
        runtime=30,
    params:
        kind=lambda wildcards: wildcards.kind,
        spec=lambda wildcards: STRESS_SPECS[wildcards.kind],
        chunks=lambda wildcards: BENCH_CONFIG["stress"][wildcards.kind]["chunks"],
        budget_mb=lambda wildcards: BENCH_CONFIG["stress"][wildcards.kind]["budget_mb"],
    script:
        "../scripts/bench_stress.py"


# Every job of the default target records itself (Snakemake's benchmark: directive, under
# results/benchmarks/jobs/<stage>/, the figures' under jobs/figures/); this rule collects
# exactly those of the current DAG: {TSV: (rule, job)}.
RULE_TIME_FILES = (
    {
        benchmark_tsv("simulate", f"{scene}/seed{seed}"): (
            "simulate",
            f"{scene}/seed{seed}",
        )
        for scene in SCENES
        for seed in scene_seeds(scene)
    }
    | {
        benchmark_tsv(stage, scene): (stage, scene)
        for stage, scenes in STAGE_SCENES.items()
        for scene in scenes
    }
    | {benchmark_tsv("table", table): ("table", table) for table in STAGE_TABLES}
    | {benchmark_tsv("figures", name): (name, name) for name in FIGURE_NAMES}
    | {benchmark_tsv("claims", "claims"): ("claims", "claims")}
)


rule bench_rule_times:
    input:
        tsv=list(RULE_TIME_FILES),
        # The whole default target: its rules leave their TSVs under results/benchmarks/.
        pipeline=[*all_figures(), f"{TABLES}/claims.csv"],
        code=code_of("bench_rule_times.py"),
    output:
        table=f"{BENCH}/rule_times.csv",
        figure=multiext(f"{BENCH}/rule_times", ".pdf", ".png"),
    log:
        f"{LOGS}/benchmarks/rule_times.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        jobs=list(RULE_TIME_FILES.values()),
    script:
        "../scripts/bench_rule_times.py"


# The headline numbers as one Markdown page (the README points here): from the CSVs above,
# so no measured number is typed by hand.
rule bench_summary:
    input:
        engine=f"{BENCH}/engine.csv",
        neighbours=f"{BENCH}/neighbour_search.csv",
        accuracy=f"{BENCH}/accuracy.csv",
        estimators=f"{BENCH}/estimators.csv",
        stress=expand(f"{BENCH}/stress_{{kind}}_summary.csv", kind=["long", "large"]),
        code=code_of("bench_summary.py"),
    output:
        f"{BENCH}/summary.md",
    log:
        f"{LOGS}/benchmarks/summary.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=500,
    params:
        kinds=["long", "large"],
        paper_length=BENCH_CONFIG["estimators"]["paper_length"],
        paper_runs=BENCH_CONFIG["estimators"]["paper_runs"],
    script:
        "../scripts/bench_summary.py"


rule benchmarks:
    input:
        f"{BENCH}/summary.md",
        f"{BENCH}/estimators.csv",
        f"{BENCH}/accuracy.csv",
        f"{BENCH}/engine.csv",
        f"{BENCH}/neighbour_search.csv",
        f"{BENCH}/neighbour_search.md",
        f"{BENCH}/rule_times.csv",
        expand(f"{BENCH}/stress_{{kind}}_summary.csv", kind=["long", "large"]),
