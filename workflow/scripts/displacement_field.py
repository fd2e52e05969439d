"""Displacement fields over dn = lag x snapshot interval (Fig. 6) and their eddy measures
(edmd.analysis.displacement.displacement_protocol: the vortex number of the claims table,
the cell enstrophy and the coherence, each over its shuffled null)."""

import numpy as np

from edmd.analysis.displacement import displacement_protocol
from edmd.pipeline.rows import displacement_row
from script_common import load_runs, record_usage, redirect_output, save_npz, scene_file, write_csv

redirect_output(snakemake)
record_usage(snakemake)
p = snakemake.params
rng = np.random.default_rng(19950102)
summary = []
for scene, info in p.scenes.items():
    runs = load_runs(snakemake, scene, ["snapshots/n_col", "snapshots/positions"],
                     attrs=["seed", "box_width", "box_height"])
    runs = [dict(run, n_col=run["snapshots/n_col"], positions=run["snapshots/positions"])
            for run in runs]
    d = displacement_protocol(runs, info["transient"], p.lag_snapshots, p.grid, p.shuffles,
                              p.levels, rng)
    save_npz(scene_file(snakemake, snakemake.output.fields, scene), ratio_mean=d["eddy_ratio"],
             ratio_err=d["eddy_ratio_err"], ratios=d["ratios"], vortex_mean=d["vortex_number"],
             vortex_err=d["vortex_number_err"], vortex_null_mean=d["vortex_null_mean"],
             vortex_numbers=d["vortex_numbers"], levels=p.levels, **d["example"])
    summary.append(displacement_row(info, d, p.lag_snapshots))
    print(f"{scene}: vortex number {d['vortex_number']:.3g} +- {d['vortex_number_err']:.2g} "
          f"(z {d['vortex_z']:.3g}), enstrophy / shuffled = {d['eddy_ratio']:.3f} +- "
          f"{d['eddy_ratio_err']:.3f}, coherence / shuffled = {d['coherence_ratio']:.3f} +- "
          f"{d['coherence_ratio_err']:.3f}")
write_csv(snakemake.output.table, summary)
