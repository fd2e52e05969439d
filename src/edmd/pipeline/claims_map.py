"""What the sweeps say, in words and numbers: the "where it holds" table and the mechanism.

Input: tidy rows of results/tables/sweep_<name>.csv (numbers as floats). Pure functions;
tests: tests/test_sweeps.py.
"""

from __future__ import annotations

import math
from collections import defaultdict


from edmd.pipeline.claims import INCONCLUSIVE, NOT_REPRODUCED, REPRODUCED, combined
from edmd.pipeline.precision import size_or_age, trend, trend_sentence
from edmd.pipeline.sweep_table import COLLISIONS, COOLING

CLAIMS = {
    "exponential": "E decays exponentially, one rate eps (Fig. 2)",
    "rate": "a mean dissipation rate eps > 0",
    "spectrum": "spectrum of E~ ~ 1/f^2 (Fig. 4)",
    "null": "1/f^2 is more than a random walk of independent losses (shuffled null)",
    "drift_null": "1/f^2 is more than drift of eps plus a random walk (drift-aware null)",
    "pdf": "PDF of v~_x non-Gaussian for e < 1, Gaussian at e = 1 (Fig. 5)",
    "eddy": "eddy-like displacement field, absent at e = 1 (Fig. 6)",
    "lorentzian": "single-disk spectrum Lorentzian, same as at e = 1",
}
SYMBOL = {REPRODUCED: "R", NOT_REPRODUCED: "N", INCONCLUSIVE: "?"}
KEY = ("sweep", "scene", "geometry", "phi", "e", "n_disks", "transient_per_disk", "seeds",
       "family", "log_drop", "cooling_factor", "reference_n")
# The measure whose size dependence the sweeps over N conclude on.
SIZE_MEASURE = ("kurtosis_normalised", "the excess kurtosis of v~_x")


def _finite(x) -> bool:
    return isinstance(x, float) and math.isfinite(x)


def points(rows) -> list[dict]:
    """One dict per point: its key fields, and for every measure <m>, <m>_err, <m>_null,
    <m>_verdict; plus clustering_excess (occupancy variance over the e = 1 control's)."""
    out = {}
    for r in rows:
        p = out.setdefault((r["sweep"], r["scene"]), {k: r[k] for k in KEY})
        m = r["measure"]
        p[m], p[f"{m}_err"], p[f"{m}_null"] = r["value"], r["error"], r["null"]
        p[f"{m}_verdict"] = r["verdict"]
        p[f"{m}_note"] = r.get("note") or ""
    for p in out.values():
        c, c0 = p.get("clustering", math.nan), p.get("clustering_null", math.nan)
        p["clustering_excess"] = c / c0 if _finite(c) and _finite(c0) and c0 > 0 else math.nan
    return list(out.values())


def spearman(x, y):
    """(rank correlation, two-sided p-value, n) of the finite pairs."""
    from scipy.stats import spearmanr

    pairs = [(a, b) for a, b in zip(x, y) if _finite(a) and _finite(b)]
    if len(pairs) < 3:
        return math.nan, math.nan, len(pairs)
    res = spearmanr(*zip(*pairs))
    return float(res.statistic), float(res.pvalue), len(pairs)


