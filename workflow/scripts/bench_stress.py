"""Benchmark 5: a long stress run (10^8 collisions at the paper's parameters) or a large one
(N = 10^6), checked against the laws at sparse stops: no overlap, no disk through a wall,
log E finite and equal to the energy re-summed from the velocities, steady collisions per
second, and peak memory (resource.getrusage maxrss) within the stated budget."""

from edmd.benchmarks import accuracy as A
from edmd.sim.runfile import read_run
from edmd.sim.spec import RunSpec
from edmd.plots import save
from edmd.plots.benchmarks import stress_figure
from edmd.pipeline.files import write_csv
from script_common import redirect_output

redirect_output(snakemake)
p = snakemake.params
spec = RunSpec.from_dict(p.spec)
rss_before = A.peak_rss_mb()
rows, summary = A.stress_run(spec, p.chunks, out=snakemake.output.get("run"))
summary.update(kind=p.kind, budget_mb=p.budget_mb, rss_before_run_mb=rss_before,
               within_budget=summary["peak_rss_mb"] <= p.budget_mb,
               no_overlap=summary["min_pair_distance"] >= 2 * (1 - 1e-9),
               inside_walls=summary["min_wall_clearance"] >= 1 - 1e-9,
               log_E_consistent=summary["max_abs_log_E_difference"] < 1e-9)
if snakemake.output.get("run"):
    run = read_run(snakemake.output.run)
    summary["renormalisations_in_file"] = run.counters["renormalisations"]
    summary["disk_collisions_in_file"] = run.counters["disk_collisions"]
write_csv(snakemake.output.table, [A.plain(r) for r in rows])
write_csv(snakemake.output.summary, [A.plain(summary)])
for key, value in summary.items():
    print(f"{key}: {value}")
save(stress_figure(rows, summary), snakemake.output.figure)
