# The exploration notebook, executed so CI proves it still runs (`snakemake notebooks`).
# The executed copy is the notebook rule's log (results/notebooks/explore_run.ipynb, the
# name the README gives it); explore_run.txt is its declared output.
# Not in the default target: it starts a Jupyter kernel, and what it shows is in the figures.


rule explore_run:
    input:
        run=run_files(PAPER_SCENES[0])[0],
        series=analysis_file(PAPER_SCENES[0], "energy.npz"),
        code=code_of("../notebooks/explore_run.py.ipynb"),
    output:
        summary=f"{NOTEBOOKS}/explore_run.txt",
    log:
        notebook=f"{NOTEBOOKS}/explore_run.ipynb",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        scene=scene_info(PAPER_SCENES[0]),
    notebook:
        "../notebooks/explore_run.py.ipynb"


rule notebooks:
    input:
        rules.explore_run.output,
