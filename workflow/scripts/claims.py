"""The claims table: one row per claim of the paper and geometry reading, verdicts from numbers.

The verdict rules are the functions below (tested in tests/test_workflow.py); their
thresholds come from config (claims:). A claim is "reproduced" when the numbers say what the
paper says, "not reproduced" when they say otherwise, "inconclusive" when the error bars
cannot tell.
"""

import csv
import math

REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE = "reproduced", "not reproduced", "inconclusive"


def _ok(*values):
    return all(v is not None and math.isfinite(v) for v in values)


def combined(*errors):
    return math.sqrt(sum(e * e for e in errors))


def verdict_exponential(r_squared_min, fit_quality_min):
    """E decays exponentially: every run's log E is a straight line to R^2 >= threshold."""
    if not _ok(r_squared_min):
        return INCONCLUSIVE
    return REPRODUCED if r_squared_min >= fit_quality_min else NOT_REPRODUCED


def verdict_constant_rate(eps, eps_err, first, first_err, second, second_err, sigmas,
                          drift_max):
    """A mean dissipation rate exists: eps > 0 clearly, and its first- and second-half values
    agree within `drift_max` (relative) or within the error bars."""
    if not _ok(eps, eps_err, first, second) or eps <= 0:
        return INCONCLUSIVE
    if eps < sigmas * eps_err:
        return INCONCLUSIVE
    drift = abs(second - first) / eps
    if drift <= drift_max:
        return REPRODUCED
    if _ok(first_err, second_err) and abs(second - first) <= sigmas * combined(first_err,
                                                                               second_err):
        return INCONCLUSIVE
    return NOT_REPRODUCED


def verdict_slope(slope, slope_err, target, tolerance, sigmas):
    """Spectral exponent close to `target`: |slope - target| within tolerance plus error."""
    if not _ok(slope, slope_err):
        return INCONCLUSIVE
    distance = abs(slope - target)
    if distance <= tolerance + sigmas * slope_err:
        return REPRODUCED if sigmas * slope_err <= tolerance else INCONCLUSIVE
    return NOT_REPRODUCED


def verdict_differs(a, a_err, b, b_err, sigmas):
    """a differs from b by more than `sigmas` combined standard errors."""
    if not _ok(a, a_err, b, b_err):
        return INCONCLUSIVE
    return REPRODUCED if abs(a - b) > sigmas * combined(a_err, b_err) else NOT_REPRODUCED


def verdict_non_gaussian(k_inelastic, k_inelastic_err, k_elastic, k_elastic_err, sigmas):
    """Non-Gaussian at e = 0.5 (excess kurtosis > 0 significantly), Gaussian at e = 1
    (consistent with 0), and the two differ."""
    if not _ok(k_inelastic, k_inelastic_err, k_elastic, k_elastic_err):
        return INCONCLUSIVE
    inelastic_non_gaussian = k_inelastic > sigmas * k_inelastic_err
    elastic_gaussian = abs(k_elastic) <= sigmas * k_elastic_err + 0.1
    if inelastic_non_gaussian and elastic_gaussian:
        return REPRODUCED
    if k_inelastic_err * sigmas > 0.5:
        return INCONCLUSIVE
    return NOT_REPRODUCED


def verdict_eddies(ratio_inelastic, err_inelastic, ratio_elastic, err_elastic, sigmas):
    """Eddies: coarse-grained enstrophy above its shuffled null (ratio > 1) at e = 0.5, and
    above the elastic control."""
    if not _ok(ratio_inelastic, err_inelastic, ratio_elastic, err_elastic):
        return INCONCLUSIVE
    above_null = ratio_inelastic - 1 > sigmas * err_inelastic
    above_elastic = ratio_inelastic - ratio_elastic > sigmas * combined(err_inelastic,
                                                                        err_elastic)
    if above_null and above_elastic:
        return REPRODUCED
    if above_null or above_elastic:
        return INCONCLUSIVE
    return NOT_REPRODUCED


