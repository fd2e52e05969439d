"""Power spectrum of single disks' v~_x and its Lorentzian fit (the text's claim)."""

import numpy as np

from edmd.analysis.lorentzian import autocorrelation_time, fit_lorentzian, velocity_spectrum
from edmd.analysis.scaled import scaled_velocities
from edmd.io import read_run
from script_common import as_list, output_for, redirect_output, run_files, write_csv

redirect_output(snakemake)
p = snakemake.params
summary = []
for scene, info in p.scenes.items():
    series = np.load([f for f in as_list(snakemake.input.series) if f"/{scene}/" in f][0])
    traces = []
    for path, eps in zip(run_files(snakemake, scene), series["eps"]):
        tr = read_run(path).traces
        keep = tr.n_col >= info["transient"]
        v = scaled_velocities(tr.velocities[keep], tr.log_velocity_unit[keep],
                              tr.n_col[keep], eps)
        traces.append(v[..., 0])  # [M, D]
        dt = float(tr.n_col[1] - tr.n_col[0])
    v = np.concatenate(traces, axis=1)  # every disk of every run is one series
    # Each series in units of its own rms: runs of different E~ weigh the same.
    v = v / np.sqrt(np.mean(v**2, axis=0, keepdims=True))
    f, P, P_err = velocity_spectrum(v, dt=dt, segment_length=p.segment)
    fit = fit_lorentzian(f, P, fmax=0.1 / dt)
    acf = autocorrelation_time(v, dt=dt)
    np.savez_compressed(
        output_for(snakemake.output.spectra, scene, "lorentzian.npz"),
        f=f, power=P, power_err=P_err, tau=fit["tau"], tau_err=fit["tau_err"], A=fit["A"],
        fit_fmax=0.1 / dt, rms_log_residual=fit["rms_log_residual"], dt=dt,
        tau_acf=acf["tau"], tau_acf_err=acf["tau_err"], lags=acf["lags"], acf=acf["acf"],
        series=v.shape[1],
    )
    summary.append(dict(
        scene=scene, geometry=info["geometry"], phi=info["phi"], e=info["e"],
        n_disks=info["n_disks"], seeds=len(traces), series=v.shape[1], sample_every=dt,
        tau=fit["tau"], tau_err=fit["tau_err"], rms_log_residual=fit["rms_log_residual"],
        tau_acf=acf["tau"], tau_acf_err=acf["tau_err"],
    ))
    print(f"{scene}: Lorentzian tau = {fit['tau']:.4g} +- {fit['tau_err']:.2g} collisions, "
          f"autocorrelation tau = {acf['tau']:.4g} +- {acf['tau_err']:.2g}")
write_csv(snakemake.output.table, summary)
