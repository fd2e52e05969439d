"""A stage's table (rule table): one row per scene, each from the scene's own row file."""

import sys

from edmd.pipeline.files import read_table, write_csv
from script_common import refusing_damaged_inputs

paths = [path for path in snakemake.input if path.endswith(".csv")]
rows = []
with refusing_damaged_inputs():
    for path, scene in zip(paths, snakemake.params.scenes, strict=True):
        found = read_table(path, raw=True)
        if [row["scene"] for row in found] != [scene]:
            sys.exit(f"edmd: {path}: holds the row of {[r['scene'] for r in found]}, not of "
                     f"scene {scene}; delete it and run snakemake again")
        rows += found
write_csv(snakemake.output[0], rows)
