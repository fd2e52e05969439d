"""Figures of the benchmarks: run time against error, engine accuracy, throughput,
pipeline wall time and the stress runs. Each function takes the rows its CSV holds."""

from __future__ import annotations

import math

import numpy as np

from edmd.plots.labels import panel_label
from edmd.plots.style import use_style

ESTIMATORS = (
    ("eps", r"$\varepsilon$ (per collision)"),
    ("slope", r"spectral exponent of $\tilde E$"),
    ("kurtosis", r"excess kurtosis of $\tilde v_x$"),
)


def _col(rows, key):
    return np.array([r[key] for r in rows], dtype=float)


def estimator_figure(rows, paper_length: int, paper_runs: int):
    """Error bar (std over independent k-run estimates) against CPU seconds: one panel per
    estimator and reading, one line per collisions-per-run (points: k runs), the paper's
    protocol starred, and the 1/sqrt(cost) line through it."""
    plt = use_style()
    readings = list(dict.fromkeys(r["reading"] for r in rows))
    # Wide enough that each two-line title fits over its panel, clear of the panel label.
    fig, axes = plt.subplots(len(readings), 3, figsize=(8.6, 2.5 * len(readings) + 0.3),
                             squeeze=False)
    lengths = sorted({int(r["length"]) for r in rows})
    cmap = plt.get_cmap("viridis")
    for a, reading in enumerate(readings):
        mine = [r for r in rows if r["reading"] == reading]
        info = mine[0]
        for b, (key, label) in enumerate(ESTIMATORS):
            ax = axes[a, b]
            for li, length in enumerate(lengths):
                sel = sorted((r for r in mine if int(r["length"]) == length),
                             key=lambda r: r["cpu_s"])
                ax.loglog(_col(sel, "cpu_s"), _col(sel, f"{key}_err"), "o-",
                          color=cmap(li / max(len(lengths) - 1, 1)), ms=2.5, lw=0.8,
                          label=f"{length} coll./run")
            paper = [r for r in mine if int(r["length"]) == paper_length
                     and int(r["runs"]) == paper_runs]
            if paper:
                p = paper[0]
                cost = np.geomspace(_col(mine, "cpu_s").min(), _col(mine, "cpu_s").max(), 10)
                ax.loglog(cost, p[f"{key}_err"] * np.sqrt(p["cpu_s"] / cost), "k--", lw=0.8,
                          label=r"$\propto$ cost$^{-1/2}$")
                ax.loglog([p["cpu_s"]], [p[f"{key}_err"]], "*", color="C1", ms=9, zorder=5,
                          label=f"paper: {paper_runs} x {paper_length}")
                ax.set_title(f"{info['reading']}: {label}\npaper protocol "
                             f"{p[key]:.4g} ± {p[f'{key}_err']:.2g}", fontsize=7.5)
            if a == len(readings) - 1:
                ax.set_xlabel("engine CPU s per estimate (k runs)")
            if b == 0:
                ax.set_ylabel("error bar (std over seeds)")
            panel_label(ax, "abcdefghijkl"[3 * a + b])
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=4, fontsize=6.5)
    fig.suptitle(f"Estimator error against cost, N = {int(rows[0]['n_disks'])}, "
                 f"$\\phi$ = {rows[0]['phi']:g}, e = {rows[0]['e']:g}, "
                 f"{int(rows[0]['seeds'])} seeds per length, transient "
                 f"{int(rows[0]['transient'])} collisions", fontsize=8.5)
    return fig


