"""Benchmark 4: wall time of the pipeline split by rule, from the record Snakemake's
benchmark: directive writes of each job of the default target (s, cpu_time, max_rss)."""

import math

from edmd.plots import save
from edmd.plots.benchmarks import pipeline_figure
from edmd.pipeline.files import write_csv
from script_common import benchmark_rows, redirect_output


def number(row, key):
    value = row.get(key)
    return value if isinstance(value, float) else math.nan


redirect_output(snakemake)
rows = []
# Only the jobs of the current DAG (params.jobs: the rule and job of each TSV, in order):
# stale TSVs of other configs or batch layouts would mislead.
for path, (rule, job) in zip(snakemake.input.tsv, snakemake.params.jobs):
    for row in benchmark_rows(path):  # Snakemake's benchmark: TSV
        rows.append(dict(rule=rule, job=job, wall_s=float(row["s"]),
                         cpu_s=number(row, "cpu_time"), max_rss_mb=number(row, "max_rss"),
                         source=path))
write_csv(snakemake.output.table, rows)
for rule in sorted({r["rule"] for r in rows}):
    jobs = [r for r in rows if r["rule"] == rule]
    print(f"{rule}: {len(jobs)} jobs, {sum(r['wall_s'] for r in jobs):.2f} s wall, "
          f"{sum(r['cpu_s'] for r in jobs):.2f} s CPU")
save(pipeline_figure(rows), snakemake.output.figure)
