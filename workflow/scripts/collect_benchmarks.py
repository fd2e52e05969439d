"""Collect the per-job benchmark TSVs of rule simulate into one CSV."""

import csv
import os

from script_common import redirect_output

redirect_output(snakemake)
rows = []
for path in snakemake.input:
    scene, batch = path.split(os.sep)[-2], os.path.basename(path).removesuffix(".tsv")
    with open(path) as f:
        for row in csv.DictReader(f, delimiter="\t"):
            rows.append({"scene": scene, "batch": batch, **row})
with open(snakemake.output[0], "w", newline="") as f:
    writer = csv.DictWriter(f, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