def accuracy_figure(summary, runs, records):
    """(a) trajectory deviation from the longdouble reference against n_col, per reading,
    with the 1e-12-perturbed engine and the float64 brute force; (b) eps and (c) collision
    rate over the diverged second half, engine against reference."""
    plt = use_style()
    fig, axes = plt.subplots(1, 3, figsize=(7.4, 2.9), width_ratios=[2.2, 1, 1])
    ax = axes[0]
    styles = {"engine_vs_reference": ("-", "engine vs longdouble"),
              "engine_vs_perturbed": (":", "engine vs engine + 1e-12"),
              "brute_force_vs_reference": ("--", "float64 brute force vs longdouble")}
    for c, s in enumerate(summary):
        mine = [r for r in records if r["reading"] == s["reading"]]
        for key, (ls, label) in styles.items():
            for k, seed in enumerate(sorted({r["seed"] for r in mine})):
                sel = [r for r in mine if r["seed"] == seed]
                y = _col(sel, key)
                if np.all(~np.isfinite(y)):
                    continue
                ax.semilogy(_col(sel, "n_col"), np.where(y > 0, y, np.nan), ls,
                            color=f"C{c}", lw=0.6 if k else 0.9, alpha=0.5 if k else 1,
                            label=f"{s['reading']}: {label}" if k == 0 else None)
    ax.axhline(summary[0]["threshold"], color="k", lw=0.6)
    ax.text(0.01, summary[0]["threshold"] * 2, "1e-6", transform=ax.get_yaxis_transform(),
            fontsize=6)
    ax.set_ylim(1e-16, 1e2)
    ax.set_xlabel("disk-disk collisions $n_{col}$")
    ax.set_ylabel(r"max$_i$ |$\Delta x_i$| (disk radii)")
    text = "\n".join(
        f"{s['reading']}: horizon {s['horizon_median']:.0f} (median), "
        f"$\\lambda$ = {s['lyapunov']:.2e} ± {s['lyapunov_err']:.0e}/coll."
        for s in summary)
    ax.text(0.98, 0.03, text, transform=ax.transAxes, ha="right", va="bottom", fontsize=5.5)
    # Below the figure: inside (a), the curves and the threshold line leave no free corner.
    fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncol=2, fontsize=6)
    fig.suptitle(f"Engine against a long-double re-run: N = {int(summary[0]['n_disks'])}, "
                 f"$\\phi$ = {summary[0]['phi']:g}, e = {summary[0]['e']:g}, "
                 f"{int(summary[0]['seeds'])} seeds per reading", fontsize=9)
    ax.set_title("trajectory deviation", fontsize=8)
    panel_label(ax, "a")
    for ax, key, label, letter in ((axes[1], "eps_second_half", r"$\varepsilon$", "b"),
                                   (axes[2], "rate_second_half",
                                    r"collisions / disk / time (T = 1)", "c")):
        for c, s in enumerate(summary):
            for d, who in enumerate(("engine", "reference")):
                ax.errorbar([c + 0.15 * (2 * d - 1)], [s[f"{who}_{key}"]],
                            yerr=[s[f"{who}_{key}_err"]], fmt="os"[d], color=f"C{c}",
                            mfc="none" if d else None, label=who if c == 0 else None)
        ax.set_xticks(range(len(summary)), [s["reading"] for s in summary])
        ax.set_xlim(-0.6, len(summary) - 0.4)
        ax.set_ylabel(label)
        ax.set_title("second half\n(trajectories diverged)", fontsize=7.5, loc="right")
        ax.legend(fontsize=6)
        panel_label(ax, letter)
    return fig


def stress_figure(rows, summary):
    """A stress run at its stops: log E and eps; the overlap and energy-bookkeeping checks;
    throughput and peak memory."""
    plt = use_style()
    fig, axes = plt.subplots(1, 3, figsize=(10.5, 3.2))
    n = _col(rows, "n_col")
    fig.suptitle(f"Stress run: N = {summary['n_disks']}, {summary['collisions']:.3g} "
                 f"collisions, {summary['renormalisations']} renormalisations, "
                 f"{summary['collisions_per_cpu_s'] / 1e6:.2f} M collisions / CPU s, "
                 f"peak {summary['peak_rss_mb']:.0f} MB", fontsize=9)
    ax = axes[0]
    ax.plot(n, _col(rows, "log_E"), color="C0")
    ax.set_xlabel("$n_{col}$")
    ax.set_ylabel("log E", color="C0")
    tw = ax.twinx()
    tw.plot(n, _col(rows, "eps_so_far"), color="C1", lw=0.8)
    tw.set_ylabel(r"$\varepsilon$ from the start", color="C1")
    ax.set_title("energy and dissipation rate", fontsize=8)
    panel_label(ax, "a")
    ax = axes[1]
    tol = 1e-9  # the overlap tolerance of the checks: contact 2 (1 - tol), wall 1 - tol
    ax.plot(n, _col(rows, "min_pair_distance") - 2 * (1 - tol), "o", ms=2,
            label="min pair distance - 2(1 - 1e-9)")
    if np.isfinite(_col(rows, "wall_clearance")).any():
        ax.plot(n, _col(rows, "wall_clearance") - (1 - tol), "s", ms=2, mfc="none",
                label="min wall clearance - (1 - 1e-9)")
    diff = np.abs(_col(rows, "log_E_difference"))
    ax.plot(n, np.maximum(diff, 1e-18), "^", ms=2,
            label="|log E$_{running}$ - log E$_{re-summed}$| (floor 1e-18)")
    ax.set_yscale("log")
    ax.set_xlabel("$n_{col}$")
    ax.set_title("checks at every stop (> 0: no overlap)", fontsize=8)
    ax.set_ylim(top=ax.get_ylim()[1] * 1e4)  # head room: the legend sits above the points
    ax.legend(fontsize=5.5, loc="upper center")
    panel_label(ax, "b")
    ax = axes[2]
    ax.plot(n, _col(rows, "collisions_per_cpu_s") / 1e6, color="C0")
    ax.set_ylim(0, None)
    ax.set_xlabel("$n_{col}$")
    ax.set_ylabel("10$^6$ collisions / CPU s", color="C0")
    tw = ax.twinx()
    tw.plot(n, _col(rows, "peak_rss_mb"), color="C2", lw=0.8)
    tw.axhline(summary["budget_mb"], color="C2", ls="--", lw=0.7)
    tw.set_ylim(0, 1.1 * max(summary["budget_mb"], summary["peak_rss_mb"]))
    tw.set_ylabel("peak RSS (MB); dashed: budget", color="C2")
    ax.set_title("throughput and memory", fontsize=8)
    panel_label(ax, "c")
    return fig


