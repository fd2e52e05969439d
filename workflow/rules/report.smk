# The landing page of the HTML report (snakemake --report results/report.html): what the
# reproduction found, written from the claims table (edmd.pipeline.story). The Snakefile's
# `report:` names the file this rule writes.

STORY = "results/report/story.rst"


rule story:
    input:
        claims=f"{TABLES}/claims.csv",
        code=code_of("story.py"),
    output:
        STORY,
    log:
        f"{LOGS}/story.log",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=5,
        mem_mb=500,
    params:
        scenes=scene_infos(list(SCENES)),
        readings=readings_params(),
        figures=[f"{name}.png" for name in FIGURE_NAMES],
    script:
        "../scripts/story.py"
