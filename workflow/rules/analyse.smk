# One job per analysis stage, looping over the scenes that stage serves (measured: a job costs
# about a second of start-up and imports, so one job per scene per stage would dominate a
# rebuild). Each stage writes one small file per scene and a summary table, one row per scene.


rule dissipation:
    input:
        unpack(runs_of(ANALYSED_ENERGY_SCENES)),
        code=code_of("dissipation.py"),
    output:
        series=expand(
            analysis_file("{scene}", "energy.npz"), scene=ANALYSED_ENERGY_SCENES
        ),
        runs=expand(
            analysis_file("{scene}", "dissipation.csv"), scene=ANALYSED_ENERGY_SCENES
        ),
        table=f"{TABLES}/dissipation.csv",
        usage=benchmark_tsv("dissipation"),
    log:
        f"{LOGS}/analyse/dissipation.log",
    priority: PRIORITY["dissipation"]
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        scenes=scene_infos(ANALYSED_ENERGY_SCENES),
        runs=run_files(ANALYSED_ENERGY_SCENES),
        run_batches=run_batches(ANALYSED_ENERGY_SCENES),
        windows=ANALYSIS["dissipation"]["windows"],
    script:
        "../scripts/dissipation.py"


rule energy_spectrum:
    input:
        series=expand(
            analysis_file("{scene}", "energy.npz"), scene=ANALYSED_SPECTRUM_SCENES
        ),
        code=code_of("energy_spectrum.py"),
    output:
        spectra=expand(
            analysis_file("{scene}", "spectrum.npz"), scene=ANALYSED_SPECTRUM_SCENES
        ),
        table=f"{TABLES}/spectra.csv",
        usage=benchmark_tsv("energy_spectrum"),
    log:
        f"{LOGS}/analyse/energy_spectrum.log",
    priority: PRIORITY["energy_spectrum"]
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        scenes=scene_infos(ANALYSED_SPECTRUM_SCENES),
        sample_every=ANALYSIS["spectrum"]["sample_every"],
        window=ANALYSIS["spectrum"]["window"],
        fit_bins=ANALYSIS["spectrum"]["fit_bins"],
        null_repeats=ANALYSIS["spectrum"]["null_repeats"],
        null_windows=ANALYSIS["spectrum"]["null_windows"],
    script:
        "../scripts/energy_spectrum.py"


rule velocity_pdf:
    input:
        unpack(runs_of(ANALYSED_SNAPSHOT_SCENES)),
        series=expand(
            analysis_file("{scene}", "energy.npz"), scene=ANALYSED_SNAPSHOT_SCENES
        ),
        code=code_of("velocity_pdf.py"),
    output:
        pdfs=expand(analysis_file("{scene}", "pdf.npz"), scene=ANALYSED_SNAPSHOT_SCENES),
        table=f"{TABLES}/pdf.csv",
        usage=benchmark_tsv("velocity_pdf"),
    log:
        f"{LOGS}/analyse/velocity_pdf.log",
    priority: PRIORITY["velocity_pdf"]
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        scenes=scene_infos(ANALYSED_SNAPSHOT_SCENES),
        runs=run_files(ANALYSED_SNAPSHOT_SCENES),
        run_batches=run_batches(ANALYSED_SNAPSHOT_SCENES),
        bins=ANALYSIS["pdf"]["bins"],
        range=ANALYSIS["pdf"]["range"],
    script:
        "../scripts/velocity_pdf.py"


rule displacement_field:
    input:
        unpack(runs_of(ANALYSED_SNAPSHOT_SCENES)),
        code=code_of("displacement_field.py"),
    output:
        fields=expand(
            analysis_file("{scene}", "displacement.npz"),
            scene=ANALYSED_SNAPSHOT_SCENES,
        ),
        table=f"{TABLES}/displacement.csv",
        usage=benchmark_tsv("displacement_field"),
    log:
        f"{LOGS}/analyse/displacement_field.log",
    priority: PRIORITY["displacement_field"]
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        scenes=scene_infos(ANALYSED_SNAPSHOT_SCENES),
        runs=run_files(ANALYSED_SNAPSHOT_SCENES),
        run_batches=run_batches(ANALYSED_SNAPSHOT_SCENES),
        lag_snapshots=ANALYSIS["displacement"]["lag_snapshots"],
        grid=ANALYSIS["displacement"]["grid"],
        shuffles=ANALYSIS["displacement"]["shuffles"],
        levels=ANALYSIS["displacement"]["levels"],
    script:
        "../scripts/displacement_field.py"


rule single_disk_spectrum:
    input:
        unpack(runs_of(ANALYSED_TRACE_SCENES)),
        series=expand(
            analysis_file("{scene}", "energy.npz"), scene=ANALYSED_TRACE_SCENES
        ),
        code=code_of("single_disk_spectrum.py"),
    output:
        spectra=expand(
            analysis_file("{scene}", "lorentzian.npz"), scene=ANALYSED_TRACE_SCENES
        ),
        table=f"{TABLES}/lorentzian.csv",
        usage=benchmark_tsv("single_disk_spectrum"),
    log:
        f"{LOGS}/analyse/single_disk_spectrum.log",
    priority: PRIORITY["single_disk_spectrum"]
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        scenes=scene_infos(ANALYSED_TRACE_SCENES),
        runs=run_files(ANALYSED_TRACE_SCENES),
        run_batches=run_batches(ANALYSED_TRACE_SCENES),
        segment=ANALYSIS["lorentzian"]["segment"],
    script:
        "../scripts/single_disk_spectrum.py"
