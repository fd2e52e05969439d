"""eps per run, per ensemble and in windows along n_col (edmd.analysis.dissipation.
dissipation_protocol); the log E series for Figs. 2-4."""

import numpy as np

from edmd.analysis.dissipation import dissipation_protocol
from edmd.pipeline.rows import dissipation_row, dissipation_run_rows
from script_common import load_runs, record_usage, redirect_output, save_npz, scene_file, write_csv

redirect_output(snakemake)
record_usage(snakemake)
summary = []
for scene, info in snakemake.params.scenes.items():
    rotating = "kappa" in info  # rough disks: log_E is the total, log_E_rot its part
    runs = load_runs(snakemake, scene, ["energy/log_E"] + ["energy/log_E_rot"] * rotating,
                     attrs=["seed", "collisions_per_second", "energy/stride",
                            "counters/wall_hits", "counters/disk_collisions"])
    stride = int(runs[0]["energy/stride"])
    log_E = np.array([run["energy/log_E"] for run in runs])
    d = dissipation_protocol(log_E, stride, info["transient"], snakemake.params.windows)
    # Uncompressed: log E of a stride-1 scene does not compress, and zlib cost seconds.
    save_npz(scene_file(snakemake, snakemake.output.series, scene),
             seeds=np.array([run["seed"] for run in runs]), n_col=d["n_col"], log_E=log_E,
             log_E_scaled=d["log_E_scaled"], eps=d["eps_runs"], transient=info["transient"],
             stride=stride, window_centres=d["window_centres"], eps_windows=d["eps_windows"],
             **({"log_E_rot": np.array([run["energy/log_E_rot"] for run in runs])}
                if rotating else {}))
    rows = dissipation_run_rows(runs, d)
    write_csv(scene_file(snakemake, snakemake.output.runs, scene), rows)
    summary.append(dissipation_row(info, d, rows))
    print(f"{scene}: eps = {d['eps']:.6g} +- {d['eps_err']:.2g} over {len(runs)} runs")
write_csv(snakemake.output.table, summary)
