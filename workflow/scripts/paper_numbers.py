"""The manuscript's generated files (numbers.tex, claims_table.tex, verdicts.tex) from the
tables and the scenes' parameters: edmd.pipeline.manuscript.manuscript_files."""

from edmd.pipeline.files import read_table
from edmd.pipeline.manuscript import manuscript_files
from script_common import refusing_damaged_inputs

TABLES = ("dissipation", "spectra", "pdf", "displacement", "lorentzian")

with open(snakemake.log[0], "w") as log, refusing_damaged_inputs():
    tables = {name: read_table(snakemake.input[name]) for name in TABLES}
    claims = read_table(snakemake.input.claims)
    files = manuscript_files(tables, claims, snakemake.params)
    for name in ("numbers", "claims", "verdicts"):
        with open(snakemake.output[name], "w") as f:
            f.write(files[name])
    print(f"{files['count']} numbers, {len(claims)} claims", file=log)
