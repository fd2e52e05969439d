"""Verdicts on the claims of Taguchi & Takayasu (1995): numbers in, verdict out.

Pure functions, no I/O: every threshold is an argument (the pipeline passes config `claims:`)
and is printed in the row's criterion, with the rule for each verdict.
A claim is "reproduced" when the numbers say what the paper says, "not reproduced" when they
say otherwise beyond the error bars, and "inconclusive" when the error bars cannot tell.
`build_rows` turns the analysis tables (one dict per scene) into the rows of
results/tables/claims.csv; tests: tests/test_claims.py.
"""

from __future__ import annotations

import math

REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE = "reproduced", "not reproduced", "inconclusive"
VERDICTS = (REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE)
SLOPE_TARGET = -2.0  # the paper's claim: E~ ~ 1/f^2


def _ok(*values) -> bool:
    return all(isinstance(v, (int, float)) and math.isfinite(v) for v in values)


def combined(*errors) -> float:
    """Standard error of a sum or difference of independent estimates."""
    return math.sqrt(sum(e * e for e in errors))


# ----------------------------------------------------------------------------- thresholds
# config `claims:` keys and their defaults: the schema's (workflow/schemas/config.schema.yaml),
# which tests/test_claims.py checks them against. The pipeline passes the whole section;
# `build_rows` fills a key a caller leaves out from here and refuses a key it does not know.
DEFAULT_THRESHOLDS = dict(sigmas=2.0, eps_drift_max=0.2, slope_tolerance=0.3,
                          tau_tolerance=0.2, slow_weight_max=0.1, gaussian_margin=0.1,
                          kurtosis_resolution=0.5, lorentzian_max_residual=0.35)


def thresholds_of(thresholds) -> dict:
    """config `claims:` with the schema's defaults for the keys it does not set."""
    unknown = sorted(set(thresholds) - set(DEFAULT_THRESHOLDS))
    if unknown:
        raise KeyError(f"claims: unknown threshold(s) {', '.join(unknown)}; known: "
                       f"{', '.join(DEFAULT_THRESHOLDS)}")
    return {**DEFAULT_THRESHOLDS, **thresholds}


def _sig(sigmas) -> str:
    return f"{sigmas:g} sigma"


def _pct(fraction) -> str:
    """A relative threshold in percent, every digit of the config value kept (0.125 -> 12.5%)."""
    return f"{100 * fraction:g}%"


# ----------------------------------------------------------------------------- verdicts
# Each verdict_<claim> has a criterion_<claim>: the row's printed criterion, which states
# every threshold and branch of the verdict (tests/test_claims.py reads the rule back from
# that text and checks the verdict at and around every threshold). Missing or non-finite
# numbers are inconclusive.
def verdict_single_exponential(first, first_err, second, second_err, sigmas, drift_max):
    """E decays exponentially, i.e. with one rate: eps of the first and second half of the
    observation (mean and standard error over seeds) are compared.

    d = |second - first|, s = combined error, m = mean of the halves (m <= 0: inconclusive).
    - d > sigmas s and d > drift_max m: the rate drifts more than allowed -> not reproduced.
    - d <= drift_max m (drift absent or small), and the resolution sigmas s <= drift_max m
      (the data could have seen a drift of that size) -> reproduced.
    - otherwise (error bars wider than the allowed drift) -> inconclusive.
    """
    if not _ok(first, first_err, second, second_err):
        return INCONCLUSIVE
    d, s, m = abs(second - first), combined(first_err, second_err), 0.5 * (first + second)
    if m <= 0:
        return INCONCLUSIVE
    if d > sigmas * s and d > drift_max * m:
        return NOT_REPRODUCED
    if d <= drift_max * m and sigmas * s <= drift_max * m:
        return REPRODUCED
    return INCONCLUSIVE


def criterion_single_exponential(sigmas, drift_max) -> str:
    d, s = _pct(drift_max), _sig(sigmas)
    return (f"eps of the two halves differ by <= {d} of their mean, with {s} <= {d}; "
            f"not reproduced if by > {d} and > {s}, else inconclusive")


