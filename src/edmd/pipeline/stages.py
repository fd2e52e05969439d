"""The analysis stages of one scene: one function per rule of workflow/rules/analyse.smk.

Each stage takes `inputs` (paths: `runs`, the scene's run files in seed order; `series`, its
energy series) and `params` (`info`, the scene's description from pipeline.scenes.scene_info,
and the stage's settings from config `analysis:`), and returns its results by output name:
a dict of arrays (an .npz output) or a list of table rows (a .csv output). `write` saves them
under the rule's output paths; the rule's log shows the scene's row. The rule's script (workflow/scripts/stage.py) and the sweep
jobs (workflow/scripts/sweep_batch.py) both call these functions, so a sweep's point is
analysed exactly as a scene of the paper.
"""

from __future__ import annotations

import numpy as np

from edmd.pipeline import rows as table_rows


def read_runs(paths, datasets, attrs=(), params=None) -> list[dict]:
    """The named datasets and attributes of each run file (edmd.sim.runfile.read_datasets):
    a missing, truncated or damaged file raises RunFileError naming it. With `params`, each
    file must hold the run the scene describes (`spec`, with the file's seed): a valid run
    file of another scene or another parameter is refused like a damaged one."""
    from edmd.sim.runfile import RunFileError, read_datasets, run_differences
    from edmd.sim.spec import RunSpec

    runs = [read_datasets(path, datasets, [*attrs, "seed", "spec"]) for path in paths]
    if params is not None:
        for path, run in zip(paths, runs):
            wanted = RunSpec.from_dict({**params["spec"], "seed": int(run["seed"])})
            differences = run_differences(run["spec"], wanted)
            if differences:
                raise RunFileError(f"{path}: not a run of scene {params['info']['scene']} "
                                   f"({differences}); delete it and run snakemake again")
    return runs


def load_series(path, keys=None, info=None) -> dict:
    """The arrays of an energy series (stage dissipation); with `info`, it must be the
    series of that scene."""
    from edmd.pipeline.files import DamagedFileError, load_arrays

    data = load_arrays(path, None if keys is None else [*keys, "scene"])
    if info is not None and str(data["scene"]) != info["scene"]:
        raise DamagedFileError(f"{path}: the energy series of scene {data['scene']}, not of "
                               f"{info['scene']}; delete it and run snakemake again")
    return data


def check_seeds(info: dict, runs: list[dict], what: str):
    """The run files are the scene's seeds, in order: an ensemble of K seeds gets K runs."""
    seeds = [int(run["seed"]) for run in runs]
    expected = list(range(info["first_seed"], info["first_seed"] + info["seeds"]))
    if seeds != expected:
        raise ValueError(f"{info['scene']}: {what} hold seeds {seeds}, the scene has "
                         f"{expected}")


def dissipation(inputs, params) -> dict:
    """eps per run, per ensemble and in windows along n_col (analysis.dissipation); the log
    E series that Figs. 2-4 and the later stages read."""
    from edmd.analysis.dissipation import dissipation_protocol

    info = params["info"]
    rotating = "kappa" in info  # rough disks: log_E is the total, log_E_rot its part
    runs = read_runs(inputs["runs"], ["energy/log_E"] + ["energy/log_E_rot"] * rotating,
                     attrs=["collisions_per_second", "energy/stride",
                            "counters/wall_hits", "counters/disk_collisions"], params=params)
    check_seeds(info, runs, "run files")
    stride = int(runs[0]["energy/stride"])
    log_E = np.array([run["energy/log_E"] for run in runs])
    d = dissipation_protocol(log_E, stride, info["transient"], params["windows"])
    series = dict(scene=info["scene"], seeds=np.array([run["seed"] for run in runs]),
                  n_col=d["n_col"], log_E=log_E, log_E_scaled=d["log_E_scaled"],
                  eps=d["eps_runs"], transient=info["transient"], stride=stride,
                  window_centres=d["window_centres"], eps_windows=d["eps_windows"])
    if rotating:
        series["log_E_rot"] = np.array([run["energy/log_E_rot"] for run in runs])
    run_rows = table_rows.dissipation_run_rows(runs, d)
    row = table_rows.dissipation_row(info, d, run_rows)
    # ln E lost over the transient and over the observation, means over runs (how far a run
    # had cooled when observed, and while observed).
    start = info["transient"] // stride
    row["log_drop_transient"] = float(np.mean(log_E[:, 0] - log_E[:, start]))
    row["log_drop"] = float(np.mean(log_E[:, start] - log_E[:, -1]))
    return dict(series=series, runs=run_rows, row=[row])


def energy_spectrum(inputs, params) -> dict:
    """Power spectrum of E~ (Fig. 4): the paper's sampling, a fitted slope and the
    shuffled-increment nulls (analysis.spectra), the nulls drawn from `null_seed`."""
    from edmd.analysis.spectra import energy_spectrum_protocol

    info, p = params["info"], params
    data = load_series(inputs["series"], ["stride", "transient", "eps", "log_E"], info)
    s = energy_spectrum_protocol(
        data["log_E"], data["eps"], int(data["transient"]), int(data["stride"]),
        info["collisions"], p["sample_every"], p["window"], p["fit_bins"], p["null_repeats"],
        p["null_windows"], np.random.default_rng(p["null_seed"]))
    return dict(spectrum=dict(s, scene=info["scene"]), row=[table_rows.spectrum_row(info, s)])


