# The movies' scenes (config movies:, edmd.pipeline.scenes.movie_scenes); their rules are in
# workflow/rules/movies.smk.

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
    return [
        f"results/movies/{scene}.{ext}" for scene in MOVIES for ext in ("mp4", "html")
    ]
