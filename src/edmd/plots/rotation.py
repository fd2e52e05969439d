"""Fig. S2: rough disks that rotate against the paper's disks, which do not.

Per geometry reading: the translational and rotational energies along n_col, the spectrum of
E~, the per-snapshot-normalised PDF of v~_x, and the eddy measure (vortex number) of every
scene with its elastic control.
"""

from __future__ import annotations

import numpy as np

from edmd.plots.labels import collisions_axis, panel_label
from edmd.plots.limits import lowest_positive
from edmd.plots.style import use_style


def label_of(info: dict) -> str:
    """'e = 0.5 (no rotation)' or 'kappa = 0.5, beta = -0.5' (mathtext)."""
    if "kappa" in info:
        return f"$\\kappa$ = {info['kappa']:g}, $\\beta$ = {info['beta']:g}"
    return f"e = {info['e']:g}, no rotation"


def _energies(ax, energies):
    for s in energies:
        n = np.asarray(s["n_col"])
        log_e = np.asarray(s["log_E"])
        per_disk = np.log(s["info"]["n_disks"])
        colour = s["colour"]
        if "log_E_rot" in s:
            log_rot = np.asarray(s["log_E_rot"])
            with np.errstate(divide="ignore", invalid="ignore"):
                log_tr = log_e + np.log1p(-np.exp(log_rot - log_e))
            ax.plot(n, (log_tr.mean(axis=0) - per_disk) / np.log(10), color=colour, lw=0.9,
                    label=label_of(s["info"]) + r": $E_{tr}$")
            ax.plot(n[1:], (log_rot[:, 1:].mean(axis=0) - per_disk) / np.log(10),
                    color=colour, lw=0.9, ls="--", label=r"$E_{rot}$")  # E_rot(0) = 0
        else:
            ax.plot(n, (log_e.mean(axis=0) - per_disk) / np.log(10), color=colour, lw=0.9,
                    label=label_of(s["info"]) + ": $E$")
    ax.set_xlabel(collisions_axis(*(s["info"] for s in energies)))
    ax.set_ylabel(r"$\log_{10}(E / N)$ (mean of log over seeds)")
    ax.legend(fontsize=5.5, loc="lower left")


def _spectra(ax, spectra):
    low = lowest_positive(*(np.asarray(s["power"])[1:] for s in spectra))
    for s in spectra:
        f, p = np.asarray(s["f"])[1:], np.asarray(s["power"])[1:]
        ax.loglog(f, p, color=s["colour"], lw=0.8,
                  label=f"{label_of(s['info'])}: slope {float(s['slope']):.2f} ± "
                        f"{float(s['slope_err']):.2f}")
    ax.loglog(f, 3 * p[0] * (f / f[0]) ** -2.0, "k:", lw=0.8, label="$1/f^2$")
    ax.set_xlabel("$f$ (1 / collision)")
    ax.set_ylabel(r"$S_{\tilde E}(f)$")
    ax.set_ylim(bottom=0.05 * low)  # room for the legend below the high-frequency tail
    ax.legend(fontsize=5.5, loc="lower left")


def _pdfs(ax, pdfs):
    v = np.asarray(pdfs[0]["v"])
    for k, s in enumerate(pdfs):
        d = np.asarray(s["density_normalised"])
        ok = d > 0
        ax.semilogy(np.asarray(s["v"])[ok], d[ok], marker="os^vD<>"[k % 7], ms=2.5, lw=0.6,
                    mfc="none", color=s["colour"],
                    label=f"{label_of(s['info'])}{' (control)' if s.get('control') else ''}: "
                          f"kurtosis {float(s['kurtosis_normalised']):.2f} ± "
                          f"{float(s['kurtosis_normalised_err']):.2f}")
    ax.semilogy(v, np.exp(-0.5 * v ** 2) / np.sqrt(2 * np.pi), "k:", lw=0.8, label="Gaussian")
    low = lowest_positive(*(s["density_normalised"] for s in pdfs))
    ax.set_ylim(0.3 * low, 150)  # headroom for the legend above the data
    ax.set_xlabel(r"$\tilde v_x / \sigma$ (each snapshot over its own rms)")
    ax.set_ylabel(r"PDF of $\tilde v_x$")
    ax.legend(fontsize=5, loc="upper center", ncol=1)


