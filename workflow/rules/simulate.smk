# Simulation jobs (config seeds_per_job seeds of one scene make a batch, one run folder).
# batches_per_job: 1 gives one job per batch, rule `simulate` (the cluster layout: with
# seeds_per_job: 1 an ensemble fans out, one job per seed). Larger values run several batches,
# across scenes in config order, one after another in one job, rules simulate_1, simulate_2,
# ...: a local rebuild pays the imports and the JIT once per job, not once per batch. A job
# runs its seeds on config threads_per_job cores (forked workers, edmd.workers), at most one
# per seed: a job of one seed (the cluster layout) asks for one core.

if config["batches_per_job"] == 1:

    rule simulate:
        input:
            code_of("simulate.py"),
        output:
            runs=directory(f"{RUNS}/{{scene}}/{{batch}}"),
            usage=benchmark_tsv("simulate", "{scene}/{batch}"),
        log:
            f"{LOGS}/simulate/{{scene}}/{{batch}}.log",
        wildcard_constraints:
            scene="[A-Za-z][A-Za-z0-9_]*",
            batch=r"seeds\d+-\d+",
        priority: PRIORITY["simulate"]
        conda:
            "../envs/edmd.yaml"
        threads: min(config["threads_per_job"], config["seeds_per_job"])
        resources:
            # Minutes: 10 plus the batch at a pessimistic 2e6 collisions per minute
            # (measured about 1.5e7 for N = 256); scale it per cluster with
            # --set-resources (docs/cluster.md).
            runtime=lambda wildcards: simulate_runtime(
                [(wildcards.scene, wildcards.batch)]
            ),
            mem_mb=1000,
        params:
            # One entry per batch: its scene's run description, seeds and run files.
            batches=lambda wildcards: [simulate_batch(wildcards.scene, wildcards.batch)],
        script:
            "../scripts/simulate.py"

else:

    for job, batches in simulate_jobs().items():

        rule:
            name:
                job
            input:
                code_of("simulate.py"),
            output:
                runs=[directory(f"{RUNS}/{scene}/{batch}") for scene, batch in batches],
                usage=benchmark_tsv("simulate", job),
            log:
                f"{LOGS}/simulate/{job}.log",
            priority: PRIORITY["simulate"]
            conda:
                "../envs/edmd.yaml"
            threads: min(config["threads_per_job"], seeds_of(batches))
            resources:
                runtime=simulate_runtime(batches),
                mem_mb=1000,
            params:
                batches=[simulate_batch(scene, batch) for scene, batch in batches],
            script:
                "../scripts/simulate.py"
