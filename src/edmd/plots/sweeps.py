"""Maps of the sweeps: where each claim holds over (e, phi) and N, and the mechanism.

Input: the rows of results/tables/sweep_<name>.csv (edmd.pipeline.sweep_table.tidy_rows), as dicts
with numbers as floats. Every figure marks the paper's point (the scenes of the paper's readings, given as
`paper_scenes`) and the verdict of the claim a measure carries.
"""

from __future__ import annotations

import math

import numpy as np

from edmd.pipeline.sweep_table import COLLISIONS, COOLING
from edmd.plots.style import use_style

SYMBOLS = {"reproduced": ("o", "reproduced"), "not reproduced": ("x", "not reproduced"),
           "inconclusive": ("d", "inconclusive")}
LABELS = {
    "eps_over_dilute": r"$\varepsilon\,/\,[(1-e^2)/2N]$",
    "eps_drift": r"drift of $\varepsilon$ between halves (relative)",
    "slope": r"spectral slope of $\tilde E$",
    "slope_excess_shuffled": "slope $-$ shuffled null",
    "slope_excess_drift": "slope $-$ drift-aware null",
    "kurtosis_normalised": r"excess kurtosis of $\tilde v_x$ (per snapshot)",
    "kurtosis_pooled": r"excess kurtosis of $\tilde v_x$ (pooled)",
    "vortex_over_null": "vortex number / shuffled null",
    "vortex_over_control": "vortex number / e = 1 control",
    "tau": r"single-disk relaxation time $\tau$ (collisions)",
    "tau_free_times": r"$\tau$ in mean free times ($N/2$ collisions)",
    "clustering": "cell-occupancy variance / ideal gas",
    "clustering_growth": "growth of occupancy variance (2nd - 1st half)",
    "sk_low": r"$S(k_{\min})$",
    "shear_box_over_critical": r"longest side / ($L_c$/2), shear instability",
}
# Measures whose colour scale centres on the null (diverging); others run from their minimum.
CENTRED = {"eps_over_dilute": 1.0, "eps_drift": 0.0, "slope_excess_shuffled": 0.0,
           "slope_excess_drift": 0.0, "kurtosis_normalised": 0.0, "kurtosis_pooled": 0.0,
           "vortex_over_null": 1.0, "vortex_over_control": 1.0, "clustering_growth": 0.0,
           "slope": -2.0}
# Ratios spanning decades: a log scale symmetric about 1.
LOG_CENTRED = {"vortex_over_null", "vortex_over_control"}


def _label(v):
    return f"{v:.0f}" if abs(v) >= 100 else f"{v:.2g}"


def _finite(x):
    return isinstance(x, float) and math.isfinite(x)


def _select(rows, **match):
    return [r for r in rows if all(r[k] == v for k, v in match.items())]


def _is_paper(r, paper_scenes):
    """The paper's point: a scene of the paper's readings (paper or stationary protocol)."""
    return r["scene"] in paper_scenes


def _protocol(t):
    return f"transient {t:g}/disk"


