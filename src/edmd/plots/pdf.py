"""Fig. 5: PDF of v~_x, the paper's run against its elastic control, pooled and per-snapshot
normalised."""

from __future__ import annotations

import numpy as np

from edmd.plots.labels import describe_pair, panel_label
from edmd.plots.limits import lowest_positive
from edmd.plots.style import use_style


def _gauss(v, sigma):
    return np.exp(-0.5 * (v / sigma) ** 2) / (np.sqrt(2 * np.pi) * sigma)


def _laplace(v, b):
    return np.exp(-np.abs(v) / b) / (2 * b)


def _panel(ax, paper, control, suffix, title):
    v = np.asarray(paper["v"])
    fine = np.linspace(v[0], v[-1], 400)
    for data, colour, marker in ((paper, "C0", "o"), (control, "C1", "s")):
        d, err = np.asarray(data["density" + suffix]), np.asarray(data["error" + suffix])
        ok = d > 0
        k = data["kurtosis" + ("_normalised" if suffix else "_pooled")]
        ke = data["kurtosis" + ("_normalised_err" if suffix else "_pooled_err")]
        ax.errorbar(v[ok], d[ok], yerr=err[ok], fmt=marker, color=colour, ms=3, mfc="none",
                    label=f"e = {data['info']['e']:g}: excess kurtosis {k:.2f} ± {ke:.2f}")
    e = f"e = {paper['info']['e']:g}"
    ax.semilogy(fine, _gauss(fine, paper["gauss_sigma" + suffix]), color="C2", lw=1.0,
                label=f"Gaussian fit ({e})")
    ax.semilogy(fine, _laplace(fine, paper["exp_b" + suffix]), color="k", lw=0.7,
                label=f"exponential fit ({e})")
    ax.set_ylim(0.3 * lowest_positive(paper["density" + suffix]), 60)  # room for the legend
    ax.set_xlabel(r"$\tilde v_x / \sigma$")
    ax.set_ylabel(r"PDF of $\tilde v_x$")
    ax.set_title(title)
    ax.legend(loc="upper center", ncol=2, fontsize=5.5, columnspacing=0.6, handlelength=1.2,
              borderaxespad=0.3)


def pdf_figure(rows):
    """rows: list of dicts(paper=pdf dict, control=pdf dict), one row per geometry reading.
    A pdf dict: v, density, error, density_normalised, error_normalised, gauss_sigma, exp_b,
    gauss_sigma_normalised, exp_b_normalised, kurtosis_pooled(_err),
    kurtosis_normalised(_err), snapshots, info."""
    plt = use_style()
    fig, axes = plt.subplots(len(rows), 2, figsize=(7.2, 3.3 * len(rows)), squeeze=False)
    for k, row in enumerate(rows):
        p, c = row["paper"], row["control"]
        what = describe_pair(p["info"], c["info"])
        _panel(axes[k, 0], p, c, "", f"pooled over {p['snapshots']} snapshots\n{what}")
        _panel(axes[k, 1], p, c, "_normalised", f"each snapshot's $\\tilde v_x$ / its rms\n{what}")
        panel_label(axes[k, 0], "abcdef"[2 * k])
        panel_label(axes[k, 1], "abcdef"[2 * k + 1])
    fig.suptitle(r"Fig. 5  PDF of the scaled velocity $\tilde v_x = v_x e^{\varepsilon n/2}$,"
                 r" in units of its rms $\sigma$")
    return fig
