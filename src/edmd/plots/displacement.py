"""Fig. 6: displacement vectors x_i(n + dn) - x_i(n) over the box, with coarse vorticity."""

from __future__ import annotations

import numpy as np

from edmd.plots.labels import describe, panel_label
from edmd.plots.style import use_style


def _panel(fig, ax, d, title):
    from matplotlib.patches import Rectangle

    w, h = float(d["box_width"]), float(d["box_height"])
    om = np.asarray(d["vorticity"], dtype=float)
    scale = np.nanmax(np.abs(om)) or 1.0
    xc, yc = np.asarray(d["x_cells"]), np.asarray(d["y_cells"])
    x_edges = np.linspace(0, w, xc.size + 1)
    y_edges = np.linspace(0, h, yc.size + 1)
    mesh = ax.pcolormesh(x_edges, y_edges, om, cmap="RdBu_r", vmin=-scale, vmax=scale,
                         alpha=0.55, shading="flat")
    p, u = np.asarray(d["positions"]), np.asarray(d["displacements"])
    ax.quiver(p[:, 0], p[:, 1], u[:, 0], u[:, 1], angles="xy", scale_units="xy", scale=1.0,
              width=0.004, headwidth=3.5, color="k")
    ax.add_patch(Rectangle((0, 0), w, h, fill=False, lw=1.5, ec="k"))
    ax.set_xlim(-2, w + 2)
    ax.set_ylim(-2, h + 2)
    ax.set_aspect("equal")
    ax.set_xlabel("$x / a$")
    ax.set_ylabel("$y / a$")
    ax.set_title(title, fontsize=7.5)
    cb = fig.colorbar(mesh, ax=ax, shrink=0.85, pad=0.02, aspect=30)
    cb.set_label(r"coarse-grained vorticity $\omega$", fontsize=7)


def displacement_figure(rows):
    """rows: list of dicts(paper=field, control=field), one row per geometry reading.
    A field: positions, displacements [N, 2], box_width, box_height, x_cells, y_cells,
    vorticity [ny, nx], n_start, n_end, seed, ratio_mean, ratio_err, info, and (the eddy number
    of analysis.displacement.vortex_number) vortex_mean, vortex_err, vortex_null_mean, levels."""
    plt = use_style()
    aspects = [float(r["paper"]["box_height"]) / float(r["paper"]["box_width"]) for r in rows]
    fig, axes = plt.subplots(len(rows), 2, figsize=(7.4, 2.9 * sum(aspects) + 1.1 * len(rows)),
                             squeeze=False, gridspec_kw={"height_ratios": aspects})
    for k, row in enumerate(rows):
        for j, role in enumerate(("paper", "control")):
            d = row[role]
            # One short line each: a line wider than the axes would run over the panel label.
            title = (f"{describe(d['info'])}\nseed {int(d['seed'])}, $n$ = {int(d['n_start'])}"
                     f"-{int(d['n_end'])}\neddy number $R$ = "
                     + (f"{float(d['vortex_mean']):.0f} ± {float(d['vortex_err']):.0f}"
                        if "vortex_mean" in d else "n/a")
                     + (f" (null {float(d['vortex_null_mean']):.1f})"
                        if "vortex_null_mean" in d else ""))
            _panel(fig, axes[k, j], d, title)
            panel_label(axes[k, j], "abcdef"[2 * k + j])
    d = rows[0]["paper"]
    fig.suptitle(f"Fig. 6  Displacements $x_i(n+\\delta n) - x_i(n)$, "
                 f"$\\delta n$ = {int(d['n_end'] - d['n_start'])} collisions (arrows to scale)\n"
                 "colour: coarse-grained vorticity; $R$: normalised angular momentum of the "
                 f"displacements at the best of {int(d['levels'])} scales\nover that of "
                 "shuffled displacements "
                 "(mean ± s.e. over seeds; no eddies: $R$ = null)")
    return fig
