"""The claims table: one row per claim of the paper and geometry reading, verdicts from numbers.

The verdict rules and the rows are edmd.pipeline.claims (pure functions, tested in
tests/test_claims.py); their thresholds come from config (claims:). This script only reads
the tables and writes.
"""

from edmd.pipeline.claims import build_rows, markdown
from edmd.pipeline.files import read_table, rows_by, write_csv
from script_common import refusing_damaged_inputs

TABLES = ("dissipation", "spectra", "pdf", "displacement", "lorentzian")

with open(snakemake.log[0], "w") as log, refusing_damaged_inputs():
    tables = {k: rows_by(read_table(snakemake.input[k])) for k in TABLES}
    rows = build_rows(snakemake.params.readings, tables, snakemake.params.thresholds)
    write_csv(snakemake.output.csv, rows)
    with open(snakemake.output.md, "w") as f:
        f.write(markdown(rows, snakemake.params.scenes))
    for r in rows:
        print(f"{r['verdict']:>15}  {r['reading']:8} {r['claim']}", file=log)
