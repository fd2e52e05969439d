# Timings. Every simulate job writes a benchmark TSV (rule simulate); `snakemake benchmarks`
# collects them into one table. Placeholder: the cold/warm full-rebuild timing of issue 3
# (results/benchmarks/pipeline.csv) is still measured by hand, see the closing note.


rule benchmarks:
    input:
        lambda wildcards: [
            f"results/benchmarks/simulate/{scene}/{batch_name(b)}.tsv"
            for scene in SCENES
            for b in seed_batches(scene)
        ],
    output:
        "results/benchmarks/simulate.csv",
    log:
        f"{LOGS}/benchmarks.log",
    conda:
        "../envs/edmd.yaml"
    script:
        "../scripts/collect_benchmarks.py"
