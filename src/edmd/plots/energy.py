"""Figs. 2 and 3: E(n_col) on a log scale, and the scaled energy E~ = E exp(eps n_col)."""

from __future__ import annotations

import numpy as np

from edmd.plots.labels import collisions_axis, describe, panel_label
from edmd.plots.style import use_style


def thin(n_points, most=2000):
    """Stride that leaves at most `most` points of a line (a plot cannot show more)."""
    return max(1, -(-n_points // most))


def _panels(plt, n, height=3.2):
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n, height), squeeze=False)
    return fig, list(axes[0])


def energy_figure(series):
    """series: {label: dict(n_col [n], log_E [S, n], eps [S], transient, info[, seeds [S]])},
    one panel each.

    log E is plotted relative to the initial energy, E / E(0), so long runs never underflow
    until E / E(0) < 1e-300."""
    plt = use_style()
    fig, axes = _panels(plt, len(series))
    for k, (ax, (label, s)) in enumerate(zip(axes, series.items())):
        n, log_E = np.asarray(s["n_col"]), np.asarray(s["log_E"])
        rel = log_E - log_E[:, :1]
        step = thin(n.size)
        n, rel = n[::step], rel[:, ::step]
        for row in rel[1:]:
            ax.plot(n, np.exp(row), color="0.7", lw=0.6)
        ax.plot(n, np.exp(rel[0]), color="C0", lw=1.0,
                label=f"seed {s['seeds'][0]} of {len(rel)}" if "seeds" in s
                else f"first of {len(rel)} seeds")
        eps = float(np.mean(s["eps"]))
        t0 = s["transient"]
        i0 = np.searchsorted(n, t0)
        guide = np.exp(np.mean(rel[:, i0]) - eps * (n - t0))
        ax.plot(n, guide, "--", color="C1", lw=1.0,
                label=f"$\\exp(-\\varepsilon n_{{col}})$, $\\varepsilon$ = {eps:.4g}")
        if t0 > 0:
            ax.axvspan(0, t0, fc="0.9", ec="0.6", lw=0.6, label="transient (discarded)")
        ax.set_yscale("log")
        ax.set_xlim(0, n[-1])
        ax.set_xlabel(collisions_axis(s["info"]))
        ax.set_ylabel("$E(n_{col}) / E(0)$")
        ax.set_title(describe(s["info"]))
        ax.legend(loc="lower left")
        panel_label(ax, "abcd"[k])
    fig.suptitle("Fig. 2  Total kinetic energy decays exponentially in $n_{col}$")
    return fig


def scaled_energy_figure(series):
    """series: {label: dict(n_col, log_E_scaled [S, n], transient, info[, seeds [S]])}: E~ / <E~>
    over the observation, every seed thin, the first bold, with the mean and +-1 standard
    deviation."""
    plt = use_style()
    fig, axes = _panels(plt, len(series))
    for k, (ax, (label, s)) in enumerate(zip(axes, series.items())):
        n = np.asarray(s["n_col"])
        keep = n >= s["transient"]
        n = n[keep]
        log_tilde = np.asarray(s["log_E_scaled"])[:, keep]
        tilde = np.exp(log_tilde - log_tilde.max(axis=1, keepdims=True))
        tilde /= tilde.mean(axis=1, keepdims=True)
        step = thin(n.size)
        n, tilde = n[::step], tilde[:, ::step]
        for row in tilde[1:]:
            ax.plot(n, row, color="0.75", lw=0.5)
        ax.plot(n, tilde[0], color="C0", lw=0.9,
                label=f"seed {s['seeds'][0]}" if "seeds" in s else "first seed")
        spread = float(tilde.std(axis=1).mean())
        ax.axhline(1.0, color="C1", lw=1.0, label=r"$\langle \tilde E \rangle$")
        ax.axhspan(1 - spread, 1 + spread, color="C1", alpha=0.12, lw=0,
                   label=f"± rms fluctuation ({100 * spread:.0f}% of the mean)")
        ax.set_xlim(n[0], n[-1])
        ax.set_ylim(bottom=0)
        ax.set_xlabel(collisions_axis(s["info"]))
        ax.set_ylabel(r"$\tilde E / \langle \tilde E \rangle$,  $\tilde E = E\,"
                      r"e^{\varepsilon n_{col}}$")
        ax.set_title(describe(s["info"]))
        ax.legend(loc="upper left", fontsize=7)
        panel_label(ax, "abcd"[k])
    fig.suptitle(r"Fig. 3  Scaled energy $\tilde E$: fluctuations comparable to the mean"
                 " (eps per run, each run / its mean)")
    return fig
