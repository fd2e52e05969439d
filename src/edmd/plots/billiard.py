"""Fig. 7: one disk caged by six fixed neighbours, a dispersing billiard."""

from __future__ import annotations

import numpy as np

from edmd.plots.labels import panel_label
from edmd.plots.style import use_style


def billiard_figure(phi, cage, region, trajectory, area, mean_free_path):
    """cage [6, 2] fixed centres; region [n, 2] boundary of the reachable set of the moving
    centre; trajectory [m, 2] polyline of the moving centre; area and mean free path of the
    region (numbers for the caption). Left: the cage; right: the reachable region enlarged."""
    from matplotlib.patches import Circle, Polygon

    plt = use_style()
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(7.2, 3.9))
    for k, c in enumerate(cage):
        ax.add_patch(Circle(c, 1.0, fc="0.85", ec="k", lw=0.8,
                            label="fixed neighbours (radius a)" if k == 0 else None))
    for target in (ax, zoom):
        for k, c in enumerate(cage):
            target.add_patch(Circle(c, 2.0, fill=False, ec="0.55", lw=0.6, ls=":",
                                    label="excluded for the centre (2a)" if k == 0 else None))
        target.add_patch(Polygon(region, closed=True, fill=False, ec="C1", lw=1.4, ls="--",
                                 label="region the centre can reach"))
        target.plot(trajectory[:, 0], trajectory[:, 1], color="C0", lw=0.6,
                    label=f"trajectory of the centre ({len(trajectory) - 1} bounces)")
        target.set_aspect("equal")
        target.set_xlabel("$x / a$")
        target.set_ylabel("$y / a$")
    ax.add_patch(Circle(trajectory[0], 1.0, fc="C0", alpha=0.35, ec="C0", lw=0.8,
                        label="moving disk (start)"))
    lim = 2.0 * phi + 1.2
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    rho = float(np.max(np.hypot(region[:, 0], region[:, 1])))
    ax.add_patch(plt.Rectangle((-1.3 * rho, -1.3 * rho), 2.6 * rho, 2.6 * rho, fill=False,
                               ec="k", lw=0.6))
    zoom.set_xlim(-1.3 * rho, 1.3 * rho)
    zoom.set_ylim(-1.3 * rho, 1.3 * rho)
    zoom.set_title("enlarged (square in (a))")
    ax.set_title("cage of six fixed disks")
    handles, labels = [], []
    for a in (ax, zoom):
        for h, lab in zip(*a.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    # Below the panels, in room the constrained layout keeps for it (clear of the x labels).
    fig.legend(handles, labels, loc="outside lower center", ncol=3)
    panel_label(ax, "a")
    panel_label(zoom, "b")
    fig.suptitle(f"Fig. 7  Dispersing billiard on the tight lattice, $\\phi$ = {phi:g}: "
                 f"reachable area {area:.4f} $a^2$, mean free path {mean_free_path:.3f} a")
    return fig