def verdict_positive_rate(eps, eps_err, sigmas):
    """A mean dissipation rate eps > 0 exists: eps above zero by > sigmas errors; not
    reproduced when eps + sigmas errors <= 0 (an elastic run: 0 +- 0); else inconclusive."""
    if not _ok(eps, eps_err):
        return INCONCLUSIVE
    if eps > sigmas * eps_err:
        return REPRODUCED
    if eps + sigmas * eps_err <= 0:
        return NOT_REPRODUCED
    return INCONCLUSIVE


def criterion_positive_rate(sigmas) -> str:
    s = _sig(sigmas)
    return f"eps > {s}; not reproduced if eps <= -{s}, else inconclusive"


def verdict_slope(slope, slope_err, target, tolerance, sigmas):
    """Spectral exponent close to `target`: |slope - target| within tolerance plus sigmas
    errors, else not reproduced; within it, reproduced only if the error bar itself (sigmas
    errors) is no wider than the tolerance, else inconclusive."""
    if not _ok(slope, slope_err):
        return INCONCLUSIVE
    distance = abs(slope - target)
    if distance <= tolerance + sigmas * slope_err:
        return REPRODUCED if sigmas * slope_err <= tolerance else INCONCLUSIVE
    return NOT_REPRODUCED


def criterion_slope(target, tolerance, sigmas) -> str:
    s = _sig(sigmas)
    return (f"slope within {target:g} ± ({tolerance:g} + {s}) and {s} <= {tolerance:g}; "
            f"not reproduced if outside, else inconclusive")


def verdict_differs(a, a_err, b, b_err, sigmas):
    """a differs from b by more than `sigmas` combined standard errors (e.g. a slope and its
    null model's): reproduced if it does, not reproduced if it does not."""
    if not _ok(a, a_err, b, b_err):
        return INCONCLUSIVE
    return REPRODUCED if abs(a - b) > sigmas * combined(a_err, b_err) else NOT_REPRODUCED


def criterion_differs(sigmas) -> str:
    return f"slope differs from the null's by > {_sig(sigmas)}, else not reproduced"


def verdict_non_gaussian(k_inelastic, k_inelastic_err, k_elastic, k_elastic_err, sigmas,
                         gaussian_margin, resolution):
    """Non-Gaussian in the inelastic run (excess kurtosis > sigmas errors), Gaussian in the
    elastic control (|kurtosis| <= sigmas errors + `gaussian_margin`). If not both:
    inconclusive when the inelastic error bar (sigmas errors) is wider than `resolution`, else
    not reproduced."""
    if not _ok(k_inelastic, k_inelastic_err, k_elastic, k_elastic_err):
        return INCONCLUSIVE
    inelastic_non_gaussian = k_inelastic > sigmas * k_inelastic_err
    elastic_gaussian = abs(k_elastic) <= sigmas * k_elastic_err + gaussian_margin
    if inelastic_non_gaussian and elastic_gaussian:
        return REPRODUCED
    if k_inelastic_err * sigmas > resolution:
        return INCONCLUSIVE
    return NOT_REPRODUCED


def resolution_note(error, seeds, thresholds) -> str:
    """When seeds limit the PDF claim (its error bar, `sigmas` errors, is wider than
    `kurtosis_resolution`): what they give and how many would narrow it (the error falls as
    1 / sqrt(seeds), edmd.pipeline.precision)."""
    from edmd.pipeline.precision import seeds_needed

    t = thresholds_of(thresholds)
    sigmas, resolution = t["sigmas"], t["kurtosis_resolution"]
    if not (math.isfinite(error) and seeds >= 2):
        return ""
    needed = seeds_needed(error, seeds, resolution / sigmas)
    if needed <= seeds:
        return ""
    return (f"inconclusive: {seeds} seeds give ± {error:.2g}; {needed} needed for "
            f"{sigmas:g} errors within {resolution:g}")


def criterion_non_gaussian(inelastic, elastic, sigmas, gaussian_margin, resolution) -> str:
    s = _sig(sigmas)
    return (f"kurtosis at {inelastic} > {s} and at {elastic} within 0 ± ({s} + "
            f"{gaussian_margin:g}) (Gaussian 0, exponential 3); failing that, inconclusive if "
            f"{s} at {inelastic} > {resolution:g}, else not reproduced")


