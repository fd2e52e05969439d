"""Power spectrum of single disks' v_x and its Lorentzian fit (the text's claim), in two
normalisations, raw v~_x and the claim's u_x = v_x / sqrt(E(n) / N)
(edmd.analysis.lorentzian.single_disk_protocol), for every scene of the stage."""

from edmd.analysis.lorentzian import single_disk_protocol
from edmd.pipeline.rows import lorentzian_row
from script_common import load_npz, load_runs, redirect_output, save_npz, scene_file, write_csv
from script_common import record_usage

redirect_output(snakemake)
record_usage(snakemake)
p = snakemake.params
summary = []
for scene, info in p.scenes.items():
    series = load_npz(scene_file(snakemake, snakemake.input.series, scene),
                      ["seeds", "eps", "n_col", "log_E"])
    runs = load_runs(snakemake, scene, ["traces/n_col", "traces/velocities",
                                        "traces/log_velocity_unit"], attrs=["seed", "n_disks"])
    if [int(s) for s in series["seeds"]] != [run["seed"] for run in runs]:
        raise ValueError(f"{scene}: energy series and run files disagree on seed order")
    traces = [dict(n_disks=run["n_disks"], **{k.split("/")[1]: run[k] for k in run
                                              if k.startswith("traces/")}) for run in runs]
    d = single_disk_protocol(traces, series["eps"], series, info["transient"], p.segment)
    save_npz(scene_file(snakemake, snakemake.output.spectra, scene), fit_fmax=d["fit_fmax"],
             dt=d["dt"], series=d["series"], rms_log_residual=d["rms_log_residual"],
             slow_weight=d["slow_weight"], slow_weight_err=d["slow_weight_err"],
             tau_slow=d["tau_slow"], **d["arrays"])
    summary.append(lorentzian_row(info, d))
    print(f"{scene}: Lorentzian tau = {d['tau']:.4g} +- {d['tau_err']:.2g} (raw "
          f"{d['tau_raw']:.4g}), autocorrelation tau = {d['tau_acf']:.4g} (raw "
          f"{d['tau_acf_raw']:.4g}); slow weight {d['slow_weight']:.3f} +- "
          f"{d['slow_weight_err']:.3f}, tau_slow {d['tau_slow']:.4g}")
write_csv(snakemake.output.table, summary)