def _eddies(ax, eddies):
    names = [label_of(e["info"]) + ("\n(control)" if e.get("control") else "") for e in eddies]
    x = np.arange(len(eddies))
    ax.bar(x, [e["vortex_number"] for e in eddies], yerr=[e["vortex_number_err"] for e in eddies],
           color=[e["colour"] for e in eddies], capsize=2, width=0.6)
    ax.axhline(eddies[0]["vortex_null_mean"], color="k", lw=0.8, ls=":",
               label="shuffled null")
    ax.set_xticks(x, names, rotation=35, ha="right", fontsize=5.5)
    ax.set_ylabel("vortex number (eddy measure)")
    ax.legend(fontsize=5.5, loc="upper right")
    top = max(e["vortex_number"] + e["vortex_number_err"] for e in eddies)
    ax.set_ylim(0, 1.3 * top)


def _lengths(rows) -> str:
    """The transient and observation of the runs shown, stated once if all share them."""
    infos = [e["info"] for row in rows for e in row["eddies"]]
    transients = sorted({int(i["transient"]) for i in infos})
    observed = sorted({int(i["collisions"]) for i in infos})
    return (f"transient {' / '.join(map(str, transients))}, "
            f"{' / '.join(map(str, observed))} collisions observed")


def rotation_figure(rows):
    """rows: one dict per geometry reading with `reading`, `info` (the paper scene's),
    `energies` (dicts n_col, log_E [S, n] (, log_E_rot), info), `spectra` (spectrum.npz
    dicts + info), `pdfs` (pdf.npz dicts + info, control flag), `eddies` (displacement table
    rows + info, control flag)."""
    plt = use_style()
    fig, axes = plt.subplots(len(rows), 4, figsize=(13.0, 3.4 * len(rows)), squeeze=False)
    letters = iter("abcdefghijklmnop")
    for row, ax_row in zip(rows, axes):
        # One colour per scene in every panel (the PDFs and eddies show them all).
        by_scene = {s["info"]["scene"]: f"C{k}" for k, s in enumerate(row["eddies"])}
        for key in ("energies", "spectra", "pdfs", "eddies"):
            for s in row[key]:
                s["colour"] = by_scene[s["info"]["scene"]]
        p = row["info"]
        where = (f"{p['geometry']} reading, $\\phi$ = {p['phi']:g}, $\\alpha$ = r = {p['r']:g}, "
                 f"N = {p['n_disks']}, {p['seeds']} seeds")
        for ax, draw, data, what in (
                (ax_row[0], _energies, row["energies"], "translational and rotational energy"),
                (ax_row[1], _spectra, row["spectra"], r"spectrum of $\tilde E$"),
                (ax_row[2], _pdfs, row["pdfs"], r"PDF of $\tilde v_x$"),
                (ax_row[3], _eddies, row["eddies"], "eddies" + (
                    f" over dn = {int(row['eddies'][0]['lag_snapshots'])} snapshots"
                    if "lag_snapshots" in row["eddies"][0] else ""))):
            draw(ax, data)
            ax.set_title(f"{what}\n{where}", fontsize=7)
            panel_label(ax, next(letters))
    rough = [e["info"] for row in rows for e in row["eddies"] if "kappa" in e["info"]]
    kappas = ", ".join(sorted({f"{i['kappa']:g}" for i in rough}))
    betas = ", ".join(f"{b:g}" for b in sorted({i["beta"] for i in rough}))
    plain = ", ".join(f"{x:g}" for x in sorted({e["info"]["e"] for row in rows
                                                for e in row["eddies"]
                                                if "kappa" not in e["info"]}))
    fig.suptitle("Fig. S2  Rough disks that rotate (I = $\\kappa$ m a$^2$, $\\kappa$ = "
                 f"{kappas}; roughness $\\beta$ = {betas}) against the paper's disks (no "
                 f"rotation, e = {plain}); {_lengths(rows)}")
    return fig
