# The claims table: one row per claim of the paper and geometry reading, with a verdict
# computed from the analysis tables and the thresholds in config (claims:).


rule claims:
    input:
        **{table: stage_table(table) for table in STAGE_TABLES},
        code=code_of("claims.py"),
    output:
        csv=report(
            f"{TABLES}/claims.csv",
            caption="../report/claims.rst",
            category="Claims",
        ),
        md=f"{TABLES}/claims.md",
    log:
        f"{LOGS}/claims.log",
    benchmark:
        benchmark_tsv("claims", "claims")
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        readings=readings_params(),
        scenes=scene_infos(list(SCENES)),
        thresholds=config["claims"],
    script:
        "../scripts/claims.py"