def verdict_eddies(number_inelastic, err_inelastic, number_elastic, err_elastic, null_mean,
                   sigmas):
    """Eddies in the inelastic run that elastic disks do not make: the eddy number (vortex number,
    analysis.displacement.vortex_number) above its shuffled null's mean `null_mean` and above
    the elastic control, each by > sigmas errors. One of the two: inconclusive."""
    if not _ok(number_inelastic, err_inelastic, number_elastic, err_elastic, null_mean):
        return INCONCLUSIVE
    above_null = number_inelastic - null_mean > sigmas * err_inelastic
    above_elastic = number_inelastic - number_elastic > sigmas * combined(err_inelastic,
                                                                          err_elastic)
    if above_null and above_elastic:
        return REPRODUCED
    if above_null or above_elastic:
        return INCONCLUSIVE
    return NOT_REPRODUCED


def criterion_eddies(elastic, sigmas) -> str:
    return (f"vortex number above its null's mean and the {elastic} control by > "
            f"{_sig(sigmas)} each; inconclusive if above only one, else not reproduced")


def _single_timescale(weight, weight_err, weight_max, sigmas):
    """True / False / None (cannot tell): slow-component weight below weight_max."""
    if weight + sigmas * weight_err <= weight_max:
        return True
    if weight - sigmas * weight_err > weight_max:
        return False
    return None


def verdict_lorentzian(tau_a, err_a, tau_b, err_b, residual_a, residual_b, weight_a,
                       weight_err_a, weight_b, weight_err_b, tolerance, sigmas,
                       max_residual, weight_max):
    """Single-disk spectra Lorentzian and indistinguishable for the inelastic run (a) and its
    elastic control (b).

    Lorentzian = one exponential decay of the autocorrelation: both spectrum fits good (rms
    log residual <= max_residual) and the slow weight of a two-exponential fit of C(t)
    + sigmas errors <= weight_max for both. Indistinguishable: the Lorentzian times
    agree within `tolerance` (relative to their mean) or within sigmas errors. Not reproduced
    when a fit is bad, a slow component is clearly there (weight - sigmas errors >
    weight_max), or the times differ; inconclusive when a slow weight's error bar straddles
    weight_max and all else holds.
    """
    if not _ok(tau_a, err_a, tau_b, err_b, residual_a, residual_b, weight_a, weight_err_a,
               weight_b, weight_err_b):
        return INCONCLUSIVE
    if max(residual_a, residual_b) > max_residual:
        return NOT_REPRODUCED
    single = [_single_timescale(w, e, weight_max, sigmas)
              for w, e in ((weight_a, weight_err_a), (weight_b, weight_err_b))]
    if False in single:
        return NOT_REPRODUCED
    difference = abs(tau_a - tau_b)
    same = difference <= tolerance * 0.5 * (tau_a + tau_b) or difference <= sigmas * combined(
        err_a, err_b)
    if not same:
        return NOT_REPRODUCED
    return REPRODUCED if None not in single else INCONCLUSIVE


def criterion_lorentzian(tolerance, sigmas, max_residual, weight_max) -> str:
    s, w = _sig(sigmas), f"{weight_max:g}"
    return (f"rms log residual of both spectrum fits <= {max_residual:g}, slow weight + {s} "
            f"<= {w} for both and tau equal within {_pct(tolerance)} of their mean or {s}; "
            f"inconclusive if all else holds and each slow weight - {s} <= {w}, else not "
            f"reproduced")


# ----------------------------------------------------------------------------- the table
def _rate_text(row) -> str:
    """eps as measured, and per disk-disk collision (the dilute limit's unit): with
    count_walls, n_col counts wall hits too, and eps per disk-disk collision is
    eps (1 + wall hits per disk-disk collision)."""
    eps = fmt(row["eps"], row["eps_err"], 4)
    if row.get("count_walls") is not True:
        return f"eps = {eps} per disk-disk collision"
    per_collision = 1.0 + row["wall_hits_per_collision"]
    return (f"eps = {eps} per event of n_col (disk-disk collisions and wall hits), "
            f"{fmt(row['eps'] * per_collision, row['eps_err'] * per_collision, 4)} per "
            "disk-disk collision")


def _identified(row, before="; ", after="") -> str:
    """What the measured text says of a slow weight > 0 that the runs' fits do not pin down
    (analysis.lorentzian: `slow_weight_identified`)."""
    if row.get("slow_weight_identified") is False and _ok(row.get("slow_weight")) and (
            row["slow_weight"] > 0):
        runs = row.get("slow_weight_identified_runs")
        share = f": {runs:.0f} of {row['seeds']:.0f} runs" if _ok(runs) else ""
        return f"{before}poorly identified{share}{after}"
    return ""


