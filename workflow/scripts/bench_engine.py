"""Benchmark 3: engine throughput (disk-disk collisions per CPU second) against N and area
fraction, the event-queue designs against each other and the brute-force ratio, all measured
by `edmd.benchmarks.throughput` (the engine's benchmark module); this script only collects and draws them."""

from edmd.benchmarks import throughput as bench
from edmd.benchmarks.accuracy import plain
from edmd.plots import save
from edmd.plots.benchmarks import engine_figure
from edmd.sim.reference import brute_force
from edmd.pipeline.files import write_csv
from script_common import redirect_output

redirect_output(snakemake)
p = snakemake.params

rows = [dict(table="throughput", **r)
        for r in bench.engine_throughput(p.n_values, p.area_fractions)]
rows += [dict(table="queue", **r) for r in bench.queue_comparison(p.queue_n, (0.72,),
                                                                 tuple(p.queues))]
rows += [dict(table="same_state", **r) for r in bench.same_state_comparison()]
rows.append(dict(table="brute_force", **bench.brute_force_throughput(
    brute_force, collisions=p.brute_force_collisions)))
rows = [plain(r) for r in rows]
write_csv(snakemake.output.table, rows)
for row in rows:
    print({k: row[k] for k in row if k in ("table", "N", "area_fraction", "queue",
                                           "collisions_per_cpu_second", "speedup",
                                           "slowdown_large_vs_small")})
save(engine_figure(rows), snakemake.output.figure)