def mechanism_stats(pts) -> dict:
    """Does the drift of eps follow the growth of clustering, the kurtosis the clustering,
    and the eddy measure the shear-instability ratio? Over the inelastic points."""
    inelastic = [p for p in pts if p["e"] < 1]
    drift_r, drift_p, drift_n = spearman([p.get("clustering_growth") for p in inelastic],
                                         [p.get("eps_drift") for p in inelastic])
    kurt_r, kurt_p, kurt_n = spearman([p.get("clustering_excess") for p in inelastic],
                                      [p.get("kurtosis_normalised") for p in inelastic])
    eddy_r, eddy_p, eddy_n = spearman([p.get("shear_box_over_critical") for p in inelastic],
                                      [p.get("vortex_over_control") for p in inelastic])
    # e drives both sides of each relation: the same correlations within each e.
    within = {}
    for name, xkey, ykey in (("drift", "clustering_growth", "eps_drift"),
                             ("kurt", "clustering_excess", "kurtosis_normalised")):
        rs = []
        for e in sorted({p["e"] for p in inelastic}):
            group = [p for p in inelastic if p["e"] == e]
            r, _, n = spearman([p.get(xkey) for p in group], [p.get(ykey) for p in group])
            if n >= 5 and _finite(r):
                rs.append(r)
        within[f"{name}_r_within_e"] = float(sum(rs) / len(rs)) if rs else math.nan
        within[f"{name}_groups"] = len(rs)
    # Growth from the paper's transient to the longest one at the same (reading, phi, e, N):
    # does the kurtosis grow where the clustering does?
    by_setup = defaultdict(dict)
    for p in inelastic:
        by_setup[(p["geometry"], p["phi"], p["e"], p["n_disks"])][p["transient_per_disk"]] = p
    dk, dc = [], []
    for pair in by_setup.values():
        if len(pair) >= 2:
            early, late = pair[min(pair)], pair[max(pair)]
            dk.append(late.get("kurtosis_normalised", math.nan)
                      - early.get("kurtosis_normalised", math.nan))
            dc.append(late.get("clustering", math.nan) - early.get("clustering", math.nan))
    growth_r, growth_p, growth_n = spearman(dc, dk)
    within.update(kurt_growth_r=growth_r, kurt_growth_p=growth_p, kurt_growth_n=growth_n)
    # The eddy claim's verdicts below and above the predicted onset (box = L_c / 2).
    below = [p for p in inelastic if _finite(p.get("shear_box_over_critical"))
             and p["shear_box_over_critical"] < 1]
    above = [p for p in inelastic if _finite(p.get("shear_box_over_critical"))
             and p["shear_box_over_critical"] >= 1]

    def share(group):
        if not group:
            return math.nan
        return sum(p.get("vortex_number_verdict") == REPRODUCED for p in group) / len(group)

    return dict(**within, drift_r=drift_r, drift_p=drift_p, drift_n=drift_n, kurt_r=kurt_r,
                kurt_p=kurt_p, kurt_n=kurt_n, eddy_r=eddy_r, eddy_p=eddy_p, eddy_n=eddy_n,
                eddy_below_n=len(below), eddy_above_n=len(above),
                eddy_below_reproduced=share(below), eddy_above_reproduced=share(above),
                ratio_min=min((p["shear_box_over_critical"] for p in below + above),
                              default=math.nan),
                ratio_max=max((p["shear_box_over_critical"] for p in below + above),
                              default=math.nan))


CLAIM_MEASURE = {"exponential": "eps_drift", "rate": "eps", "spectrum": "slope",
                 "null": "slope_excess_shuffled", "drift_null": "slope_excess_drift",
                 "pdf": "kurtosis_normalised", "eddy": "vortex_number", "lorentzian": "tau"}


def verdict_counts(pts) -> dict:
    """{claim: {verdict: count}} over the inelastic points."""
    counts = {c: {v: 0 for v in SYMBOL} for c in CLAIMS}
    for p in pts:
        if p["e"] >= 1:
            continue
        for claim, measure in CLAIM_MEASURE.items():
            v = p.get(f"{measure}_verdict")
            if v in SYMBOL:
                counts[claim][v] += 1
    return counts


def _grid_lines(pts, claim):
    """Markdown lines: for each reading and transient, the verdicts over e (rows) x phi."""
    measure = CLAIM_MEASURE[claim]
    lines = []
    groups = defaultdict(list)
    for p in pts:
        if p["e"] < 1:
            groups[(p["geometry"], p["transient_per_disk"])].append(p)
    for (geometry, transient), group in sorted(groups.items(),
                                               key=lambda g: (g[0][0] != "tight", g[0][1])):
        phis = sorted({p["phi"] for p in group})
        es = sorted({p["e"] for p in group})
        by = {(p["e"], p["phi"]): SYMBOL.get(p.get(f"{measure}_verdict"), "-") for p in group}
        lines.append(f"{geometry} reading, transient {transient:g} collisions per disk:")
        lines.append("")
        lines.append("| e \\ phi | " + " | ".join(f"{x:g}" for x in phis) + " |")
        lines.append("| --- |" + " --- |" * len(phis))
        for e in es:
            lines.append(f"| {e:g} | " + " | ".join(by.get((e, x), "-") for x in phis) + " |")
        lines.append("")
    return lines