def fmt(value, error=None, digits=3) -> str:
    if not isinstance(value, float) or not math.isfinite(value):
        return str(value)
    if error is None or not isinstance(error, float) or not math.isfinite(error):
        return f"{value:.{digits}g}"
    return f"{value:.{digits}g} ± {error:.2g}"


def restitution(row, sep=" = ") -> str:
    """'e = 0.5' of a scene's table row, with ', r = 0.9' when the normal restitution r < 1;
    for rough disks that rotate 'alpha = 1, beta = -0.5, kappa = 0.5' (e is unused)."""
    kappa = row.get("kappa", 0.0)
    if isinstance(kappa, float) and kappa > 0:
        return (f"alpha{sep}{row['r']:g}, beta{sep}{row['beta']:g}, "
                f"kappa{sep}{kappa:g}")
    text = f"e{sep}{row['e']:g}"
    r = row.get("r", 1.0)
    return text + (f", r{sep}{r:g}" if isinstance(r, float) and r != 1.0 else "")


def _rows_for(reading, paper, control, tables, t, variant=""):
    """The claim rows of one reading for one inelastic scene `paper` (+ its elastic control).
    Every parameter a row names (e, r, the lag) is read from the tables of those scenes."""
    d, s, p, x, lz = (tables[k] for k in ("dissipation", "spectra", "pdf", "displacement",
                                          "lorentzian"))
    sig = t["sigmas"]
    # e (and r) of the two runs, from the dissipation table (every scene records energy).
    ep, ec = restitution(d[paper]), restitution(d[control])
    ep_, ec_ = restitution(d[paper], "="), restitution(d[control], "=")
    suffix = f"_{variant}" if variant else ""
    tag = f" [{variant}: transient {int(d[paper]['transient'])}]" if variant else ""
    rows = []

    def add(cid, claim, reading, scenes, measured, value, error, reference, verdict):
        rows.append(dict(id=cid + suffix, claim=claim + tag, reading=reading, scenes=scenes,
                         measured=measured, value=value, error=error, reference=reference,
                         verdict=verdict))

    dp = d[paper]
    drift = dp["eps_second_half"] - dp["eps_first_half"]
    drift_err = combined(dp["eps_first_half_err"], dp["eps_second_half_err"])
    add("exponential", "E decays exponentially in n_col, one rate eps (Fig. 2)", reading, paper,
        f"eps first / second half of the observation {fmt(dp['eps_first_half'], dp['eps_first_half_err'], 4)}"
        f" / {fmt(dp['eps_second_half'], dp['eps_second_half_err'], 4)} (over "
        f"{int(dp['seeds'])} seeds): drift {drift / dp['eps']:+.0%} ± {drift_err / dp['eps']:.0%}"
        f"; min R^2 of log E vs n_col {dp['r_squared_min']:.4f}",
        drift / dp["eps"], drift_err / dp["eps"],
        criterion_single_exponential(sig, t["eps_drift_max"]),
        verdict_single_exponential(dp["eps_first_half"], dp["eps_first_half_err"],
                                   dp["eps_second_half"], dp["eps_second_half_err"], sig,
                                   t["eps_drift_max"]))
    add("rate", "a mean dissipation rate eps > 0", reading, paper,
        _rate_text(dp) + "; dilute limit "
        + ("(two-temperature theory of rough disks)" if dp.get("kappa", 0) > 0 else
           "(1-e^2)/(2N)") + f" = {dp['eps_dilute_limit']:.4g} per disk-disk collision",
        dp["eps"], dp["eps_err"], criterion_positive_rate(sig),
        verdict_positive_rate(dp["eps"], dp["eps_err"], sig))
    sp = s[paper]
    add("spectrum", "spectrum of E~ ~ 1/f^2 (Fig. 4)", reading, paper,
        f"slope {fmt(sp['slope'], sp['slope_err'])}; shuffled-increment null "
        f"{fmt(sp['null_slope'], sp['null_slope_err'])}; drift-aware null "
        f"{fmt(sp['drift_null_slope'], sp['drift_null_slope_err'])}",
        sp["slope"], sp["slope_err"], criterion_slope(SLOPE_TARGET, t["slope_tolerance"], sig),
        verdict_slope(sp["slope"], sp["slope_err"], SLOPE_TARGET, t["slope_tolerance"], sig))
    add("null", "1/f^2 is more than a random walk of independent losses (shuffled null)",
        reading, paper, f"slope {fmt(sp['slope'], sp['slope_err'])} vs null "
        f"{fmt(sp['null_slope'], sp['null_slope_err'])}",
        sp["slope"] - sp["null_slope"], combined(sp["slope_err"], sp["null_slope_err"]),
        criterion_differs(sig),
        verdict_differs(sp["slope"], sp["slope_err"], sp["null_slope"], sp["null_slope_err"],
                        sig))
    add("drift_null", "1/f^2 is more than drift of eps plus a random walk (drift-aware null)",
        reading, paper, f"slope {fmt(sp['slope'], sp['slope_err'])} vs null shuffled within "
        f"windows of {int(sp['drift_window'])} collisions "
        f"{fmt(sp['drift_null_slope'], sp['drift_null_slope_err'])}",
        sp["slope"] - sp["drift_null_slope"],
        combined(sp["slope_err"], sp["drift_null_slope_err"]),
        criterion_differs(sig),
        verdict_differs(sp["slope"], sp["slope_err"], sp["drift_null_slope"],
                        sp["drift_null_slope_err"], sig))
    if paper in p and control in p:
        pp, pc = p[paper], p[control]
        verdict = verdict_non_gaussian(pp["kurtosis_normalised"], pp["kurtosis_normalised_err"],
                                       pc["kurtosis_normalised"], pc["kurtosis_normalised_err"],
                                       sig, t["gaussian_margin"], t["kurtosis_resolution"])
        limit = resolution_note(pp["kurtosis_normalised_err"], int(pp["seeds"]), t) if (
            verdict == INCONCLUSIVE) else ""
        add("pdf", f"PDF of v~_x non-Gaussian at {ep}, Gaussian at {ec} (Fig. 5)", reading,
            f"{paper}, {control}",
            (f"{limit}; " if limit else "") +
            f"excess kurtosis, each snapshot's v~_x over its own rms: {ep_} "
            f"{fmt(pp['kurtosis_normalised'], pp['kurtosis_normalised_err'])}, {ec_} "
            f"{fmt(pc['kurtosis_normalised'], pc['kurtosis_normalised_err'])}; pooled: "
            f"{fmt(pp['kurtosis_pooled'], pp['kurtosis_pooled_err'])} vs "
            f"{fmt(pc['kurtosis_pooled'], pc['kurtosis_pooled_err'])}",
            pp["kurtosis_normalised"], pp["kurtosis_normalised_err"],
            criterion_non_gaussian(ep_, ec_, sig, t["gaussian_margin"],
                                   t["kurtosis_resolution"]), verdict)
    if paper in x and control in x:
        xp, xc = x[paper], x[control]
        lag = int(xp["lag_snapshots"])
        add("eddy", f"eddy-like displacement field over dn = {lag} x "
            f"{int(xp['lag_collisions']) // lag} (Fig. 6)", reading,
            f"{paper}, {control}",
            f"vortex number (angular momentum at every scale / shuffled null, null mean "
            f"{xp['vortex_null_mean']:.2g}): {ep_} "
            f"{fmt(xp['vortex_number'], xp['vortex_number_err'])}, {ec_} "
            f"{fmt(xc['vortex_number'], xc['vortex_number_err'])}; cell enstrophy / null "
            f"{fmt(xp['eddy_ratio'], xp['eddy_ratio_err'])} vs "
            f"{fmt(xc['eddy_ratio'], xc['eddy_ratio_err'])}; coherence / null "
            f"{fmt(xp['coherence_ratio'], xp['coherence_ratio_err'])} vs "
            f"{fmt(xc['coherence_ratio'], xc['coherence_ratio_err'])}",
            xp["vortex_number"], xp["vortex_number_err"],
            criterion_eddies(ec, sig),
            verdict_eddies(xp["vortex_number"], xp["vortex_number_err"], xc["vortex_number"],
                           xc["vortex_number_err"], xp["vortex_null_mean"], sig))
    if paper in lz and control in lz:
        lp, lc = lz[paper], lz[control]
        add("lorentzian", f"single-disk spectrum Lorentzian, same for {ep} and {ec}",
            reading, f"{paper}, {control}",
            f"v_x / sqrt(E/N): Lorentzian tau {ep_} {fmt(lp['tau'], lp['tau_err'])}, {ec_} "
            f"{fmt(lc['tau'], lc['tau_err'])} collisions (raw v~_x: {lp['tau_raw']:.3g} / "
            f"{lc['tau_raw']:.3g}); autocorrelation tau {lp['tau_acf']:.3g} / "
            f"{lc['tau_acf']:.3g}; slow component of C(t): weight "
            f"{fmt(lp['slow_weight'], lp['slow_weight_err'], 2)} (tau {lp['tau_slow']:.3g}"
            f"{_identified(lp)}) vs {fmt(lc['slow_weight'], lc['slow_weight_err'], 2)}"
            f"{_identified(lc, ' (', ')')}",
            lp["tau"] - lc["tau"], combined(lp["tau_err"], lc["tau_err"]),
            criterion_lorentzian(t["tau_tolerance"], sig, t["lorentzian_max_residual"],
                                 t["slow_weight_max"]),
            verdict_lorentzian(lp["tau"], lp["tau_err"], lc["tau"], lc["tau_err"],
                               lp["rms_log_residual"], lc["rms_log_residual"],
                               lp["slow_weight"], lp["slow_weight_err"], lc["slow_weight"],
                               lc["slow_weight_err"], t["tau_tolerance"], sig,
                               t["lorentzian_max_residual"], t["slow_weight_max"]))
    return rows


