"""The tidy table of a sweep: one row per point and measure, with its error, null and verdict.

Numbers in, rows out (no I/O). The measures are read from the analysis tables of the points
(the columns of results/tables/<stage>.csv, produced by the paper's analysis scripts) and the
clustering summary (analysis.clustering); the verdicts are those of the claims table
(edmd.pipeline.claims.build_rows), with each inelastic point as the paper's scene and its e = 1 twin
as the control. Tests: tests/test_sweeps.py.
"""

from __future__ import annotations

import math

from edmd.analysis.instability import alpha_effective, box_over_critical, critical_length
from edmd.pipeline.claims import INCONCLUSIVE, build_rows, combined, resolution_note
from edmd.pipeline.precision import seeds_needed

NAN = float("nan")
# The two ways a sweep over N compares sizes: the same collisions per disk, or the same
# energy decay as its point at the base's N (edmd.pipeline.precision).
COLLISIONS = "equal collisions per disk"
COOLING = "equal cooling"

# measure -> (claim id whose verdict the row carries, what the null column holds)
MEASURES = {
    "eps": ("rate", "dilute limit (1 - e^2) / (2N)"),
    "eps_over_dilute": ("", "1 (molecular chaos, dilute)"),
    "eps_drift": ("exponential", "0 (one rate)"),
    "slope": ("spectrum", "slope of the shuffled-increment null"),
    "slope_excess_shuffled": ("null", "0"),
    "slope_excess_drift": ("drift_null", "0"),
    "drift_null_slope": ("", "slope of the shuffled-increment null"),
    "kurtosis_normalised": ("pdf", "the e = 1 control's value"),
    "kurtosis_pooled": ("", "the e = 1 control's value"),
    "vortex_number": ("eddy", "mean of its shuffled null"),
    "vortex_over_null": ("", "1"),
    "vortex_over_control": ("eddy", "1"),
    "tau": ("lorentzian", "the e = 1 control's value"),
    "tau_free_times": ("", "the e = 1 control's value"),
    "clustering": ("", "the e = 1 control's value (ideal gas 1)"),
    "clustering_growth": ("", "0"),
    "sk_low": ("", "the e = 1 control's value (ideal gas 1)"),
    "shear_box_over_critical": ("", "1 (onset of the shear instability)"),
    "alpha_effective": ("", ""),
}


def _f(row, key):
    try:
        value = float(row[key])
    except (KeyError, TypeError, ValueError):
        return NAN
    return value


def _ratio(a, a_err, b, b_err):
    if not (math.isfinite(a) and math.isfinite(b)) or b == 0:
        return NAN, NAN
    r = a / b
    rel = combined(a_err / a if a else 0.0, b_err / b) if math.isfinite(a_err) and math.isfinite(
        b_err) else NAN
    return r, abs(r) * rel


def point_measures(point, tables, clustering, box) -> dict:
    """{measure: (value, error, null)} of one point. tables: {stage: {scene: row}} with
    stages dissipation, spectra, pdf, displacement, lorentzian; clustering: {scene: row};
    box: (width, height) of the point's box."""
    scene, control = point["scene"], point.get("control")
    d = tables["dissipation"].get(scene, {})
    s = tables["spectra"].get(scene, {})
    p, pc = tables["pdf"].get(scene, {}), tables["pdf"].get(control, {})
    x, xc = tables["displacement"].get(scene, {}), tables["displacement"].get(control, {})
    lz, lc = tables["lorentzian"].get(scene, {}), tables["lorentzian"].get(control, {})
    c, cc = clustering.get(scene, {}), clustering.get(control, {})
    n = point["n_disks"]
    out = {}
    eps, eps_err, lim = _f(d, "eps"), _f(d, "eps_err"), _f(d, "eps_dilute_limit")
    out["eps"] = (eps, eps_err, lim)
    out["eps_over_dilute"] = (eps / lim, eps_err / lim, 1.0) if lim > 0 else (NAN, NAN, 1.0)
    first, second = _f(d, "eps_first_half"), _f(d, "eps_second_half")
    drift_err = combined(_f(d, "eps_first_half_err"), _f(d, "eps_second_half_err"))
    out["eps_drift"] = ((second - first) / eps, drift_err / eps, 0.0) if eps > 0 else (
        NAN, NAN, 0.0)
    slope, slope_err = _f(s, "slope"), _f(s, "slope_err")
    null, null_err = _f(s, "null_slope"), _f(s, "null_slope_err")
    drift, drift_err = _f(s, "drift_null_slope"), _f(s, "drift_null_slope_err")
    out["slope"] = (slope, slope_err, null)
    out["slope_excess_shuffled"] = (slope - null, combined(slope_err, null_err), 0.0)
    out["slope_excess_drift"] = (slope - drift, combined(slope_err, drift_err), 0.0)
    out["drift_null_slope"] = (drift, drift_err, null)
    for key in ("kurtosis_normalised", "kurtosis_pooled"):
        out[key] = (_f(p, key), _f(p, f"{key}_err"), _f(pc, key))
    vn, vn_err, vnull = _f(x, "vortex_number"), _f(x, "vortex_number_err"), _f(
        x, "vortex_null_mean")
    out["vortex_number"] = (vn, vn_err, vnull)
    r, r_err = _ratio(vn, vn_err, vnull, 0.0)
    out["vortex_over_null"] = (r, r_err, 1.0)
    r, r_err = _ratio(vn, vn_err, _f(xc, "vortex_number"), _f(xc, "vortex_number_err"))
    out["vortex_over_control"] = (r, r_err, 1.0)
    out["tau"] = (_f(lz, "tau"), _f(lz, "tau_err"), _f(lc, "tau"))
    # In mean free times of a disk (N / 2 collisions of the system): comparable across N.
    out["tau_free_times"] = tuple(x * 2.0 / n for x in out["tau"])
    out["clustering"] = (_f(c, "occupancy"), _f(c, "occupancy_err"), _f(cc, "occupancy"))
    out["clustering_growth"] = (
        _f(c, "occupancy_second") - _f(c, "occupancy_first"),
        combined(_f(c, "occupancy_first_err"), _f(c, "occupancy_second_err")), 0.0)
    out["sk_low"] = (_f(c, "sk"), _f(c, "sk_err"), _f(cc, "sk"))
    if eps > 0:
        ratio = box_over_critical(box[0], box[1], n, eps, walls=point.get("walls", True))
        # eps enters as eps^(1/2): its relative error halves.
        out["shear_box_over_critical"] = (ratio, 0.5 * ratio * eps_err / eps, 1.0)
        out["alpha_effective"] = (alpha_effective(n * eps), 0.5 * n * eps_err /
                                  max(alpha_effective(n * eps), 1e-12), NAN)
    else:
        out["shear_box_over_critical"] = (0.0, 0.0, 1.0)
        out["alpha_effective"] = (1.0, 0.0, NAN)
    return out