def _size_lines(pts, claim):
    measure = CLAIM_MEASURE[claim]
    lines = []
    for geometry in ("tight", "literal"):
        group = sorted((p for p in pts if p["geometry"] == geometry and p["e"] < 1),
                       key=lambda p: p["n_disks"])
        if group:
            lines.append(f"- {geometry} reading: " + ", ".join(
                f"N = {p['n_disks']:g}"
                + (" (equal cooling)" if p.get("family") == COOLING else "")
                + f" {SYMBOL.get(p.get(f'{measure}_verdict'), '-')}"
                + (f" ({p[f'{measure}_note']})" if p.get(f"{measure}_note") else "")
                for p in group))
    return lines


def _pm(p, m) -> str:
    value, error = p.get(m, math.nan), p.get(f"{m}_err", math.nan)
    if not _finite(value):
        return "-"
    return f"{value:.2f} ± {error:.2f} ({int(p['seeds'])} seeds)"


def size_conclusion(pts, sigmas: float, measure: str = SIZE_MEASURE[0],
                    what: str = SIZE_MEASURE[1]) -> dict:
    """What a sweep over N says of a measure, per reading, from its values and errors: the
    two families side by side, a weighted fit against 1/N for each, and which explanation
    (size, age, both) the numbers support (edmd.pipeline.precision)."""
    out = {}
    for geometry in ("tight", "literal"):
        inelastic = [p for p in pts if p["geometry"] == geometry and p["e"] < 1]
        if not inelastic:
            continue
        collisions = {p["n_disks"]: p for p in inelastic if p.get("family", COLLISIONS)
                      == COLLISIONS}
        cooling = {p["n_disks"]: p for p in inelastic if p.get("family") == COOLING}
        # The reference N has no run at equal cooling: it is its own.
        refs = {p["reference_n"] for p in cooling.values()}
        base_n = refs.pop() if len(refs) == 1 else None
        if base_n in collisions:
            cooling[base_n] = collisions[base_n]

        def fit(family):
            ns = sorted(family)
            return trend([1.0 / n for n in ns], [family[n].get(measure, math.nan) for n in ns],
                         [family[n].get(f"{measure}_err", math.nan) for n in ns])

        differences = []
        for n in sorted(set(collisions) & set(cooling) - {base_n}):
            a, b = collisions[n], cooling[n]
            differences.append((n, b.get(measure, math.nan) - a.get(measure, math.nan),
                                combined(a.get(f"{measure}_err", math.nan),
                                         b.get(f"{measure}_err", math.nan))))
        fit_c = fit(collisions)
        sentences = [trend_sentence(fit_c, f"At equal collisions per disk, {what}", sigmas)]
        verdict = None
        if cooling:
            fit_q = fit(cooling)
            sentences.append(trend_sentence(fit_q, f"At equal cooling, {what}", sigmas))
            verdict = size_or_age(fit_c, fit_q, differences, sigmas)
            sentences.append(f"Size or age: {verdict}.")
        notes = list(dict.fromkeys(
            f"N = {p['n_disks']:g} ({p.get('family', COLLISIONS)}): {p[f'{measure}_note']}"
            for p in [*collisions.values(), *cooling.values()] if p.get(f"{measure}_note")))
        out[geometry] = dict(collisions=collisions, cooling=cooling, sentences=sentences,
                             reference=base_n,
                             verdict=verdict, notes=notes, differences=differences)
    return out