def phase_map_figure(rows, measures, title, paper_scenes=()):
    """Heat maps over (phi, e): one row of panels per measure, one column per reading and
    transient. Cell text: value; marker: the claim's verdict (o reproduced, x not, ? can't
    tell) or, for a measure without a claim, a dot where it differs from its null by > 2
    standard errors. The paper's point is framed."""
    plt = use_style()
    from matplotlib.colors import LogNorm, Normalize
    from matplotlib.lines import Line2D
    from matplotlib.patches import Rectangle

    es = sorted({r["e"] for r in rows})
    phis = sorted({r["phi"] for r in rows})
    columns = sorted({(r["geometry"], r["transient_per_disk"]) for r in rows},
                     key=lambda c: (c[0] != "tight", c[1]))
    n_rows, n_cols = len(measures), len(columns)
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(2.35 * n_cols + 0.9, 2.2 * n_rows + 0.9),
                             squeeze=False)
    n = sorted({int(r["n_disks"]) for r in rows})
    seeds = sorted({int(r["seeds"]) for r in rows})
    fig.suptitle(f"{title}: N = {', '.join(map(str, n))}, "
                 f"{', '.join(map(str, seeds))} seeds per point, "
                 f"observation {rows[0]['collisions_per_disk']:g} collisions per disk")
    for i, measure in enumerate(measures):
        mrows = _select(rows, measure=measure)
        values = [r["value"] for r in mrows if _finite(r["value"])]
        if not values:
            for ax in axes[i]:
                ax.set_axis_off()
            continue
        centre = CENTRED.get(measure)
        lo, hi = min(values), max(values)
        if measure in LOG_CENTRED and lo > 0:
            span = max(hi, 1 / lo, 1.01)
            norm, cmap = LogNorm(1 / span, span), "RdBu_r"
        elif centre is not None:
            # Diverging, symmetric about the null: equal colours are equal distances.
            span = max(abs(lo - centre), abs(hi - centre)) or 1.0
            norm, cmap = Normalize(centre - span, centre + span), "RdBu_r"
        else:
            norm, cmap = Normalize(lo, hi if hi > lo else lo + 1), "viridis"
        for j, (geometry, transient) in enumerate(columns):
            ax = axes[i][j]
            grid = np.full((len(es), len(phis)), np.nan)
            cells = {}
            for r in _select(mrows, geometry=geometry, transient_per_disk=transient):
                a, b = es.index(r["e"]), phis.index(r["phi"])
                grid[a, b] = r["value"] if _finite(r["value"]) else np.nan
                cells[(a, b)] = r
            image = ax.imshow(grid, origin="lower", cmap=cmap, norm=norm, aspect="auto")
            for (a, b), r in cells.items():
                v = r["value"]
                if _finite(v):
                    ax.text(b, a + 0.22, _label(v), ha="center", va="center", fontsize=5.5)
                verdict = r["verdict"]
                if verdict in SYMBOLS:
                    ax.plot(b, a - 0.18, marker=SYMBOLS[verdict][0], color="k", ms=4,
                            mfc="none", mew=0.8, ls="none")
                elif _finite(v) and _finite(r["error"]) and _finite(r["null"]) and \
                        abs(v - r["null"]) > 2 * r["error"] and r["error"] > 0:
                    ax.plot(b, a - 0.18, marker=".", color="k", ms=3, ls="none")
                if _is_paper(r, paper_scenes):
                    ax.add_patch(Rectangle((b - 0.5, a - 0.5), 1, 1, fill=False, lw=1.6,
                                           ec="k"))
            ax.set_xticks(range(len(phis)), [f"{p:g}" for p in phis])
            ax.set_yticks(range(len(es)), [f"{e:g}" for e in es])
            ax.tick_params(top=False, right=False, length=2)
            if i == 0:
                ax.set_title(f"{geometry}, {_protocol(transient)}", fontsize=8)
            if i == n_rows - 1:
                ax.set_xlabel(r"$\phi$")
            if j == 0:
                ax.set_ylabel("e")
        bar = fig.colorbar(image, ax=list(axes[i]), fraction=0.025, pad=0.01)
        bar.set_label(LABELS.get(measure, measure), fontsize=7)
    handles = [Line2D([], [], marker=m, color="k", mfc="none", ls="none", label=label)
               for m, label in SYMBOLS.values()]
    handles += [Line2D([], [], marker=".", color="k", ls="none",
                       label="> 2 s.e. from its null (no claim)"),
                Line2D([], [], marker="s", mfc="none", mec="k", ms=8, ls="none",
                       label="the paper's point")]
    fig.legend(handles=handles, loc="outside lower center", ncol=len(handles))
    return fig


