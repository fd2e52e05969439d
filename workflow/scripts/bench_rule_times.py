"""Benchmark 4: wall time of the pipeline split by rule, from whatever Snakemake
`benchmark:` TSV files of the default target's jobs (s, max_rss, cpu_time per job)."""

import csv
import os

from edmd.plots import save
from edmd.plots.benchmarks import pipeline_figure
from script_common import redirect_output, write_csv

redirect_output(snakemake)
rows = []
# Only the jobs of the current DAG: stale TSVs of other configs or batch layouts would mislead.
files = sorted(set(snakemake.input.tsv))
for path in files:
    parts = os.path.normpath(path).split(os.sep)
    # results/benchmarks/<rule>/<wildcards...>/<job>.tsv
    where = parts.index("benchmarks")
    rule = parts[where + 1] if len(parts) > where + 2 else "unknown"
    job = "/".join(parts[where + 2:]).removesuffix(".tsv")
    with open(path) as f:
        for row in csv.DictReader(f, delimiter="\t"):
            rows.append(dict(rule=rule, job=job, wall_s=float(row["s"]),
                             cpu_s=float(row.get("cpu_time", "nan") or "nan"),
                             max_rss_mb=float(row.get("max_rss", "nan") or "nan"),
                             source=path))
write_csv(snakemake.output.table, rows)
for rule in sorted({r["rule"] for r in rows}):
    jobs = [r for r in rows if r["rule"] == rule]
    print(f"{rule}: {len(jobs)} jobs, {sum(r['wall_s'] for r in jobs):.2f} s wall, "
          f"{sum(r['cpu_s'] for r in jobs):.2f} s CPU")
save(pipeline_figure(rows), snakemake.output.figure)
