# One job per analysis stage and scene: editing one scene reruns only its own analyses (and
# what reads them). Each stage is one package function (edmd.pipeline.stages, also called by
# the sweep jobs), run by workflow/scripts/stage.py; it writes the scene's arrays (.npz) and
# its row of the stage's table, which rule `table` gathers over the scenes.


rule dissipation:
    input:
        runs=lambda wildcards: run_files(wildcards.scene),
        code=code_of("stage.py"),
    output:
        series=stage_array("dissipation", "{scene}"),
        runs=analysis_file("{scene}", "dissipation_runs.csv"),
        row=analysis_file("{scene}", "dissipation.csv"),
    log:
        f"{LOGS}/dissipation/{{scene}}.log",
    benchmark:
        benchmark_tsv("dissipation", "{scene}")
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        **stage_params(windows=ANALYSIS["dissipation"]["windows"]),
    script:
        "../scripts/stage.py"


rule energy_spectrum:
    input:
        series=stage_array("dissipation", "{scene}"),
        code=code_of("stage.py"),
    output:
        spectrum=stage_array("energy_spectrum", "{scene}"),
        row=analysis_file("{scene}", "spectra.csv"),
    log:
        f"{LOGS}/energy_spectrum/{{scene}}.log",
    benchmark:
        benchmark_tsv("energy_spectrum", "{scene}")
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        **stage_params(**ANALYSIS["spectrum"]),
    script:
        "../scripts/stage.py"


rule velocity_pdf:
    input:
        runs=lambda wildcards: run_files(wildcards.scene),
        series=stage_array("dissipation", "{scene}"),
        code=code_of("stage.py"),
    output:
        pdf=stage_array("velocity_pdf", "{scene}"),
        row=analysis_file("{scene}", "pdf.csv"),
    log:
        f"{LOGS}/velocity_pdf/{{scene}}.log",
    benchmark:
        benchmark_tsv("velocity_pdf", "{scene}")
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        **stage_params(**ANALYSIS["pdf"]),
    script:
        "../scripts/stage.py"


rule displacement_field:
    input:
        runs=lambda wildcards: run_files(wildcards.scene),
        code=code_of("stage.py"),
    output:
        field=stage_array("displacement_field", "{scene}"),
        row=analysis_file("{scene}", "displacement.csv"),
    log:
        f"{LOGS}/displacement_field/{{scene}}.log",
    benchmark:
        benchmark_tsv("displacement_field", "{scene}")
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        **stage_params(**ANALYSIS["displacement"]),
    script:
        "../scripts/stage.py"


rule single_disk_spectrum:
    input:
        runs=lambda wildcards: run_files(wildcards.scene),
        series=stage_array("dissipation", "{scene}"),
        code=code_of("stage.py"),
    output:
        spectrum=stage_array("single_disk_spectrum", "{scene}"),
        row=analysis_file("{scene}", "lorentzian.csv"),
    log:
        f"{LOGS}/single_disk_spectrum/{{scene}}.log",
    benchmark:
        benchmark_tsv("single_disk_spectrum", "{scene}")
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        **stage_params(**ANALYSIS["lorentzian"]),
    script:
        "../scripts/stage.py"


# A stage's table: one row per scene it serves, in config order.
rule table:
    input:
        lambda wildcards: [
            analysis_file(scene, f"{wildcards.table}.csv")
            for scene in STAGE_SCENES[STAGE_TABLES[wildcards.table]]
        ],
        code=code_of("table.py"),
    output:
        stage_table("{table}"),
    log:
        f"{LOGS}/table/{{table}}.log",
    benchmark:
        benchmark_tsv("table", "{table}")
    wildcard_constraints:
        table="|".join(STAGE_TABLES),
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=5,
        mem_mb=500,
    params:
        scenes=lambda wildcards: STAGE_SCENES[STAGE_TABLES[wildcards.table]],
    script:
        "../scripts/table.py"
