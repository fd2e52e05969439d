# Movies of runs (`snakemake --cores 2 movies`, not in the default target): one seed of the
# paper scene and of the elastic control of each reading, and of its first rotating scene,
# from movie scenes that record a snapshot every movies.every_per_disk collisions per disk
# (edmd.pipeline.scenes.movie_scenes: derived like the controls, so an edited paper scene
# moves its movie too). Drawn by edmd.plots.movie; played in the HTML report under "Movies".


rule movie:
    input:
        run=lambda wildcards: run_files(MOVIES[wildcards.scene])[0],
        code=code_of("movie.py"),
    output:
        mp4="results/movies/{scene}.mp4",
        # The report shows HTML in place (an MP4 only as a download): a page that plays it.
        page=report(
            "results/movies/{scene}.html",
            caption="../report/movie.rst",
            category="Movies",
            labels={"scene": "{scene}"},
        ),
    log:
        f"{LOGS}/movies/{{scene}}.log",
    benchmark:
        benchmark_tsv("movie", "{scene}")
    wildcard_constraints:
        scene="|".join(MOVIES) or "(?!)",
    conda:
        "../envs/edmd.yaml"
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        info=lambda wildcards: scene_info(MOVIES[wildcards.scene]),
        fps=config["movies"]["fps"],
        dpi=config["movies"]["dpi"],
    script:
        "../scripts/movie.py"


rule movies:
    input:
        lambda wildcards: movie_files(),