def size_figure(rows, measures, title, paper_scenes=()):
    """Measure vs N per reading (filled: e < 1, open: the e = 1 control), with standard
    errors over seeds, the null as a dashed line and the verdict as the marker's edge; the
    paper's point (N = 256, e = 0.5) ringed."""
    plt = use_style()
    from matplotlib.lines import Line2D

    cols = 3
    n_rows = math.ceil(len(measures) / cols)
    fig, axes = plt.subplots(n_rows, cols, figsize=(7.2, 2.3 * n_rows + 0.6), squeeze=False)
    colours = {"tight": "C0", "literal": "C1"}
    seeds = sorted({int(r["seeds"]) for r in rows})
    seeds_text = (f"{seeds[0]}" if len(seeds) == 1 else f"{seeds[0]}-{seeds[-1]}")
    equal = [r for r in rows if r.get("family", COLLISIONS) == COLLISIONS]
    cooled = any(r.get("family") == COOLING for r in rows)
    fig.suptitle(f"{title}: phi = {rows[0]['phi']:g}, {seeds_text} seeds per point, "
                 f"transient {equal[0]['transient_per_disk']:g} + observation "
                 f"{equal[0]['collisions_per_disk']:g} collisions per disk")
    styles = {(COLLISIONS, False): dict(marker="o", ls="-"),
              (COOLING, False): dict(marker="^", ls="-."),
              (COLLISIONS, True): dict(marker="s", ls=":", mfc="white")}
    for k, measure in enumerate(measures):
        ax = axes[k // cols][k % cols]
        for geometry, colour in colours.items():
            for (family, elastic), style in styles.items():
                pts = sorted((r for r in _select(rows, measure=measure, geometry=geometry)
                              if (r["e"] == 1.0) == elastic and _finite(r["value"])
                              and r.get("family", COLLISIONS) == family),
                             key=lambda r: r["n_disks"])
                if family == COOLING and pts:  # from the point whose cooling they match
                    refs = {r["reference_n"] for r in pts}
                    pts = sorted(pts + [
                        r for r in _select(rows, measure=measure, geometry=geometry)
                        if r["e"] < 1 and r.get("family", COLLISIONS) == COLLISIONS
                        and r["n_disks"] in refs], key=lambda r: r["n_disks"])
                if not pts:
                    continue
                n = [r["n_disks"] for r in pts]
                v = [r["value"] for r in pts]
                err = [r["error"] if _finite(r["error"]) else 0 for r in pts]
                ax.errorbar(n, v, yerr=err, color=colour, lw=1,
                            **{"mfc": colour, **style})
                nulls = [r["null"] for r in pts]
                if not elastic and family == COLLISIONS and all(_finite(x) for x in nulls):
                    ax.plot(n, nulls, color=colour, ls="--", lw=0.8)
                for r in pts:
                    if r["verdict"] == "not reproduced":
                        ax.plot(r["n_disks"], r["value"], "x", color="k", ms=5)
                    if _is_paper(r, paper_scenes):
                        ax.plot(r["n_disks"], r["value"], "o", mfc="none", mec="k", ms=9,
                                mew=1.0)
        if measure == "shear_box_over_critical":
            ax.axhline(1.0, color="0.4", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel("N")
        ax.set_title(LABELS.get(measure, measure), fontsize=7.5)
    for k in range(len(measures), n_rows * cols):
        axes[k // cols][k % cols].set_axis_off()
    handles = [Line2D([], [], color=c, marker="o", label=f"{g}, e = {rows_e(rows)}")
               for g, c in colours.items()]
    if cooled:
        handles.append(Line2D([], [], color="0.3", marker="^", ls="-.",
                              label="equal cooling (ln E lost as at the base N)"))
    handles += [Line2D([], [], color="0.3", marker="s", mfc="white", ls=":",
                       label="e = 1 control"),
                Line2D([], [], color="0.3", ls="--", label="null model"),
                Line2D([], [], color="k", marker="x", ls="none", label="claim not reproduced"),
                Line2D([], [], marker="o", mfc="none", mec="k", ms=9, ls="none",
                       label="the paper's point")]
    fig.legend(handles=handles, loc="outside lower center", ncol=3)
    return fig


def rows_e(rows):
    es = sorted({r["e"] for r in rows if r["e"] < 1})
    return ", ".join(f"{e:g}" for e in es)


def mechanism_figure(points, eddy_points, stats, paper_scenes=()):
    """(a) drift of eps vs growth of clustering along n_col; (b) excess kurtosis vs
    clustering over its e = 1 control; (c) eddy measure vs box over the shear-instability
    length. points / eddy_points: dicts of the measures per point (value, error), e,
    geometry, sweep, transient_per_disk, n_disks; stats: correlations to print."""
    plt = use_style()
    fig, axes = plt.subplots(1, 3, figsize=(9.0, 3.3))
    markers = {"tight": "o", "literal": "^"}
    cmap = plt.get_cmap("viridis")
    first = min(p["transient_per_disk"] for p in [*points, *eddy_points])

    def ring(ax, p, x, y):
        if p["scene"] in paper_scenes and _finite(x) and _finite(y):
            ax.plot(x, y, "o", mfc="none", mec="k", ms=8, mew=1.0)

    def colour(e):
        return cmap(0.9 * e)

    def scatter(ax, x, y, xerr=None):
        """Each point's measure y against x, with error bars; open: the longer transient."""
        for p in points:
            if not (_finite(p[x]) and _finite(p[y])):
                continue
            ax.errorbar(p[x], p[y], xerr=p[xerr] if xerr else None, yerr=p[f"{y}_err"],
                        fmt=markers[p["geometry"]], color=colour(p["e"]), ms=3, lw=0.5,
                        mfc="none" if p["transient_per_disk"] > first else colour(p["e"]))
            ring(ax, p, p[x], p[y])

    ax = axes[0]
    scatter(ax, "clustering_growth", "eps_drift", xerr="clustering_growth_err")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.axvline(0, color="0.6", lw=0.6)
    ax.set_xlabel("growth of occupancy variance\n(2nd - 1st half, over ideal gas)")
    ax.set_ylabel(r"relative drift of $\varepsilon$")
    ax.set_title(f"(a) drift of eps vs clustering growth\nSpearman {stats['drift_r']:.2f}, "
                 f"p = {stats['drift_p']:.2g}, {stats['drift_n']:g} points", fontsize=8)
    ax = axes[1]
    scatter(ax, "clustering_excess", "kurtosis_normalised")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.axvline(1, color="0.6", lw=0.6)
    ax.set_xscale("log")
    ax.set_xlabel("occupancy variance\nover its e = 1 control")
    ax.set_ylabel(r"excess kurtosis of $\tilde v_x$ (per snapshot)")
    ax.set_title(f"(b) kurtosis vs clustering\nSpearman {stats['kurt_r']:.2f}, "
                 f"p = {stats['kurt_p']:.2g}, {stats['kurt_n']:g} points", fontsize=8)
    ax = axes[2]
    for p in eddy_points:
        x, y = p["shear_box_over_critical"], p["vortex_over_control"]
        if not (_finite(x) and _finite(y)) or x <= 0:
            continue
        ax.errorbar(x, y, yerr=p["vortex_over_control_err"], fmt=markers[p["geometry"]],
                    color="C1" if p["sweep"] == "size" else colour(p["e"]), ms=3, lw=0.5,
                    mfc="none" if p["transient_per_disk"] > first else None)
        ring(ax, p, x, y)
    ax.axvline(1, color="0.3", lw=0.8, ls="--")
    ax.axhline(1, color="0.6", lw=0.6)
    ax.set_xscale("log")
    ax.set_xlabel(r"longest box side / ($L_c$ / 2)")
    ax.set_ylabel("vortex number / e = 1 control")
    ax.set_title(f"(c) eddies vs shear instability (red: N sweep)\nSpearman "
                 f"{stats['eddy_r']:.2f}, p = {stats['eddy_p']:.2g}, {stats['eddy_n']:g} "
                 "points", fontsize=8)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, 1 / 0.9))
    bar = fig.colorbar(sm, ax=list(axes), fraction=0.02, pad=0.01)
    bar.set_label("e", fontsize=8)
    fig.text(0.5, -0.01, "filled: the paper's transient, open: the longer (stationary) one; "
             "o tight, ^ literal reading; dashed: predicted onset; ringed: the paper's point", ha="center", va="top",
             fontsize=7)
    return fig
