"""Supplementary Fig. S1: single-disk spectra of v~_x and their Lorentzian fits, the paper's
run against its elastic control."""

from __future__ import annotations

import numpy as np

from edmd.plots.labels import describe_pair, panel_label
from edmd.plots.limits import lowest_positive
from edmd.plots.style import use_style


def lorentzian_figure(rows):
    """rows: list of dicts(paper=spectrum, control=spectrum), one panel per reading.
    A spectrum: f, power, tau, tau_err, A, fit_fmax, series, dt, info."""
    plt = use_style()
    fig, axes = plt.subplots(1, len(rows), figsize=(3.6 * len(rows), 3.3), squeeze=False)
    for k, (ax, row) in enumerate(zip(axes[0], rows)):
        low = lowest_positive(*(np.asarray(row[r]["power"])[1:] for r in ("paper", "control")))
        for role, colour in (("paper", "C0"), ("control", "C1")):
            s = row[role]
            f, P = np.asarray(s["f"])[1:], np.asarray(s["power"])[1:]
            slow = (f"; slow weight {float(s['slow_weight']):.2f}" if "slow_weight" in s else "")
            ax.loglog(f, P, color=colour, lw=0.8, alpha=0.8,
                      label=f"e = {s['info']['e']:g} ({int(s['series'])} disk traces{slow})")
            tau = float(s["tau"])
            ax.loglog(f, float(s["A"]) / (1 + (2 * np.pi * f * tau) ** 2), "--", color=colour,
                      lw=1.2, label=f"Lorentzian, $\\tau$ = {tau:.0f} ± "
                                    f"{float(s['tau_err']):.0f} collisions")
        ax.axvline(float(row["paper"]["fit_fmax"]), color="0.6", lw=0.6, ls=":")
        ax.set_xlabel("$f$ (1 / collision)")
        ax.set_ylabel(r"$S_{u_x}(f)$, $u_x = v_x / \sqrt{E(n)/N}$")
        ax.set_title(describe_pair(row["paper"]["info"], row["control"]["info"]), fontsize=7.5)
        ax.set_ylim(bottom=0.1 * low)  # room for the legend below the high-frequency tail
        ax.legend(loc="lower left", fontsize=6.5)
        panel_label(ax, "abcd"[k])
    fig.suptitle(r"Fig. S1  Power spectrum of one disk's $v_x$ over the instantaneous rms: "
                 r"Lorentzian "
                 r"$A / (1 + (2\pi f \tau)^2)$, fitted below the dotted line")
    return fig