def pipeline_figure(rows):
    """Wall and CPU seconds per rule (summed over its jobs), from the jobs' benchmark: records."""
    plt = use_style()
    rules = sorted({r["rule"] for r in rows},
                   key=lambda k: -sum(r["wall_s"] for r in rows if r["rule"] == k))
    fig, ax = plt.subplots(figsize=(5.0, 0.5 + 0.35 * max(len(rules), 1)))
    wall = [sum(r["wall_s"] for r in rows if r["rule"] == k) for k in rules]
    cpu = [sum(r["cpu_s"] for r in rows if r["rule"] == k and math.isfinite(r["cpu_s"]))
           for k in rules]
    jobs = [sum(1 for r in rows if r["rule"] == k) for k in rules]
    y = np.arange(len(rules))
    ax.barh(y - 0.18, wall, 0.36, label="wall s")
    ax.barh(y + 0.18, cpu, 0.36, label="CPU s")
    ax.set_yticks(y, [f"{k} ({j} jobs)" for k, j in zip(rules, jobs)])
    ax.invert_yaxis()
    ax.set_xlabel("seconds, summed over the rule's jobs")
    ax.set_title(f"pipeline time by rule (each job's own record): "
                 f"{sum(wall):.1f} s wall in total", fontsize=8)
    ax.legend()
    return fig


def _n_label(n: int) -> str:
    """256, 65536, $10^6$: powers of ten as powers, other sizes in full."""
    e = round(math.log10(n))
    return f"$10^{{{e}}}$" if n == 10**e and e >= 4 else str(n)


def engine_figure(rows):
    """Collisions per CPU second (a) against N, one line per area fraction (and the two sizes
    compared at the same dynamical state, with their ratio), (b) against area
    fraction, one line per N, (c) the event-queue designs on identical runs, with the
    brute-force engine's rate for scale. Rows as `edmd.benchmarks.throughput` writes them (column `table`)."""
    plt = use_style()
    fig, axes = plt.subplots(1, 3, figsize=(7.4, 2.8), width_ratios=[1.2, 1.2, 1])
    key = "collisions_per_cpu_second"
    tp = [r for r in rows if r.get("table", "throughput") == "throughput"]
    fractions = sorted({round(float(r["area_fraction"]), 2) for r in tp})
    sizes = sorted({int(r["N"]) for r in tp})
    for fi, frac in enumerate(fractions):
        sel = sorted((r for r in tp if round(float(r["area_fraction"]), 2) == frac),
                     key=lambda r: r["N"])
        axes[0].loglog(_col(sel, "N"), _col(sel, key), "o-", ms=3, color=f"C{fi % 6}",
                       label=f"area fraction {frac:g}")
    same = sorted((r for r in rows if r.get("table") == "same_state"), key=lambda r: r["N"])
    if same:
        axes[0].loglog(_col(same, "N"), _col(same, key), "s:", ms=4, mfc="none", color="k",
                       label=f"same state ({float(same[0]['area_fraction']):.2g}): "
                             f"{float(same[0]['slowdown_large_vs_small']):.1f}x")
    axes[0].set_xlabel("N (walls, tight lattice start)")
    axes[0].set_ylabel("disk-disk collisions / CPU s")
    axes[0].legend(fontsize=5.5)
    panel_label(axes[0], "a")
    for si, size in enumerate(sizes):
        sel = sorted((r for r in tp if int(r["N"]) == size), key=lambda r: r["area_fraction"])
        axes[1].semilogy(_col(sel, "area_fraction"), _col(sel, key), "o-", ms=3,
                         color=f"C{si % 6}", label=f"N = {size}")
    axes[1].set_xlabel("area fraction")
    axes[1].set_ylabel("disk-disk collisions / CPU s")
    axes[1].legend(fontsize=5.5)
    panel_label(axes[1], "b")
    queue = [r for r in rows if r.get("table") == "queue"]
    if queue:
        queues = list(dict.fromkeys(r["queue"] for r in queue))
        ns = sorted({int(r["N"]) for r in queue})
        for qi, q in enumerate(queues):
            vals = [next((r[key] for r in queue if r["queue"] == q and int(r["N"]) == n),
                         np.nan) for n in ns]
            axes[2].bar(np.arange(len(ns)) + 0.4 * (qi - (len(queues) - 1) / 2), vals, 0.4,
                        label=q, color=f"C{qi}")
        axes[2].set_xticks(range(len(ns)), [_n_label(n) for n in ns])
        axes[2].set_xlabel("N (area fraction 0.72)")
        axes[2].set_yscale("log")
        axes[2].set_ylabel("disk-disk collisions / CPU s")
    brute = [r for r in rows if r.get("table") == "brute_force"]
    if brute:
        axes[2].axhline(brute[0][key], color="k", ls="--", lw=0.7,
                        label=f"brute force, N = {int(brute[0]['N'])}")
    axes[2].set_ylim(top=axes[2].get_ylim()[1] * 30)  # head room: the legend above the bars
    axes[2].legend(fontsize=5.5, loc="upper right")
    axes[2].set_title("event queues", fontsize=8)
    panel_label(axes[2], "c")
    return fig
