"""results/benchmarks/sweeps.csv: per sweep job, its wall time and how it splits into
simulation, analysis and overhead (imports, compilation, process start, file I/O); the
last row is the whole sweep: the span of its jobs and the summed split."""

import os

from edmd.pipeline.files import read_table, write_csv
from script_common import as_list, benchmark_rows, redirect_output


def main(snakemake):
    redirect_output(snakemake)
    rows, starts, ends = [], [], []
    for folder, tsv in zip(as_list(snakemake.input.jobs), as_list(snakemake.input.tsv)):
        bench = benchmark_rows(tsv)[0]  # Snakemake's benchmark: TSV
        # cpu_time: the job's CPU seconds; on a shared machine the wall time is longer by
        # the share of a core it got (mean_load, percent).
        wall, cpu = float(bench["s"]), float(bench["cpu_time"])
        timing = read_table(os.path.join(folder, "timing.csv"))
        simulate = sum(float(t["simulate_s"]) for t in timing)
        analyse = sum(float(t["analyse_s"]) for t in timing)
        points = [t for t in timing if t["scene"] != "(job)"]
        end = os.path.getmtime(tsv)  # written when the job ended
        starts.append(end - wall)
        ends.append(end)
        rows.append(dict(job=os.path.relpath(folder, snakemake.params.folder),
                         points=len(points),
                         collisions=sum(int(t["collisions"]) for t in points),
                         wall_s=wall, cpu_s=cpu, cpu_share=cpu / wall,
                         simulate_s=simulate, analyse_s=analyse,
                         overhead_s=wall - simulate - analyse,
                         overhead_fraction=(wall - simulate - analyse) / (simulate + analyse)))
    total = {k: sum(r[k] for r in rows) for k in ("points", "collisions", "wall_s", "cpu_s",
                                                  "simulate_s", "analyse_s", "overhead_s")}
    rows.append(dict(job="(all jobs)", **{k: total[k] for k in ("points", "collisions",
                                                                 "wall_s", "cpu_s")},
                     cpu_share=total["cpu_s"] / total["wall_s"],
                     **{k: total[k] for k in ("simulate_s", "analyse_s", "overhead_s")},
                     overhead_fraction=total["overhead_s"] / (total["simulate_s"]
                                                              + total["analyse_s"])))
    nan = float("nan")
    rows.append(dict(job="(span of the jobs, wall)", points=total["points"],
                     collisions=total["collisions"], wall_s=max(ends) - min(starts),
                     cpu_s=nan, cpu_share=nan, simulate_s=nan, analyse_s=nan, overhead_s=nan,
                     overhead_fraction=nan))
    write_csv(snakemake.output[0], rows)
    for r in rows:
        print(r)


if "snakemake" in globals():
    main(snakemake)
