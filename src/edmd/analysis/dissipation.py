"""The energy dissipation rate eps (paper: varepsilon) and the exponential decay of E.

The paper defines eps = -(1/n_tot) sum_n log[E(n+1)/E(n)]. The sum telescopes, so
eps = -(log E(n_end) - log E(n_start)) / (n_end - n_start): only the two end points matter,
and the run file stores log E directly (E itself underflows; docs/model.md).

Index convention: `log_E[k]` is log E after k * stride time steps (docs/run-file.md,
`/energy/log_E` with attribute `stride`). Indices `n_start`, `n_end` and `window` count
entries of `log_E`; rates are per time step (per collision), i.e. divided by `stride`.
"""

from __future__ import annotations

import numpy as np


def _entry(index: int | None, length: int, default: int) -> int:
    """Resolve a Python-style (possibly negative or None) index into [0, length)."""
    if index is None:
        return default
    k = int(index)
    if k < 0:
        k += length
    if not 0 <= k < length:
        raise IndexError(f"index {index} out of range for log_E of length {length}")
    return k


def dissipation_rate(log_E, n_start: int = 0, n_end: int | None = None, stride: int = 1) -> float:
    """eps = -(log E[n_end] - log E[n_start]) / ((n_end - n_start) * stride).

    The paper's sum of per-collision log-ratios telescopes to this, so it is exact, not an
    approximation. `n_end=None` means the last entry. Per time step (collision).
    """
    log_E = np.asarray(log_E, dtype=float)
    k0 = _entry(n_start, log_E.size, 0)
    k1 = _entry(n_end, log_E.size, log_E.size - 1)
    if k1 <= k0:
        raise ValueError(f"need n_end > n_start, got {k0} and {k1}")
    return float(-(log_E[k1] - log_E[k0]) / ((k1 - k0) * stride))


def windowed_dissipation_rates(log_E, window: int, stride: int = 1):
    """eps in consecutive, non-overlapping windows of `window` entries (drift of eps with n_col).

    Window j spans entries [j w, (j+1) w]; its rate is the telescoped eps over that span.
    Returns (centres, eps): centres in time steps (entry index * stride), eps per time step.
    A trailing partial window is dropped so every rate has the same averaging length.
    """
    log_E = np.asarray(log_E, dtype=float)
    window = int(window)
    if window < 1:
        raise ValueError(f"window must be >= 1, got {window}")
    n_windows = (log_E.size - 1) // window
    if n_windows < 1:
        raise ValueError(f"log_E has {log_E.size} entries, too few for window {window}")
    edges = np.arange(n_windows + 1) * window
    eps = -np.diff(log_E[edges]) / (window * stride)
    centres = (edges[:-1] + 0.5 * window) * stride
    return centres, eps


def ensemble_dissipation_rate(eps_values):
    """(mean, standard error) of eps over independent runs: SE = std(ddof=1) / sqrt(n).

    The standard error is NaN for a single run (no spread to estimate it from).
    """
    eps = np.asarray(eps_values, dtype=float).ravel()
    if eps.size == 0:
        raise ValueError("need at least one eps value")
    mean = float(eps.mean())
    if eps.size == 1:
        return mean, float("nan")
    return mean, float(eps.std(ddof=1) / np.sqrt(eps.size))


