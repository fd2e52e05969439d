"""PDF of v~_x (Fig. 5): pooled over snapshots and per-snapshot normalised, with fits
(edmd.analysis.pdf.pdf_protocol), for every scene of the stage."""

from edmd.analysis.pdf import pdf_protocol
from edmd.pipeline.rows import pdf_row
from script_common import load_npz, load_runs, redirect_output, save_npz, scene_file, write_csv
from script_common import record_usage

NPZ = ("v", "density", "error", "density_normalised", "error_normalised", "gauss_sigma",
       "exp_b", "gauss_sigma_normalised", "exp_b_normalised", "kurtosis_pooled",
       "kurtosis_pooled_err", "kurtosis_normalised", "kurtosis_normalised_err", "snapshots")

redirect_output(snakemake)
record_usage(snakemake)
p = snakemake.params
summary = []
for scene, info in p.scenes.items():
    eps = load_npz(scene_file(snakemake, snakemake.input.series, scene), ["eps"])["eps"]
    runs = load_runs(snakemake, scene, ["snapshots/n_col", "snapshots/velocities",
                                        "snapshots/log_velocity_unit"])
    snaps = [{k.split("/")[1]: run[k] for k in run} for run in runs]
    d = pdf_protocol(snaps, eps, info["transient"], info["collisions"], p.bins, p.range)
    save_npz(scene_file(snakemake, snakemake.output.pdfs, scene), **{k: d[k] for k in NPZ})
    summary.append(pdf_row(info, d))
    print(f"{scene}: excess kurtosis pooled {d['kurtosis_pooled']:.3f} +- "
          f"{d['kurtosis_pooled_err']:.3f}, per snapshot {d['kurtosis_normalised']:.3f} +- "
          f"{d['kurtosis_normalised_err']:.3f}")
write_csv(snakemake.output.table, summary)