def verdicts(points, tables, thresholds) -> dict:
    """{scene: {claim id: verdict}} from edmd.pipeline.claims, each inelastic point with its control."""
    readings = {p["scene"]: dict(paper=p["scene"], control=p.get("control"))
                for p in points if not p["elastic"] and p["scene"] in tables["spectra"]}
    rows = build_rows(readings, tables, thresholds)
    out = {}
    for row in rows:
        out.setdefault(row["reading"], {})[row["id"]] = row["verdict"]
    return out


def seeds_note(error, seeds, target) -> tuple[float, str]:
    """(seeds the target needs, and when the run has fewer, what that costs the measure)."""
    if not (math.isfinite(error) and seeds >= 2 and target):
        return NAN, ""
    needed = seeds_needed(error, seeds, target)
    if needed <= seeds:
        return needed, ""
    return needed, f"{seeds} seeds give ± {error:.2g}; {needed} needed for ± {target:g}"


def tidy_rows(sweep, points, tables, clustering, boxes, thresholds, precision=None) -> list[dict]:
    """Rows of results/tables/sweep_<sweep>.csv. points: dicts with scene, values, n_disks,
    reused, control, elastic, info (scene_info), family (COLLISIONS or COOLING, with its
    cooling_factor); boxes: {scene: (width, height)}; precision: {measure: standard error
    asked} (config sweeps.<name>.precision). Each row states the seeds the point ran, the
    seeds its measure's precision needs and, where they are fewer, a note that says so
    (and an inconclusive verdict limited by seeds says so too)."""
    precision = precision or {}
    verdict = verdicts(points, tables, thresholds)
    rows = []
    for point in points:
        info = point["info"]
        measures = point_measures(point, tables, clustering, boxes[point["scene"]])
        log_drop = _f(tables["dissipation"].get(point["scene"], {}), "log_drop")
        for measure, (value, error, null) in measures.items():
            claim, null_meaning = MEASURES[measure]
            if point["elastic"]:
                v = "control" if claim else ""
            else:
                v = verdict.get(point["scene"], {}).get(claim, "") if claim else ""
            needed, note = seeds_note(error, info["seeds"], precision.get(measure))
            if v == INCONCLUSIVE and measure == "kurtosis_normalised":
                note = "; ".join(filter(None, [note, resolution_note(
                    error, info["seeds"], thresholds)]))
            rows.append(dict(
                sweep=sweep, scene=point["scene"], reused=bool(point["reused"]),
                geometry=info["geometry"], phi=info["phi"], e=info["e"], r=info["r"],
                n_disks=info["n_disks"], transient_per_disk=info["transient"] / info["n_disks"],
                collisions_per_disk=info["collisions"] / info["n_disks"], seeds=info["seeds"],
                box_width=boxes[point["scene"]][0], box_height=boxes[point["scene"]][1],
                family=point.get("family", COLLISIONS),
                cooling_factor=point.get("cooling_factor", 1.0),
                # N of the point whose cooling an equal-cooling point matches.
                reference_n=point.get("reference_n", NAN),
                log_drop=log_drop,  # ln E lost over the observation (mean over seeds)
                measure=measure, value=value, error=error, null=null, null_is=null_meaning,
                claim=claim, verdict=v, precision=precision.get(measure, NAN),
                seeds_needed=needed, note=note,
            ))
    return rows


def critical_length_of(row_eps, n_disks, width, height) -> float:
    """L_c (analysis.instability) of a point from its eps and box."""
    area = width * height
    return critical_length(n_disks * row_eps, n_disks / area, n_disks * math.pi / area)
