# The reproduction manuscript (`snakemake --cores 2 paper`; not in the default target).
# Placeholder: paper/ms.tex is not written yet; the numbers it will use are generated here
# as LaTeX macros so no number is typed by hand.


rule paper_numbers:
    input:
        claims=f"{TABLES}/claims.csv",
        dissipation=f"{TABLES}/dissipation.csv",
    output:
        "results/paper/numbers.tex",
    log:
        f"{LOGS}/paper/numbers.log",
    conda:
        "../envs/edmd.yaml"
    script:
        "../scripts/paper_numbers.py"


rule paper:
    input:
        tex="paper/ms.tex",
        numbers=rules.paper_numbers.output,
        figures=all_figures(),
        claims=f"{TABLES}/claims.md",
    output:
        "paper/ms.pdf",
    log:
        f"{LOGS}/paper/latexmk.log",
    conda:
        "../envs/edmd.yaml"
    shell:
        "latexmk -pdf -interaction=nonstopmode -cd {input.tex} > {log} 2>&1"
