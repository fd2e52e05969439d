"""A stage's table (rule table): the rows of its scenes, in the order of its inputs."""

from edmd.pipeline.files import read_table, write_csv
from script_common import refusing_damaged_inputs

paths = [path for path in snakemake.input if path.endswith(".csv")]
with refusing_damaged_inputs():
    rows = [row for path in paths for row in read_table(path, raw=True)]
write_csv(snakemake.output[0], rows)