PDF_ARRAYS = ("v", "density", "error", "density_normalised", "error_normalised",
              "gauss_sigma", "exp_b", "gauss_sigma_normalised", "exp_b_normalised",
              "kurtosis_pooled", "kurtosis_pooled_err", "kurtosis_normalised",
              "kurtosis_normalised_err", "snapshots")


def velocity_pdf(inputs, params) -> dict:
    """PDF of v~_x (Fig. 5), pooled over snapshots and per-snapshot normalised, with its
    fits (analysis.pdf)."""
    from edmd.analysis.pdf import pdf_protocol

    info = params["info"]
    eps = load_series(inputs["series"], ["eps"], info)["eps"]
    runs = read_runs(inputs["runs"], ["snapshots/n_col", "snapshots/velocities",
                                      "snapshots/log_velocity_unit"], params=params)
    check_seeds(info, runs, "run files")
    snaps = [{k.split("/")[1]: run[k] for k in run if k.startswith("snapshots/")}
             for run in runs]
    d = pdf_protocol(snaps, eps, info["transient"], info["collisions"], params["bins"],
                     params["range"])
    return dict(pdf=dict({k: d[k] for k in PDF_ARRAYS}, scene=info["scene"]),
                row=[table_rows.pdf_row(info, d)])


def displacement_field(inputs, params) -> dict:
    """Displacement fields over dn = lag x snapshot interval (Fig. 6) and their eddy measures
    against shuffled nulls drawn from `null_seed` (analysis.displacement)."""
    from edmd.analysis.displacement import displacement_protocol

    info, p = params["info"], params
    runs = read_runs(inputs["runs"], ["snapshots/n_col", "snapshots/positions"],
                     attrs=["box_width", "box_height"], params=params)
    check_seeds(info, runs, "run files")
    runs = [dict(run, n_col=run["snapshots/n_col"], positions=run["snapshots/positions"])
            for run in runs]
    d = displacement_protocol(runs, info["transient"], p["lag_snapshots"], p["grid"],
                              p["shuffles"], p["levels"], np.random.default_rng(p["null_seed"]))
    field = dict(scene=info["scene"], ratio_mean=d["eddy_ratio"], ratio_err=d["eddy_ratio_err"],
                 ratios=d["ratios"], vortex_mean=d["vortex_number"],
                 vortex_err=d["vortex_number_err"], vortex_null_mean=d["vortex_null_mean"],
                 vortex_numbers=d["vortex_numbers"], levels=p["levels"], **d["example"])
    return dict(field=field, row=[table_rows.displacement_row(info, d, p["lag_snapshots"])])


def single_disk_spectrum(inputs, params) -> dict:
    """Power spectrum of single disks' v_x and its Lorentzian fit (the text's claim), for raw
    v~_x and for u_x = v_x / sqrt(E(n) / N) (analysis.lorentzian)."""
    from edmd.analysis.lorentzian import single_disk_protocol

    info = params["info"]
    series = load_series(inputs["series"], ["seeds", "eps", "n_col", "log_E"], info)
    runs = read_runs(inputs["runs"], ["traces/n_col", "traces/velocities",
                                      "traces/log_velocity_unit"], attrs=["n_disks"],
                     params=params)
    check_seeds(info, runs, "run files")
    if [int(s) for s in series["seeds"]] != [int(run["seed"]) for run in runs]:
        raise ValueError(f"{info['scene']}: energy series and run files disagree on seeds")
    traces = [dict(n_disks=run["n_disks"], **{k.split("/")[1]: run[k] for k in run
                                              if k.startswith("traces/")}) for run in runs]
    d = single_disk_protocol(traces, series["eps"], series, info["transient"],
                             params["segment"])
    spectrum = dict(scene=info["scene"], fit_fmax=d["fit_fmax"], dt=d["dt"],
                    series=d["series"], rms_log_residual=d["rms_log_residual"],
                    slow_weight=d["slow_weight"], slow_weight_err=d["slow_weight_err"],
                    slow_weight_identified=d["slow_weight_identified"],
                    tau_slow=d["tau_slow"], **d["arrays"])
    return dict(spectrum=spectrum, row=[table_rows.lorentzian_row(info, d)])


def clustering(inputs, params) -> dict:
    """Cell-occupancy clustering of the snapshots and its growth (analysis.clustering): the
    sweeps' measure of the clustering instability."""
    from edmd.analysis.clustering import clustering_summary

    info = params["info"]
    runs = read_runs(inputs["runs"], ["snapshots/n_col", "snapshots/positions"],
                     attrs=["box_width", "box_height"], params=params)
    check_seeds(info, runs, "run files")
    summary = clustering_summary(
        ((run["snapshots/n_col"], run["snapshots/positions"], float(run["box_width"]),
          float(run["box_height"])) for run in runs),
        info["transient"], info["collisions"], params["disks_per_cell"])
    return dict(row=[dict(scene=info["scene"], **summary)])


STAGES = {f.__name__: f for f in (dissipation, energy_spectrum, velocity_pdf,
                                  displacement_field, single_disk_spectrum, clustering)}


def write(results: dict, outputs: dict) -> None:
    """Save each result under the output path of the same name: arrays to .npz, rows to
    .csv (pipeline.files: atomic, checked when read)."""
    from edmd.pipeline.files import save_arrays, write_csv

    for name, path in outputs.items():
        if path.endswith(".npz"):
            save_arrays(path, **results[name])
        else:
            write_csv(path, results[name])
