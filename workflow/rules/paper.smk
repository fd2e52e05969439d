# The reproduction manuscript: `snakemake --cores 2 paper` builds results/paper/ms.pdf from
# paper/ms.tex (not in the default target; needs latexmk and texlive, see .ci/paper.sh).
# Every number in the text comes from results/ through the macros paper_numbers generates.


rule paper_numbers:
    input:
        **{table: stage_table(table) for table in STAGE_TABLES},
        claims=f"{TABLES}/claims.csv",
        code=code_of("paper_numbers.py"),
    output:
        numbers=f"{PAPER}/numbers.tex",
        claims=f"{PAPER}/claims_table.tex",
        verdicts=f"{PAPER}/verdicts.tex",
    log:
        f"{LOGS}/paper/numbers.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        scenes=scene_infos(list(SCENES)),
        specs={scene: run_spec(scene) for scene in SCENES},
        readings=readings_params(),
        analysis=ANALYSIS,
        figures=config["figures"],
        thresholds=config["claims"],
    script:
        "../scripts/paper_numbers.py"


rule paper:
    input:
        tex="paper/ms.tex",
        generated=rules.paper_numbers.output,
        figures=all_figures(),
        # The section on the sweeps (workflow/rules/sweeps.smk).
        sweeps=sweeps_checked(lambda: [SWEEP_SECTION, *sweep_figure_files()]),
    output:
        f"{PAPER}/ms.pdf",
    log:
        f"{LOGS}/paper/latexmk.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        outdir=lambda wildcards, output: os.path.dirname(output[0]),
    # Fixed dates in the PDF (SOURCE_DATE_EPOCH): the same inputs give the same file.
    shell:
        "SOURCE_DATE_EPOCH=0 FORCE_SOURCE_DATE=1 latexmk -pdf -interaction=nonstopmode "
        '-halt-on-error -cd -outdir="$PWD/{params.outdir}" {input.tex} > {log} 2>&1'