def _size_conclusion_lines(sweep, pts, sigmas):
    lines = [f"## {sweep}: how {SIZE_MEASURE[1]} depends on N", "",
             "Mean ± standard error over seeds; ln E drop: ln E lost over the observation, "
             "mean over seeds. Equal cooling: each N observed from where its mean ln E "
             "has fallen as far as the base scene's N had by the end of its transient, to "
             "where it has fallen as far as that had by its end (observation x: its "
             "observation over the one at equal collisions per disk).", ""]
    for geometry, c in size_conclusion(pts, sigmas).items():
        lines += [f"{geometry} reading:", "",
                  "| N | equal collisions per disk | ln E drop | equal cooling | ln E drop "
                  "| observation x |", "| --- | --- | --- | --- | --- | --- |"]
        for n in sorted(set(c["collisions"]) | set(c["cooling"])):
            a, b = c["collisions"].get(n, {}), c["cooling"].get(n, {})
            lines.append(
                f"| {n:g} | {_pm(a, SIZE_MEASURE[0]) if a else '-'} | "
                f"{a.get('log_drop', math.nan):.2f} | "
                f"{_pm(b, SIZE_MEASURE[0]) if b else '-'} | {b.get('log_drop', math.nan):.2f} "
                f"| {b.get('cooling_factor', math.nan):.3g} |")
        lines += [""] + [f"- {s}" for s in c["sentences"]]
        lines += [f"- Limited by seeds: {note}" for note in c["notes"]] + [""]
    return lines


def _region(pts, claim, verdict):
    measure = CLAIM_MEASURE[claim]
    hit = [p for p in pts if p["e"] < 1 and p.get(f"{measure}_verdict") == verdict]
    if not hit:
        return "none"
    es = sorted({p["e"] for p in hit})
    phis = sorted({p["phi"] for p in hit})
    geoms = sorted({p["geometry"] for p in hit})
    return (f"{len(hit)} points (e in {{{', '.join(f'{e:g}' for e in es)}}}, phi in "
            f"{{{', '.join(f'{x:g}' for x in phis)}}}, {' and '.join(geoms)})")


def claims_map_markdown(by_sweep: dict, sigmas: float = 2.0) -> str:
    """results/tables/claims_map.md: for every claim, where each sweep reproduces it."""
    out = ["# Where the paper's claims hold: the sweeps", "",
           "Generated by the `sweep_summary` rule from results/tables/sweep_*.csv; do not "
           "edit.",
           "Verdicts as in the claims table (edmd.pipeline.claims), each inelastic point judged with its",
           "e = 1 twin as the control: R reproduced, N not reproduced, ? inconclusive,",
           "- not measured.", ""]
    pts = {sweep: points(rows) for sweep, rows in by_sweep.items()}
    for sweep, ps in pts.items():
        if len({p["n_disks"] for p in ps}) > 1:
            out += _size_conclusion_lines(sweep, ps, sigmas)
    for claim, text in CLAIMS.items():
        out += [f"## {text}", ""]
        for sweep, ps in pts.items():
            counts = verdict_counts(ps)[claim]
            out.append(f"**{sweep}**: reproduced: {_region(ps, claim, REPRODUCED)}; not "
                       f"reproduced: {_region(ps, claim, NOT_REPRODUCED)}; inconclusive: "
                       f"{_region(ps, claim, INCONCLUSIVE)} "
                       f"({counts[REPRODUCED]} / {counts[NOT_REPRODUCED]} / "
                       f"{counts[INCONCLUSIVE]}).")
            out.append("")
            several_n = len({p["n_disks"] for p in ps}) > 1
            out += _size_lines(ps, claim) if several_n else _grid_lines(ps, claim)
            out.append("")
    return "\n".join(out).rstrip() + "\n"


def _tex_number(x, digits=2) -> str:
    x = float(x)
    if not math.isfinite(x):
        return "n/a"
    if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e4):
        mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
        return rf"${mantissa}\times 10^{{{int(exponent)}}}$"
    return f"{x:.{digits}g}"


