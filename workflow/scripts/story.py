"""The report's landing page (rule story): edmd.pipeline.story from the claims table."""

from edmd.pipeline.files import atomic_write, read_table
from edmd.pipeline.story import story_rst
from script_common import refusing_damaged_inputs

with refusing_damaged_inputs():
    claims = read_table(snakemake.input.claims)
p = snakemake.params
atomic_write(snakemake.output[0], story_rst(claims, p.scenes, p.readings, p.figures).encode())
