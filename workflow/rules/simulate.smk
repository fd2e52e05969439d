# One job per seed of a scene: every run file is an output of its own, so Snakemake itself
# sees a missing one and regenerates it. On a cluster the SLURM profile groups several
# seeds into one submitted job (profiles/slurm, group-components).


rule simulate:
    input:
        code_of("simulate.py"),
    output:
        run_file("{scene}", "{seed}"),
    log:
        f"{LOGS}/simulate/{{scene}}/seed{{seed}}.log",
    benchmark:
        benchmark_tsv("simulate", "{scene}/seed{seed}")
    wildcard_constraints:
        scene="[A-Za-z][A-Za-z0-9_]*",
        seed=r"\d+",
    conda:
        "../envs/edmd.yaml"
    resources:
        # Minutes: 10 plus the run at a pessimistic 2e6 collisions per minute (measured
        # about 1.5e7 for N = 256); scale it per cluster with --set-resources
        # (docs/cluster.md).
        runtime=lambda wildcards: 10
        + run_spec(wildcards.scene)["collisions"] // 2_000_000,
        mem_mb=1000,
    params:
        spec=lambda wildcards: run_spec(wildcards.scene),
    script:
        "../scripts/simulate.py"