def verdict_same_tau(tau_a, err_a, tau_b, err_b, residual_a, residual_b, tolerance, sigmas,
                     max_residual=0.35):
    """Lorentzian and indistinguishable: both fits good (rms log residual), and the relaxation
    times agree within `tolerance` (relative) or within the error bars."""
    if not _ok(tau_a, err_a, tau_b, err_b, residual_a, residual_b):
        return INCONCLUSIVE
    if max(residual_a, residual_b) > max_residual:
        return NOT_REPRODUCED
    difference = abs(tau_a - tau_b)
    if difference <= tolerance * 0.5 * (tau_a + tau_b) or difference <= sigmas * combined(
            err_a, err_b):
        return REPRODUCED
    return NOT_REPRODUCED


def read_table(path):
    with open(path) as f:
        return {row["scene"]: {k: _number(v) for k, v in row.items()} for row in csv.DictReader(f)}


def _number(text):
    try:
        return float(text)
    except ValueError:
        return text


def fmt(value, error=None, digits=3):
    if not isinstance(value, float) or not math.isfinite(value):
        return str(value)
    if error is None or not math.isfinite(error):
        return f"{value:.{digits}g}"
    return f"{value:.{digits}g} ± {error:.2g}"


def build_rows(readings, tables, t):
    """One row per (claim, reading): claim, reading, scenes, measured, comparison, verdict."""
    d, s, p, x, lz = (tables[k] for k in ("dissipation", "spectra", "pdf", "displacement",
                                          "lorentzian"))
    sig = t["sigmas"]
    rows = []

    def add(claim, reading, scenes, measured, value, error, reference, verdict):
        rows.append(dict(claim=claim, reading=reading, scenes=scenes, measured=measured,
                         value=value, error=error, reference=reference, verdict=verdict))

    for reading, pair in readings.items():
        paper, control = pair["paper"], pair["control"]
        dp = d[paper]
        add("E decays exponentially in n_col (Fig. 2)", reading, paper,
            f"min R^2 of log E vs n_col over {int(dp['seeds'])} runs: {dp['r_squared_min']:.5f}",
            dp["r_squared_min"], float("nan"), f"R^2 >= {t['fit_quality_min']}",
            verdict_exponential(dp["r_squared_min"], t["fit_quality_min"]))
        add("a mean dissipation rate eps exists", reading, paper,
            f"eps = {fmt(dp['eps'], dp['eps_err'], 4)} per collision; halves "
            f"{fmt(dp['eps_first_half'], dp['eps_first_half_err'], 4)} / "
            f"{fmt(dp['eps_second_half'], dp['eps_second_half_err'], 4)}; dilute limit "
            f"(1-e^2)/(2N) = {dp['eps_dilute_limit']:.4g}",
            dp["eps"], dp["eps_err"], f"drift between halves <= {t['eps_drift_max']:.0%}",
            verdict_constant_rate(dp["eps"], dp["eps_err"], dp["eps_first_half"],
                                  dp["eps_first_half_err"], dp["eps_second_half"],
                                  dp["eps_second_half_err"], sig, t["eps_drift_max"]))
        sp = s[paper]
        add("spectrum of E~ ~ 1/f^2 (Fig. 4)", reading, paper,
            f"slope {fmt(sp['slope'], sp['slope_err'])}; shuffled-increment null "
            f"{fmt(sp['null_slope'], sp['null_slope_err'])}",
            sp["slope"], sp["slope_err"], f"-2 ± {t['slope_tolerance']}",
            verdict_slope(sp["slope"], sp["slope_err"], -2.0, t["slope_tolerance"], sig))
        add("1/f^2 is more than a random walk of independent losses (null model)", reading,
            paper, f"slope {fmt(sp['slope'], sp['slope_err'])} vs null "
            f"{fmt(sp['null_slope'], sp['null_slope_err'])}",
            sp["slope"] - sp["null_slope"], combined(sp["slope_err"], sp["null_slope_err"]),
            f"differs from null by > {sig:g} sigma",
            verdict_differs(sp["slope"], sp["slope_err"], sp["null_slope"],
                            sp["null_slope_err"], sig))
        pp, pc = p[paper], p[control]
        add("PDF of v~_x non-Gaussian at e = 0.5, Gaussian at e = 1 (Fig. 5)", reading,
            f"{paper}, {control}",
            f"excess kurtosis per-snapshot-normalised: e=0.5 "
            f"{fmt(pp['kurtosis_normalised'], pp['kurtosis_normalised_err'])}, e=1 "
            f"{fmt(pc['kurtosis_normalised'], pc['kurtosis_normalised_err'])}; pooled: "
            f"{fmt(pp['kurtosis_pooled'], pp['kurtosis_pooled_err'])} vs "
            f"{fmt(pc['kurtosis_pooled'], pc['kurtosis_pooled_err'])}",
            pp["kurtosis_normalised"], pp["kurtosis_normalised_err"],
            "e=0.5 > 0 and e=1 consistent with 0 (Gaussian 0, exponential 3)",
            verdict_non_gaussian(pp["kurtosis_normalised"], pp["kurtosis_normalised_err"],
                                 pc["kurtosis_normalised"], pc["kurtosis_normalised_err"],
                                 sig))
        xp, xc = x[paper], x[control]
        add("eddy-like displacement field over dn = 20 x 256 (Fig. 6)", reading,
            f"{paper}, {control}",
            f"coarse-grained enstrophy / shuffled null: e=0.5 "
            f"{fmt(xp['eddy_ratio'], xp['eddy_ratio_err'])}, e=1 "
            f"{fmt(xc['eddy_ratio'], xc['eddy_ratio_err'])}; coarse-grained coherence / "
            f"shuffled: {fmt(xp['coherence_ratio'], xp['coherence_ratio_err'])} vs "
            f"{fmt(xc['coherence_ratio'], xc['coherence_ratio_err'])}",
            xp["eddy_ratio"], xp["eddy_ratio_err"], "> 1 and > elastic control",
            verdict_eddies(xp["eddy_ratio"], xp["eddy_ratio_err"], xc["eddy_ratio"],
                           xc["eddy_ratio_err"], sig))
        lp, lc = lz[paper], lz[control]
        add("single-disk spectrum Lorentzian, same for e = 0.5 and e = 1", reading,
            f"{paper}, {control}",
            f"tau (collisions): e=0.5 {fmt(lp['tau'], lp['tau_err'])}, e=1 "
            f"{fmt(lc['tau'], lc['tau_err'])}; rms log residual "
            f"{lp['rms_log_residual']:.2f} / {lc['rms_log_residual']:.2f}",
            lp["tau"] - lc["tau"], combined(lp["tau_err"], lc["tau_err"]),
            f"relative difference <= {t['tau_tolerance']:.0%} or within {sig:g} sigma",
            verdict_same_tau(lp["tau"], lp["tau_err"], lc["tau"], lc["tau_err"],
                             lp["rms_log_residual"], lc["rms_log_residual"],
                             t["tau_tolerance"], sig))
    return rows


def write_markdown(path, rows):
    with open(path, "w") as f:
        f.write("# Claims of Taguchi & Takayasu (1995) and what this reproduction measured\n\n")
        f.write("Generated by the `claims` rule from results/tables/*.csv; do not edit.\n\n")
        f.write("| claim | reading | measured | criterion | verdict |\n")
        f.write("| --- | --- | --- | --- | --- |\n")
        for r in rows:
            f.write(f"| {r['claim']} | {r['reading']} | {r['measured']} | {r['reference']} "
                    f"| **{r['verdict']}** |\n")


def main(snakemake):
    from script_common import redirect_output, write_csv

    redirect_output(snakemake)
    tables = {k: read_table(snakemake.input[k]) for k in
              ("dissipation", "spectra", "pdf", "displacement", "lorentzian")}
    rows = build_rows(snakemake.params.readings, tables, snakemake.params.thresholds)
    write_csv(snakemake.output.csv, rows)
    write_markdown(snakemake.output.md, rows)
    for r in rows:
        print(f"{r['verdict']:>15}  {r['reading']:8} {r['claim']}")


if "snakemake" in globals():
    main(snakemake)
