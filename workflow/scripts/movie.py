"""The movie of one run (rule movie): edmd.plots.movie from the movie scene's run file, and a
page that plays it (the HTML report shows a page in place)."""

import base64
import html

from edmd.pipeline.files import atomic_write
from edmd.plots.movie import write_movie
from script_common import redirect_output, refusing_damaged_inputs

log = redirect_output(snakemake)
out = snakemake.output
with refusing_damaged_inputs():
    write_movie(snakemake.input.run, out.mp4, fps=snakemake.params.fps,
                dpi=snakemake.params.dpi, progress=log)
with open(out.mp4, "rb") as f:
    video = base64.b64encode(f.read()).decode()
title = html.escape(f"Movie of scene {snakemake.wildcards.scene}")
atomic_write(out.page, (
    f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{title}</title></head><body>"
    f"<video controls loop autoplay muted style='max-width:100%'>"
    f"<source type='video/mp4' src='data:video/mp4;base64,{video}'></video></body></html>"
).encode())
