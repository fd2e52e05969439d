"""The table rows of the analysis stages: what results/tables/<stage>.csv holds for a scene.

One function per stage, from the scene's info (edmd.pipeline.scenes.scene_info) and its protocol's
result (analysis.dissipation/spectra/pdf/displacement/lorentzian `*_protocol`). The analysis
scripts (workflow/scripts/<stage>.py) and the sweeps' batch jobs (workflow/scripts/
sweep_batch.py) both build their rows here, so a sweep's point has the columns of a paper
scene and the claims read both alike.
"""

from __future__ import annotations

import numpy as np

DISSIPATION = ("eps_first_half", "eps_first_half_err", "eps_second_half",
               "eps_second_half_err", "eps_window_min", "eps_window_max", "r_squared_min",
               "r_squared_mean", "rms_residual_mean")
SPECTRUM = ("slope", "slope_err", "null_slope", "null_slope_err", "drift_null_slope",
            "drift_null_slope_err", "drift_window")
PDF = ("kurtosis_pooled", "kurtosis_pooled_err", "kurtosis_normalised",
       "kurtosis_normalised_err", "kurtosis_all_pooled", "delta_loglik_exp_vs_gauss",
       "delta_loglik_err", "preferred_fit", "vx2_over_vy2")
DISPLACEMENT = ("vortex_number", "vortex_number_err", "vortex_null_mean", "vortex_z",
                "vortex_z_err", "vortex_level_mean", "eddy_ratio", "eddy_ratio_err", "eddy_z",
                "eddy_z_err", "coherence_ratio", "coherence_ratio_err")
LORENTZIAN = ("tau", "tau_err", "rms_log_residual", "tau_acf", "tau_acf_err", "tau_raw",
              "tau_err_raw", "rms_log_residual_raw", "tau_acf_raw", "tau_acf_err_raw",
              "tau_fast", "tau_fast_err", "tau_slow", "tau_slow_err", "slow_weight",
              "slow_weight_err", "slow_weight_identified", "slow_weight_identified_runs")


def _scene(info: dict, *keys) -> dict:
    return {"scene": info["scene"], **{k: info[k] for k in keys}}


def dissipation_run_rows(runs, d: dict) -> list[dict]:
    """One row per run (results/analysis/<scene>/dissipation.csv): runs are dicts with the
    file attributes seed, collisions_per_second, counters/wall_hits, counters/disk_collisions."""
    return [dict(seed=run["seed"], eps=float(e), r_squared=fit["r_squared"],
                 rms_residual=fit["rms_residual"],
                 wall_hits_per_collision=run["counters/wall_hits"]
                 / run["counters/disk_collisions"],
                 collisions_per_second=float(run["collisions_per_second"]),
                 **{f"eps_window{k}": float(x) for k, x in enumerate(ew)})
            for run, e, fit, ew in zip(runs, d["eps_runs"], d["fits"], d["eps_windows"])]


def dissipation_row(info: dict, d: dict, run_rows: list[dict]) -> dict:
    """The scene's row of results/tables/dissipation.csv, with the dilute, molecular-chaos
    rate that eps is compared with (analysis.dissipation.dilute_limit: (1 - e^2) / (2N), or
    the two-temperature theory's for rough disks, docs/model.md) and, for rough disks,
    kappa and beta (0 and nan for the paper's)."""
    from edmd.analysis.dissipation import dilute_limit

    return dict(
        **_scene(info, "geometry", "phi", "e", "r", "n_disks"), seeds=len(run_rows),
        count_walls=bool(info.get("count_walls", False)),
        collisions=info["collisions"], transient=info["transient"], eps=d["eps"],
        eps_err=d["eps_err"], eps_dilute_limit=dilute_limit(info),
        kappa=float(info.get("kappa", 0.0)), beta=float(info.get("beta", float("nan"))),
        **{k: d[k] for k in DISSIPATION},
        wall_hits_per_collision=float(np.mean([r["wall_hits_per_collision"]
                                               for r in run_rows])),
        collisions_per_second=float(np.mean([r["collisions_per_second"] for r in run_rows])))


def spectrum_row(info: dict, s: dict) -> dict:
    """The scene's row of results/tables/spectra.csv."""
    return dict(**_scene(info, "geometry", "phi", "e", "n_disks"), seeds=s["segments"],
                samples=s["length"], sample_every=s["dt"], **{k: s[k] for k in SPECTRUM},
                fit_fmin=float(s["fit_fmin"]), fit_fmax=float(s["fit_fmax"]))


def pdf_row(info: dict, d: dict) -> dict:
    """The scene's row of results/tables/pdf.csv."""
    return dict(**_scene(info, "geometry", "phi", "e", "n_disks"), seeds=d["runs"],
                snapshots=d["snapshots"], **{k: d[k] for k in PDF})


def displacement_row(info: dict, d: dict, lag_snapshots: int) -> dict:
    """The scene's row of results/tables/displacement.csv."""
    return dict(**_scene(info, "geometry", "phi", "e", "n_disks"), seeds=d["runs"],
                lag_snapshots=lag_snapshots, lag_collisions=d["lag_collisions"],
                cells_x=d["cells"][0], cells_y=d["cells"][1],
                **{k: d[k] for k in DISPLACEMENT})


def lorentzian_row(info: dict, d: dict) -> dict:
    """The scene's row of results/tables/lorentzian.csv."""
    return dict(**_scene(info, "geometry", "phi", "e", "n_disks"), seeds=d["runs"],
                series=d["series"], sample_every=d["dt"], **{k: d[k] for k in LORENTZIAN})
