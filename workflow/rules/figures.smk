# One rule per figure, each drawn by its function in edmd.pipeline.figures (through
# workflow/scripts/figure.py) into a PDF and a PNG; the PNG goes into the HTML report with
# the caption workflow/report/<figure>.rst. Restyling a figure redraws it alone.


rule fig1_box:
    input:
        code=code_of("figure.py"),
    output:
        report_figure("fig1_box", "fig1"),
    log:
        f"{LOGS}/figures/fig1_box.log",
    benchmark:
        benchmark_tsv("figures", "fig1_box")
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        box=config["figures"]["box"],
    script:
        "../scripts/figure.py"


use rule fig1_box as fig2_energy with:
    input:
        series=stage_arrays("dissipation", PAPER_SCENES),
        code=code_of("figure.py"),
    output:
        report_figure("fig2_energy", "fig2"),
    log:
        f"{LOGS}/figures/fig2_energy.log",
    benchmark:
        benchmark_tsv("figures", "fig2_energy")
    params:
        scenes=scene_infos(PAPER_SCENES),


use rule fig1_box as fig3_scaled_energy with:
    input:
        series=stage_arrays("dissipation", PAPER_SCENES),
        code=code_of("figure.py"),
    output:
        report_figure("fig3_scaled_energy", "fig3"),
    log:
        f"{LOGS}/figures/fig3_scaled_energy.log",
    benchmark:
        benchmark_tsv("figures", "fig3_scaled_energy")
    params:
        scenes=scene_infos(PAPER_SCENES),


use rule fig1_box as fig4_spectrum with:
    input:
        spectra=stage_arrays("energy_spectrum", SPECTRUM_SCENES),
        code=code_of("figure.py"),
    output:
        report_figure("fig4_spectrum", "fig4"),
    log:
        f"{LOGS}/figures/fig4_spectrum.log",
    benchmark:
        benchmark_tsv("figures", "fig4_spectrum")
    params:
        scenes=scene_infos(SPECTRUM_SCENES),


use rule fig1_box as fig5_pdf with:
    input:
        pdfs=stage_arrays("velocity_pdf", SNAPSHOT_SCENES),
        code=code_of("figure.py"),
    output:
        report_figure("fig5_pdf", "fig5"),
    log:
        f"{LOGS}/figures/fig5_pdf.log",
    benchmark:
        benchmark_tsv("figures", "fig5_pdf")
    params:
        scenes=scene_infos(SNAPSHOT_SCENES),
        readings=readings_params(),


use rule fig1_box as fig6_displacement with:
    input:
        fields=stage_arrays("displacement_field", SNAPSHOT_SCENES),
        code=code_of("figure.py"),
    output:
        report_figure("fig6_displacement", "fig6"),
    log:
        f"{LOGS}/figures/fig6_displacement.log",
    benchmark:
        benchmark_tsv("figures", "fig6_displacement")
    params:
        scenes=scene_infos(SNAPSHOT_SCENES),
        readings=readings_params(),


use rule fig1_box as fig7_billiard with:
    output:
        report_figure("fig7_billiard", "fig7"),
    log:
        f"{LOGS}/figures/fig7_billiard.log",
    benchmark:
        benchmark_tsv("figures", "fig7_billiard")
    params:
        billiard=config["figures"]["billiard"],


use rule fig1_box as figS1_lorentzian with:
    input:
        spectra=stage_arrays("single_disk_spectrum", TRACE_SCENES),
        code=code_of("figure.py"),
    output:
        report_figure("figS1_lorentzian", "figS1"),
    log:
        f"{LOGS}/figures/figS1_lorentzian.log",
    benchmark:
        benchmark_tsv("figures", "figS1_lorentzian")
    params:
        scenes=scene_infos(TRACE_SCENES),
        readings=readings_params(),


use rule fig1_box as figS2_rotation with:
    input:
        series=stage_arrays("dissipation", FIGS2_ENERGY_SCENES),
        spectra=stage_arrays("energy_spectrum", FIGS2_ENERGY_SCENES),
        pdfs=stage_arrays("velocity_pdf", FIGS2_SNAPSHOT_SCENES),
        eddies=stage_table("displacement"),
        code=code_of("figure.py"),
    output:
        report_figure("figS2_rotation", "figS2"),
    log:
        f"{LOGS}/figures/figS2_rotation.log",
    benchmark:
        benchmark_tsv("figures", "figS2_rotation")
    params:
        energy_scenes=scene_infos(FIGS2_ENERGY_SCENES),
        snapshot_scenes=scene_infos(FIGS2_SNAPSHOT_SCENES),
        readings=readings_params(),