def build_rows(readings, tables, thresholds):
    """Rows of the claims table: for every reading, the paper's protocol (scene `paper`), then,
    if the reading names one, the same claims for the `stationary` scene (a longer transient,
    same observation).

    readings: {reading: {paper, control[, stationary]}}; tables: {"dissipation", "spectra",
    "pdf", "displacement", "lorentzian"} -> {scene: row dict}; thresholds: config `claims:`
    (keys it leaves out: DEFAULT_THRESHOLDS, the schema's defaults).
    Row keys: id, claim, reading, scenes, measured, value, error, reference (the criterion:
    every threshold of the verdict), verdict.
    """
    thresholds = thresholds_of(thresholds)
    rows = []
    for reading, pair in readings.items():
        rows += _rows_for(reading, pair["paper"], pair["control"], tables, thresholds)
        if pair.get("stationary"):
            rows += _rows_for(reading, pair["stationary"], pair["control"], tables, thresholds,
                              variant="stationary")
        # Rough disks that rotate, against their rotating elastic control: does each claim
        # survive rotation? (rows tagged with the scene's name)
        for scene in pair.get("rotating", []):
            rows += _rows_for(reading, scene, pair["rotating_control"], tables, thresholds,
                              variant=scene)
    return rows


SCENE_COLUMNS = ("geometry", "phi", "e", "r", "n_disks", "seeds", "transient", "collisions",
                 "count_walls")


