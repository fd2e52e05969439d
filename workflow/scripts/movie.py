"""The movie of one run (rule movie): edmd.plots.movie from the movie scene's run file."""

from edmd.plots.movie import write_movie
from script_common import redirect_output, refusing_damaged_inputs

log = redirect_output(snakemake)
with refusing_damaged_inputs():
    write_movie(snakemake.input.run, snakemake.output[0], fps=snakemake.params.fps,
                dpi=snakemake.params.dpi, progress=log)
