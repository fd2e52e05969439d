"""The "where it holds" table (results/tables/claims_map.md), the mechanism figure and its
numbers (results/tables/sweeps_mechanism.csv), from every sweep's tidy table."""

from edmd.plots import save
from edmd.plots.sweeps import mechanism_figure
from edmd.pipeline.claims_map import claims_map_markdown, mechanism_stats, points, verdict_counts
from edmd.pipeline.files import read_table, write_csv
from script_common import as_list, redirect_output


def main(snakemake):
    redirect_output(snakemake)
    by_sweep = {sweep: read_table(path)
                for sweep, path in zip(snakemake.params.sweeps, as_list(snakemake.input.tables))}
    with open(snakemake.output.claims_map, "w") as f:
        f.write(claims_map_markdown(by_sweep, snakemake.params.sigmas))
    pts = {sweep: points(rows) for sweep, rows in by_sweep.items()}
    # Mechanism of the drift and the kurtosis: the (e, phi) sweep(s) at one N; the eddies
    # against the instability length: every sweep.
    fixed_n = [p for s, ps in pts.items() if len({q["n_disks"] for q in ps}) == 1 for p in ps]
    every = [p for ps in pts.values() for p in ps]
    stats = mechanism_stats(fixed_n or every)
    eddy = mechanism_stats(every)
    stats.update({k: eddy[k] for k in eddy if k.startswith("eddy") or k.startswith("ratio")})
    rows = [dict(quantity=k, value=float(v)) for k, v in stats.items()]
    for sweep, ps in pts.items():
        for claim, counts in verdict_counts(ps).items():
            for verdict, n in counts.items():
                rows.append(dict(quantity=f"{sweep}:{claim}:{verdict}", value=float(n)))
    write_csv(snakemake.output.stats, rows)
    save(mechanism_figure(fixed_n or every, every, stats, snakemake.params.paper_scenes),
         snakemake.output.figure)
    for k, v in stats.items():
        print(f"{k} = {v:.4g}")


if "snakemake" in globals():
    main(snakemake)