def markdown(rows, scenes=None) -> str:
    """The claims table as Markdown; with `scenes` ({scene: parameters}, the pipeline's scene
    infos) followed by the parameters of every scene the rows name."""
    out = ["# Claims of Taguchi & Takayasu (1995) and what this reproduction measured", "",
           "Generated by the `claims` rule from results/tables/*.csv; do not edit.", "",
           "| claim | reading | measured | criterion | verdict |",
           "| --- | --- | --- | --- | --- |"]
    for r in rows:
        out.append(f"| {r['claim']} | {r['reading']} | {r['measured']} | {r['reference']} "
                   f"| **{r['verdict']}** |")
    if scenes:
        named = [s for s in scenes if any(s in r["scenes"].split(", ") for r in rows)]
        # Rough disks add kappa and beta (and use no e: "-"), other scenes show "-" there.
        columns = SCENE_COLUMNS + (("kappa", "beta") if any(
            "kappa" in scenes[s] for s in named) else ())
        out += ["", "## Scenes", "", "| scene | " + " | ".join(columns) + " |",
                "| --- " * (len(columns) + 1) + "|"]

        def cell(info, c):
            value = info.get(c, "-") if not (c == "e" and "kappa" in info) else "-"
            return fmt(value) if isinstance(value, float) else str(value)

        for s in named:
            out.append(f"| {s} | " + " | ".join(cell(scenes[s], c) for c in columns) + " |")
    return "\n".join(out) + "\n"
