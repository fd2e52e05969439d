"""Fig. 4: power spectrum of E~ with its fitted slope, a 1/f^2 guide and the shuffled null."""

from __future__ import annotations

import numpy as np

from edmd.plots.labels import describe, panel_label
from edmd.plots.style import use_style


def fit_line(log_f, log_P, err, slope):
    """Intercept of log10 P = c + slope log10 f through binned points (weights 1/err^2)."""
    w = 1.0 / np.asarray(err) ** 2
    return float(np.sum(w * (np.asarray(log_P) - slope * np.asarray(log_f))) / np.sum(w))


def spectrum_figure(spectra):
    """spectra: {label: dict(f, power, power_err, null_power, slope, slope_err, null_slope,
    null_slope_err, fit_fmin, fit_fmax, binned_log_f, binned_log_P, binned_err, segments,
    length, dt, window, info[, drift_null_power, drift_null_slope, drift_null_slope_err, drift_window])},
    one panel each."""
    plt = use_style()
    ncols = min(len(spectra), 2)
    nrows = -(-len(spectra) // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.9 * ncols, 3.4 * nrows), squeeze=False)
    # The drift-aware null's window goes in the suptitle when the panels share it, keeping
    # the legends short enough for the empty corner below the spectra.
    windows = {int(s["drift_window"]) for s in spectra.values() if "drift_null_power" in s}
    shared_window = windows.pop() if len(windows) == 1 else None
    for k, (ax, (label, s)) in enumerate(zip(axes.ravel(), spectra.items())):
        f, P = np.asarray(s["f"])[1:], np.asarray(s["power"])[1:]
        ax.loglog(f, np.asarray(s["null_power"])[1:], color="0.6", lw=0.8,
                  label=f"shuffled null: {s['null_slope']:.2f} ± "
                        f"{s['null_slope_err']:.2f}")
        if "drift_null_power" in s:
            ax.loglog(f, np.asarray(s["drift_null_power"])[1:], color="C2", lw=0.8, alpha=0.8,
                      label="drift-aware null"
                            + ("" if shared_window else f" ({int(s['drift_window'])}-collision "
                                                        "windows)")
                            + f": {s['drift_null_slope']:.2f} ± {s['drift_null_slope_err']:.2f}")
        ax.loglog(f, P, color="C0", lw=0.8, label=r"$\tilde E$")
        bx, by, be = s["binned_log_f"], s["binned_log_P"], s["binned_err"]
        ax.errorbar(10**bx, 10**by, yerr=np.log(10) * 10**by * be, fmt="o", color="C0",
                    ms=3, zorder=3)
        c = fit_line(bx, by, be, s["slope"])
        xf = np.array([s["fit_fmin"], s["fit_fmax"]])
        ax.loglog(xf, 10**c * xf ** s["slope"], color="C1", lw=1.6,
                  label=f"fit: slope {s['slope']:.2f} ± {s['slope_err']:.2f}")
        # 1/f^2 guide, a factor 3 above the data at the lowest frequency.
        ax.loglog(f, 3 * P[0] * (f / f[0]) ** -2.0, "k--", lw=0.8, label="$1/f^2$")
        ax.set_xlabel("$f$ (1 / collision)")
        ax.set_ylabel(r"$S_{\tilde E}(f)$")
        ax.set_title(describe(s["info"]) + f", transient {int(s['info']['transient'])}")
        # The spectra fall from the upper left: the lower left is where they leave room.
        ax.legend(loc="lower left", fontsize=6)
        panel_label(ax, "abcd"[k])
    s = next(iter(spectra.values()))
    fig.suptitle(f"Fig. 4  Power spectrum of $\\tilde E$: {s['length']} samples every "
                 f"{s['dt']:g} collisions, averaged over {s['segments']} runs, "
                 f"{str(s['window']).capitalize()} window"
                 + (f"\nnulls: the increments of log E shuffled (shuffled), or shuffled within "
                    f"{shared_window}-collision windows (drift-aware)" if shared_window else ""))
    return fig
