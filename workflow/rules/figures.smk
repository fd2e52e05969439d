# One job per figure; each asks only for the analysis files of the scenes it shows.
# Restyling a figure reruns that figure alone, never a simulation.


rule fig1_box:
    input:
        code=PLOTS_SRC + package_files("geometry.py", "model.py"),
    output:
        report_figure("fig1_box", "fig1"),
    log:
        f"{LOGS}/figures/fig1_box.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        box=config["figures"]["box"],
    script:
        "../scripts/fig1_box.py"


rule fig2_energy:
    input:
        series=expand(analysis_file("{scene}", "energy.npz"), scene=PAPER_SCENES),
        code=PLOTS_SRC,
    output:
        report_figure("fig2_energy", "fig2"),
    log:
        f"{LOGS}/figures/fig2_energy.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        scenes=scene_infos(PAPER_SCENES),
    script:
        "../scripts/fig2_energy.py"


rule fig3_scaled_energy:
    input:
        series=expand(analysis_file("{scene}", "energy.npz"), scene=PAPER_SCENES),
        code=PLOTS_SRC,
    output:
        report_figure("fig3_scaled_energy", "fig3"),
    log:
        f"{LOGS}/figures/fig3_scaled_energy.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        scenes=scene_infos(PAPER_SCENES),
    script:
        "../scripts/fig3_scaled_energy.py"


rule fig4_spectrum:
    input:
        spectra=expand(analysis_file("{scene}", "spectrum.npz"), scene=SPECTRUM_SCENES),
        code=PLOTS_SRC,
    output:
        report_figure("fig4_spectrum", "fig4"),
    log:
        f"{LOGS}/figures/fig4_spectrum.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        scenes=scene_infos(SPECTRUM_SCENES),
    script:
        "../scripts/fig4_spectrum.py"


rule fig5_pdf:
    input:
        pdfs=expand(analysis_file("{scene}", "pdf.npz"), scene=SNAPSHOT_SCENES),
        code=PLOTS_SRC,
    output:
        report_figure("fig5_pdf", "fig5"),
    log:
        f"{LOGS}/figures/fig5_pdf.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        scenes=scene_infos(SNAPSHOT_SCENES),
        readings=readings_params(),
    script:
        "../scripts/fig5_pdf.py"


rule fig6_displacement:
    input:
        fields=expand(
            analysis_file("{scene}", "displacement.npz"), scene=SNAPSHOT_SCENES
        ),
        code=PLOTS_SRC,
    output:
        report_figure("fig6_displacement", "fig6"),
    log:
        f"{LOGS}/figures/fig6_displacement.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        scenes=scene_infos(SNAPSHOT_SCENES),
        readings=readings_params(),
    script:
        "../scripts/fig6_displacement.py"


rule fig7_billiard:
    input:
        code=PLOTS_SRC + package_files("analysis/billiard.py"),
    output:
        report_figure("fig7_billiard", "fig7"),
    log:
        f"{LOGS}/figures/fig7_billiard.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        billiard=config["figures"]["billiard"],
    script:
        "../scripts/fig7_billiard.py"


rule figS1_lorentzian:
    input:
        spectra=expand(analysis_file("{scene}", "lorentzian.npz"), scene=TRACE_SCENES),
        code=PLOTS_SRC,
    output:
        report_figure("figS1_lorentzian", "figS1"),
    log:
        f"{LOGS}/figures/figS1_lorentzian.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        scenes=scene_infos(TRACE_SCENES),
        readings=readings_params(),
    script:
        "../scripts/figS1_lorentzian.py"
