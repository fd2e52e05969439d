# Movies of runs (`snakemake --cores 2 movies`, not in the default target): one seed of the
# paper scene and of the elastic control of each reading, and of its first rotating scene,
# from movie scenes that record a snapshot every movies.every_per_disk collisions per disk
# (edmd.pipeline.scenes.movie_scenes: derived like the controls, so an edited paper scene
# moves its movie too). Drawn by edmd.plots.movie; played in the HTML report under "Movies".

from edmd.pipeline.config import check_scene

MOVIE_ERROR = None
try:
    MOVIE_SCENES.update(
        scene_keys.movie_scenes(SCENES, READINGS, config["movies"]["every_per_disk"])
    )
    for _name, _scene in MOVIE_SCENES.items():
        check_scene(
            _name,
            _scene,
            os.path.join(workflow.current_basedir, "../schemas/config.schema.yaml"),
            ANALYSIS,
        )
except ConfigError as err:
    # Like a bad sweep: it stops only the movies target.
    MOVIE_ERROR = f"Config error: movies: {err}"
MOVIES = {name.removeprefix("movie_"): name for name in MOVIE_SCENES}


def movie_files():
    if MOVIE_ERROR:
        raise WorkflowError(MOVIE_ERROR)
    return [f"results/movies/{scene}.{ext}" for scene in MOVIES for ext in ("mp4", "html")]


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