def _tex(text: str) -> str:
    return (text.replace("_", r"\_").replace("~", r"\textasciitilde{}").replace("^", r"\^{}")
            .replace("<", "$<$").replace(">", "$>$"))


def _significance(r, p, what, alpha=0.01) -> str:
    if not (_finite(r) and _finite(p)):
        return f"too few points to test whether {what}"
    if p < alpha:
        sign = "positive" if r > 0 else "negative"
        return f"{what}, with a {sign} rank correlation (Spearman {r:.2f}, p = {_tex_number(p)})"
    return (f"no significant rank correlation says that {what} "
            f"(Spearman {r:.2f}, p = {_tex_number(p)})")


def _size_paragraph(sweep, pts, sigmas) -> list[str]:
    """The manuscript's paragraph on a sweep over N: both families' values and the
    conclusion sentences of size_conclusion."""
    out = []
    for geometry, c in size_conclusion(pts, sigmas).items():
        def values(family):
            return "; ".join(
                f"$N={n:g}$: {_tex_number(p.get(SIZE_MEASURE[0]))} $\\pm$ "
                f"{_tex_number(p.get(SIZE_MEASURE[0] + '_err'))} ({int(p['seeds'])} seeds, "
                f"$\\Delta\\ln E={_tex_number(p.get('log_drop'))}$)"
                for n, p in sorted(family.items()))
        text = (rf"\paragraph{{Size or age ({_tex(sweep)}, {geometry} reading).}} The excess "
                rf"kurtosis of $\tilde v_x$ at equal collisions per disk: {values(c['collisions'])}.")
        if c["cooling"]:
            text += (f" Observed over the same energy decay as $N={c['reference']:g}$ (from "
                     r"where the mean $\ln E$ has fallen as far as there by the end of the "
                     "transient to where it has fallen as far as by the end): "
                     f"{values(c['cooling'])}.")
        measure = (_tex(SIZE_MEASURE[1]), r"the excess kurtosis of $\tilde v_x$")
        text += " " + " ".join(_tex(s).replace(*measure).rstrip(".") + "."
                               for s in c["sentences"])
        if c["notes"]:
            text += " Limited by seeds: " + "; ".join(_tex(n) for n in c["notes"]) + "."
        out += [text, ""]
    return out


