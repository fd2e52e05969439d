"""Fig. 1: the box, dense (phi = 1) and expanded, for both readings of the paper's height."""

from __future__ import annotations

from edmd.plots.labels import panel_label
from edmd.plots.style import use_style


def _disks(ax, positions, **style):
    from matplotlib.collections import EllipseCollection

    ax.add_collection(EllipseCollection(
        2.0, 2.0, 0.0, units="xy", offsets=positions, offset_transform=ax.transData, **style))


def _outline(ax, width, height, **style):
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((0.0, 0.0), width, height, fill=False, **style))


def box_figure(panels):
    """panels: list of dicts with `reading`, `lx`, `ly` and `dense`, `expanded`, each a dict
    (phi, positions [N, 2], width, height, area_fraction). One panel per reading."""
    plt = use_style()
    widths = [max(p["expanded"]["width"], p["dense"]["width"]) for p in panels]
    heights = [max(p["expanded"]["height"], p["dense"]["height"]) for p in panels]
    fig, axes = plt.subplots(1, len(panels), figsize=(3.4 * len(panels), 3.6),
                             gridspec_kw={"width_ratios": [w / h for w, h in
                                                           zip(widths, heights)]})
    axes = [axes] if len(panels) == 1 else list(axes)
    for k, (ax, p) in enumerate(zip(axes, panels)):
        dense, expanded = p["dense"], p["expanded"]
        _disks(ax, expanded["positions"], facecolors="none", edgecolors="0.55",
               linewidths=0.6, linestyles="--")
        _disks(ax, dense["positions"], facecolors="0.82", edgecolors="k", linewidths=0.6)
        _outline(ax, dense["width"], dense["height"], linewidth=2.0, edgecolor="k",
                 label=f"dense, $\\phi$ = {dense['phi']:g} "
                       f"(area fraction {dense['area_fraction']:.3f})")
        _outline(ax, expanded["width"], expanded["height"], linewidth=1.2, edgecolor="C1",
                 linestyle="--", label=f"expanded, $\\phi$ = {expanded['phi']:g} "
                                       f"(area fraction {expanded['area_fraction']:.3f})")
        ax.set_xlim(-1, widths[k] + 1)
        ax.set_ylim(-1, heights[k] + 1)
        ax.set_aspect("equal")
        ax.set_xlabel("$x / a$")
        ax.set_ylabel("$y / a$")
        ax.set_title(f"{p['reading']} reading\n$l_x$ = {p['lx']}, $l_y$ = {p['ly']}, "
                     f"N = {p['lx'] * p['ly']}")
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=1)
        panel_label(ax, "ab"[k])
    fig.suptitle("Fig. 1  Box of width $(2l_x+1)a\\phi$: tight height "
                 "$(2+\\sqrt{3}(l_y-1))a\\phi$, literal height $2\\sqrt{3}(l_y-1)a\\phi$")
    return fig