def exponential_fit_quality(log_E, n_start: int = 0, stride: int = 1) -> dict:
    """Least-squares line log E = intercept + slope * n over entries n_start.., n in time steps.

    "E decays exponentially" (Fig. 2) means log E is a line; the slope is -eps_fit. R^2 is
    close to 1 for any strongly decaying series, so the rms residual (the size of log E~'s
    wander about the line, in units of log E) is the informative number.

    Returns dict: slope, intercept, eps_fit (= -slope), r_squared, rms_residual, n_points.
    """
    log_E = np.asarray(log_E, dtype=float)
    k0 = _entry(n_start, log_E.size, 0)
    y = log_E[k0:]
    if y.size < 3:
        raise ValueError("need at least 3 points to judge a straight-line fit")
    n = (k0 + np.arange(y.size)) * float(stride)
    slope, intercept = np.polyfit(n, y, 1)
    residual = y - (intercept + slope * n)
    ss_res = float(np.sum(residual**2))
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    return {
        "slope": float(slope),
        "intercept": float(intercept),
        "eps_fit": float(-slope),
        "r_squared": 1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan"),
        "rms_residual": float(np.sqrt(ss_res / y.size)),
        "n_points": int(y.size),
    }


def dissipation_protocol(log_E, stride: int, transient: int, windows: int) -> dict:
    """eps of the runs of one scene (Fig. 2 and the claims "exponential" and "rate").

    log_E [runs, entries]: log E every `stride` collisions from n = 0; the observation starts
    at collision `transient`. Per run: eps over the observation, the quality of a straight
    line through log E, eps in `windows` equal windows and in the two halves. Over runs:
    mean and standard error of eps and of each half, the extremes of the mean windowed eps.
    Returns those arrays and numbers, with n_col, the scaled log energy log E + eps n of each
    run (analysis.scaled) and the windows' centres in collisions.
    """
    from edmd.analysis.scaled import scaled_log_energy

    log_E = np.asarray(log_E, dtype=float)
    start = transient // stride  # first entry of the observation
    entries = log_E.shape[1] - 1 - start
    eps = np.array([dissipation_rate(row, n_start=start, stride=stride) for row in log_E])
    fits = [exponential_fit_quality(row, n_start=start, stride=stride) for row in log_E]
    window = entries // windows
    centres, _ = windowed_dissipation_rates(log_E[0, start:], window, stride=stride)
    eps_windows = np.array(
        [windowed_dissipation_rates(row[start:], window, stride=stride)[1] for row in log_E])
    eps_halves = np.array(
        [windowed_dissipation_rates(row[start:], entries // 2, stride=stride)[1][:2]
         for row in log_E])
    mean, err = ensemble_dissipation_rate(eps)
    half_mean, half_err = zip(*(ensemble_dissipation_rate(col) for col in eps_halves.T))
    window_mean = eps_windows.mean(axis=0)
    return dict(
        n_col=stride * np.arange(log_E.shape[1]),
        log_E_scaled=np.array([scaled_log_energy(row, e, stride=stride)
                               for row, e in zip(log_E, eps)]),
        eps_runs=eps, fits=fits, window_centres=centres + transient, eps_windows=eps_windows,
        eps=mean, eps_err=err,
        eps_first_half=float(half_mean[0]), eps_first_half_err=float(half_err[0]),
        eps_second_half=float(half_mean[1]), eps_second_half_err=float(half_err[1]),
        eps_window_min=float(window_mean.min()), eps_window_max=float(window_mean.max()),
        r_squared_min=float(min(f["r_squared"] for f in fits)),
        r_squared_mean=float(np.mean([f["r_squared"] for f in fits])),
        rms_residual_mean=float(np.mean([f["rms_residual"] for f in fits])),
    )


def dilute_limit(info: dict) -> float:
    """eps per collision of a dilute gas in its homogeneous cooling state, for a scene's info
    (e, r, n_disks; rough disks also kappa, beta): (1 - e^2) / (2N) for the paper's disks;
    for rough disks the two-temperature theory's rate (edmd.analysis.kinetic_theory), whose
    infinite-inertia limit with beta = -e is that."""
    if info.get("kappa", 0) > 0:
        from edmd.analysis.kinetic_theory import TwoTemperatureTheory

        theory = TwoTemperatureTheory(info["r"], info["beta"], info["kappa"])
        return -theory.log_energy_slope(info["n_disks"])
    return (1 - info["e"] ** 2) / (2 * info["n_disks"])