def latex_section(by_sweep: dict, stats: dict, figures: dict, sigmas: float = 2.0) -> str:
    """The body of the manuscript's sweep section (results/paper/sweeps.tex): the verdict
    counts and the mechanism's numbers from the tables, the maps as figures.
    figures: {file name under figures/sweeps/: caption}."""
    pts = {sweep: points(rows) for sweep, rows in by_sweep.items()}
    desc = []
    for sweep, ps in pts.items():
        ns = ", ".join(str(n) for n in sorted({int(p["n_disks"]) for p in ps}))
        counts = sorted({int(p["seeds"]) for p in ps})
        seeds = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]}--{counts[-1]}"
        desc.append(rf"\texttt{{{_tex(sweep)}}} ({len(ps)} points, $N$ = {ns}, "
                    f"{seeds} seeds each)")
    out = [
        "The claims above were judged at one point of parameter space. The sweeps repeat the "
        "same simulation and analysis code, with the same verdict rules and each inelastic "
        "point's $e=1$ twin as its control, over " + "; ".join(desc) + r". Table~"
        r"\ref{tab:sweepcounts} counts the verdicts; \texttt{results/tables/claims\_map.md} "
        "gives them point by point.",
        "",
        r"\begin{table}[ht]\centering\small",
        r"\caption{Verdicts over the inelastic points of each sweep: reproduced / not "
        r"reproduced / inconclusive.}\label{tab:sweepcounts}",
        r"\begin{tabular}{l" + "c" * len(pts) + r"}\toprule",
        "claim & " + " & ".join(_tex(s) for s in pts) + r" \\ \midrule",
    ]
    counts = {s: verdict_counts(ps) for s, ps in pts.items()}
    for claim, text in CLAIMS.items():
        cells = [" / ".join(str(counts[s][claim][v]) for v in SYMBOL) for s in pts]
        out.append(_tex(text) + " & " + " & ".join(cells) + r" \\")
    out += [r"\bottomrule\end{tabular}\end{table}", ""]
    for sweep, ps in pts.items():
        if len({p["n_disks"] for p in ps}) > 1:
            out += _size_paragraph(sweep, ps, sigmas)
    out.append(
        r"\paragraph{Mechanism.} Along $n_\mathrm{col}$ the disks cluster: the variance of "
        "the number of disks in cells of about 16 disks, over its ideal-gas value, changes "
        "between the halves of the observation. Over the inelastic points at fixed $N$, "
        + _significance(stats["drift_r"], stats["drift_p"],
                        r"the drift of $\varepsilon$ follows the growth of clustering")
        + f" ({int(stats['drift_n'])} points); "
        + _significance(stats["kurt_r"], stats["kurt_p"],
                        r"the excess kurtosis of $\tilde v_x$ follows the clustering over "
                        "its $e=1$ control")
        + f" ({int(stats['kurt_n'])} points). Since $e$ drives both sides, the same rank "
        f"correlations within each $e$ average {stats['drift_r_within_e']:.2f} (drift) and "
        f"{stats['kurt_r_within_e']:.2f} (kurtosis) over {int(stats['drift_groups'])} and "
        f"{int(stats['kurt_groups'])} values of $e$. From the paper's transient to the "
        "longest one, at the same reading, $\\phi$ and $e$, "
        + _significance(stats["kurt_growth_r"], stats["kurt_growth_p"],
                        "the growth of the kurtosis follows the growth of the clustering")
        + f" ({int(stats['kurt_growth_n'])} pairs).")
    out.append("")
    below = (f"{_tex_number(100 * stats['eddy_below_reproduced'], 3)}\\% of the "
             f"{int(stats['eddy_below_n'])} below it" if stats["eddy_below_n"]
             else "no point lies below it")
    out.append(
        r"\paragraph{Eddies and the shear instability.} The homogeneous cooling state of "
        r"inelastic disks is unstable to shear modes longer than $L_c=2\pi/k_c$, "
        r"$k_c=\sqrt{\zeta/2\nu}$ (linear Navier--Stokes analysis: Goldhirsch and Zanetti; "
        r"McNamara and Young; Brey, Ruiz-Montero and Cubero), with $\zeta$ the cooling rate "
        r"of the temperature and $\nu$ the kinematic viscosity. For this model "
        r"$\zeta=\varepsilon N\omega/2$, the measured loss per collision times the collision "
        r"rate: the tangential dissipation enters only through it, as for a smooth disk of "
        r"normal restitution $\alpha_\mathrm{eff}$ with $1-\alpha_\mathrm{eff}^2=N\varepsilon$ "
        r"(dilute: $(1-e^2)/2$). With Enskog's collision frequency and shear viscosity of "
        r"hard disks, $k_c=\sigma n\sqrt{\pi\chi N\varepsilon/(\eta/\eta_0)}$ "
        r"(\texttt{src/edmd/analysis/instability.py}). Between specular walls the longest "
        r"shear mode is a half wave, so the onset is at a longest side of $L_c/2$. The sweeps "
        f"span {_tex_number(stats['ratio_min'])} to {_tex_number(stats['ratio_max'])} times "
        "that onset; the eddy claim is reproduced at "
        f"{_tex_number(100 * stats['eddy_above_reproduced'], 3)}\\% of the "
        f"{int(stats['eddy_above_n'])} inelastic points above it, {below}; "
        + _significance(stats["eddy_r"], stats["eddy_p"],
                        "the eddy measure over its control grows with the box over the onset")
        + ".")
    out.append("")
    for name, caption in figures.items():
        out += [r"\begin{figure}[ht]\centering",
                rf"  \includegraphics[width=\textwidth]{{sweeps/{name}.pdf}}",
                rf"  \caption{{{caption}}}\label{{fig:sweep_{name}}}",
                r"\end{figure}"]
    return "\n".join(out) + "\n"
