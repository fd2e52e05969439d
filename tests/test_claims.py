"""Verdict rules of edmd.pipeline.claims: reproduced / not reproduced / inconclusive on known numbers."""

from __future__ import annotations

import inspect
import math
import re
import sys
from pathlib import Path

import pytest
import yaml

try:
    import edmd  # noqa: F401
except ImportError:  # running from a checkout without an installed package
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from edmd.pipeline import claims as c
from edmd.pipeline.claims import INCONCLUSIVE as INC
from edmd.pipeline.claims import NOT_REPRODUCED as NOT
from edmd.pipeline.claims import REPRODUCED as REP

NAN = float("nan")
ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("first, first_err, second, second_err, expected", [
    (1.0e-3, 2e-5, 1.02e-3, 2e-5, REP),   # no drift, resolved
    (1.0e-3, 1e-6, 1.05e-3, 1e-6, REP),   # significant but below 20%: one rate is a fair model
    (1.17e-3, 3.4e-5, 0.93e-3, 5.2e-5, NOT),  # the paper protocol, tight box: -23% +- 6%
    (1.0e-3, 2e-4, 1.1e-3, 2e-4, INC),    # errors wider than the allowed drift
    (1.0e-3, 2e-4, 1.5e-3, 2e-4, INC),    # large but not significant
    (NAN, 1e-5, 1e-3, 1e-5, INC),
])
def test_single_exponential(first, first_err, second, second_err, expected):
    assert c.verdict_single_exponential(first, first_err, second, second_err, 2.0, 0.2) == expected


def test_positive_rate():
    assert c.verdict_positive_rate(1e-3, 1e-5, 2) == REP
    assert c.verdict_positive_rate(0.0, 0.0, 2) == NOT  # elastic: E conserved exactly
    assert c.verdict_positive_rate(1e-5, 1e-5, 2) == INC


def test_slope_verdict():
    assert c.verdict_slope(-2.05, 0.05, -2, 0.3, 2) == REP
    assert c.verdict_slope(-1.0, 0.05, -2, 0.3, 2) == NOT
    assert c.verdict_slope(-2.0, 0.5, -2, 0.3, 2) == INC
    assert c.verdict_slope(NAN, 0.1, -2, 0.3, 2) == INC


def test_differs_from_null():
    assert c.verdict_differs(-2.5, 0.1, -2.0, 0.02, 2) == REP
    assert c.verdict_differs(-2.05, 0.1, -2.0, 0.02, 2) == NOT
    assert c.verdict_differs(-2.5, NAN, -2.0, 0.02, 2) == INC


def test_non_gaussian_verdict():
    assert c.verdict_non_gaussian(1.5, 0.3, 0.01, 0.02, 2, 0.1, 0.5) == REP
    assert c.verdict_non_gaussian(0.02, 0.02, 0.0, 0.02, 2, 0.1, 0.5) == NOT
    assert c.verdict_non_gaussian(0.3, 0.4, 0.0, 0.02, 2, 0.1, 0.5) == INC
    # The stationary tight row: e = 1 at -0.154 +- 0.051 is within 2 sigma + 0.1 of 0.
    assert c.verdict_non_gaussian(1.5, 0.2, -0.154, 0.051, 2, 0.1, 0.5) == REP
    assert c.verdict_non_gaussian(1.5, 0.2, -0.154, 0.051, 2, 0.0, 0.5) == NOT
    assert c.verdict_non_gaussian(1.5, 0.3, -0.154, 0.051, 2, 0.0, 0.5) == INC  # 2 sigma > 0.5


def test_eddy_verdict():
    assert c.verdict_eddies(200.0, 10.0, 13.0, 5.0, 1.6, 2) == REP
    assert c.verdict_eddies(1.7, 0.2, 1.6, 0.1, 1.6, 2) == NOT  # at the null: no eddies
    assert c.verdict_eddies(90.0, 38.0, 49.0, 13.0, 1.7, 2) == INC  # eddies, elastic too
    assert c.verdict_eddies(NAN, 1.0, 1.0, 1.0, 1.6, 2) == INC


def test_lorentzian_verdict():
    ok = dict(residual_a=0.05, residual_b=0.05, tolerance=0.2, sigmas=2, max_residual=0.35,
              weight_max=0.1)
    single = (0.01, 0.01, 0.0, 0.01)
    assert c.verdict_lorentzian(100, 3, 105, 3, weight_a=single[0], weight_err_a=single[1],
                                weight_b=single[2], weight_err_b=single[3], **ok) == REP
    limits = (0.2, 2, 0.35, 0.1)  # tau_tolerance, sigmas, max_residual, slow_weight_max
    assert c.verdict_lorentzian(100, 3, 200, 3, 0.05, 0.05, *single, *limits) == NOT  # taus
    assert c.verdict_lorentzian(100, 3, 100, 3, 0.9, 0.1, *single, *limits) == NOT  # bad fit
    # The literal box: a slow component of weight 0.45 +- 0.05 at e = 0.5 -> two time scales.
    assert c.verdict_lorentzian(124, 3, 104, 2, 0.05, 0.05, 0.45, 0.05, 0.04, 0.02,
                                *limits) == NOT
    # Weight 0.15 +- 0.06 straddles 0.1: cannot tell.
    assert c.verdict_lorentzian(106, 2, 117, 5, 0.05, 0.05, 0.15, 0.06, 0.0, 0.0,
                                *limits) == INC
    assert c.verdict_lorentzian(NAN, 3, 100, 3, 0.05, 0.05, *single, *limits) == INC


THRESHOLDS = dict(sigmas=2.0, eps_drift_max=0.2, slope_tolerance=0.3, tau_tolerance=0.2,
                  slow_weight_max=0.1)


def tables(scenes, control):
    d = {s: dict(seeds=10.0, eps=1e-3, eps_err=1e-5, eps_first_half=1e-3,
                 eps_first_half_err=1e-5, eps_second_half=1.01e-3, eps_second_half_err=1e-5,
                 eps_dilute_limit=1.46e-3, r_squared_min=0.999, transient=5120.0, e=0.5, r=1.0)
         for s in scenes}
    d[control] = dict(d[scenes[0]], e=1.0)
    s = {k: dict(slope=-2.6, slope_err=0.05, null_slope=-2.0, null_slope_err=0.02,
                 drift_null_slope=-2.1, drift_null_slope_err=0.03, drift_window=1280.0)
         for k in scenes}
    pdf = {k: dict(kurtosis_normalised=1.5, kurtosis_normalised_err=0.3, kurtosis_pooled=2.0,
                   kurtosis_pooled_err=0.4, seeds=10.0) for k in scenes}
    pdf[control] = dict(kurtosis_normalised=0.0, kurtosis_normalised_err=0.02,
                        kurtosis_pooled=0.0, kurtosis_pooled_err=0.02, seeds=10.0)
    x = {k: dict(vortex_number=200.0, vortex_number_err=10.0, vortex_null_mean=1.6,
                 eddy_ratio=3.0, eddy_ratio_err=0.1, coherence_ratio=3.0,
                 coherence_ratio_err=0.1, lag_snapshots=20.0, lag_collisions=5120.0)
         for k in scenes}
    x[control] = dict(x[scenes[0]], vortex_number=10.0, vortex_number_err=3.0)
    lz = {k: dict(tau=100.0, tau_err=3.0, tau_raw=100.0, tau_acf=101.0, rms_log_residual=0.05,
                  slow_weight=0.0, slow_weight_err=0.01, tau_slow=300.0)
          for k in scenes + [control]}
    return dict(dissipation=d, spectra=s, pdf=pdf, displacement=x, lorentzian=lz)


def test_rows_cover_every_claim_for_both_readings_and_the_stationary_variant():
    readings = {"tight": {"paper": "p", "control": "c", "stationary": "s"},
                "literal": {"paper": "p", "control": "c"}}
    rows = c.build_rows(readings, tables(["p", "s"], "c"), THRESHOLDS)
    ids = [r["id"] for r in rows]
    base = ["exponential", "rate", "spectrum", "null", "drift_null", "pdf", "eddy", "lorentzian"]
    assert ids == base + [f"{i}_stationary" for i in base] + base
    assert all(r["verdict"] in c.VERDICTS for r in rows)
    verdicts = {r["id"]: r["verdict"] for r in rows[:8]}
    assert verdicts == dict(exponential=REP, rate=REP, spectrum=NOT, null=REP, drift_null=REP,
                            pdf=REP, eddy=REP, lorentzian=REP)
    assert "[stationary: transient 5120]" in rows[8]["claim"]
    md = c.markdown(rows)
    assert md.count("\n| ") == len(rows) + 2  # header, rule, one line per row


def test_rotating_scenes_repeat_every_claim_against_their_control():
    readings = {"tight": {"paper": "p", "control": "c", "rotating": ["r1", "r2"],
                          "rotating_control": "rc"}}
    t = tables(["p", "r1", "r2"], "c")
    for table in t.values():  # the rotating control: a copy of the elastic control's rows
        if "c" in table:
            table["rc"] = dict(table["c"])
    t["dissipation"]["r1"].update(kappa=0.5, beta=-0.5)
    t["dissipation"]["r2"].update(kappa=0.5, beta=0.0)
    t["dissipation"]["rc"].update(kappa=0.5, beta=1.0)
    rows = c.build_rows(readings, t, THRESHOLDS)
    base = ["exponential", "rate", "spectrum", "null", "drift_null", "pdf", "eddy", "lorentzian"]
    assert [r["id"] for r in rows] == base + [f"{i}_r1" for i in base] + [f"{i}_r2" for i in base]
    rotating = [r for r in rows if r["id"].endswith("_r1")]
    assert all("[r1: transient" in r["claim"] for r in rotating)
    assert all("rc" in r["scenes"] for r in rotating if "," in r["scenes"])
    assert "two-temperature theory" in rotating[1]["measured"]
    # Rough disks are named by alpha, beta, kappa: e is unused, never stated.
    text = " ".join(r[k] for r in rotating for k in ("claim", "measured", "reference"))
    assert "e = 0.5" not in text and "e=0.5" not in text
    by_id = {r["id"]: r for r in rotating}
    assert ("at alpha = 1, beta = -0.5, kappa = 0.5, Gaussian at alpha = 1, beta = 1, "
            "kappa = 0.5" in by_id["pdf_r1"]["claim"])


def test_rows_name_the_parameters_of_their_scenes():
    """Claim names, measured text and criteria state e (and r < 1) and the lag of the scenes
    in the tables, never the paper's values."""
    readings = {"tight": {"paper": "p", "control": "c"}}
    t = tables(["p"], "c")
    t["dissipation"]["p"].update(e=0.8, r=0.9)
    t["displacement"]["p"].update(lag_snapshots=10.0, lag_collisions=640.0)
    rows = c.build_rows(readings, t, THRESHOLDS)
    text = " ".join(r[k] for r in rows for k in ("claim", "measured", "reference"))
    assert "e = 0.5" not in text and "e=0.5" not in text and "256" not in text
    by_id = {r["id"]: r for r in rows}
    assert "at e = 0.8, r = 0.9, Gaussian at e = 1" in by_id["pdf"]["claim"]
    assert "e=0.8, r=0.9 " in by_id["pdf"]["measured"]
    assert "dn = 10 x 64" in by_id["eddy"]["claim"]
    assert "same for e = 0.8, r = 0.9 and e = 1" in by_id["lorentzian"]["claim"]
    scenes = {s: dict(geometry="tight", phi=1.3, e=e, r=1.0, n_disks=64, seeds=4,
                      transient=1280, collisions=2560) for s, e in (("p", 0.8), ("c", 1.0))}
    assert "| p | tight | 1.3 | 0.8 | 1 | 64 | 4 | 1280 | 2560 |" in c.markdown(rows, scenes)


# ----------------------------------------------------------------------------- criterion = verdict
# Each row's criterion is read as a rule: the test's templates below are that text with {N} for
# a number and {P} for a percentage; each oracle applies the rule with the numbers read from the
# row's own text (never from the thresholds), to the row's inputs. Inputs sit just below, at and
# just above every threshold; the expected verdict of each case is also written out by hand.
# A threshold the verdict uses but the text does not print (or prints with another value) makes
# the oracle disagree with the verdict somewhere in the cases.
H = 2.0 ** -24  # "just below / above": a step far above rounding, far below every threshold
# Dyadic thresholds: a case "at" a threshold is exactly at it in floating point.
EXACT = dict(sigmas=2.0, eps_drift_max=0.25, slope_tolerance=0.25, tau_tolerance=0.25,
             slow_weight_max=0.125, gaussian_margin=0.125, kurtosis_resolution=0.5,
             lorentzian_max_residual=0.375)
OTHER = dict(sigmas=3.0, eps_drift_max=0.125, slope_tolerance=0.5, tau_tolerance=0.5,
             slow_weight_max=0.25, gaussian_margin=0.0, kurtosis_resolution=0.25,
             lorentzian_max_residual=0.5)
THRESHOLD_SETS = [("defaults", c.DEFAULT_THRESHOLDS, False), ("exact", EXACT, True),
                  ("other", OTHER, False)]

TEMPLATES = {
    "exponential": "eps of the two halves differ by <= {P} of their mean, with {N} sigma <= {P}; "
                   "not reproduced if by > {P} and > {N} sigma, else inconclusive",
    "rate": "eps > {N} sigma; not reproduced if eps <= -{N} sigma, else inconclusive",
    "spectrum": "slope within {N} ± ({N} + {N} sigma) and {N} sigma <= {N}; not reproduced if "
                "outside, else inconclusive",
    "null": "slope differs from the null's by > {N} sigma, else not reproduced",
    "drift_null": "slope differs from the null's by > {N} sigma, else not reproduced",
    "pdf": "kurtosis at e=0.5 > {N} sigma and at e=1 within 0 ± ({N} sigma + {N}) (Gaussian 0, "
           "exponential 3); failing that, inconclusive if {N} sigma at e=0.5 > {N}, else not "
           "reproduced",
    "eddy": "vortex number above its null's mean and the e = 1 control by > {N} sigma each; "
            "inconclusive if above only one, else not reproduced",
    "lorentzian": "rms log residual of both spectrum fits <= {N}, slow weight + {N} sigma <= {N} "
                  "for both and tau equal within {P} of their mean or {N} sigma; inconclusive "
                  "if all else holds and each slow weight - {N} sigma <= {N}, else not "
                  "reproduced",
}
_NUMBER = r"(-?\d+(?:\.\d+)?(?:e[-+]?\d+)?)"


def read_criterion(cid, text):
    """The numbers of a criterion in the order they appear (percentages as fractions), or
    None if the text is not the template's rule."""
    template = TEMPLATES[cid]
    parts = re.split(r"(\{[NP]\})", template)
    pattern = "".join(_NUMBER if p == "{N}" else _NUMBER + "%" if p == "{P}" else re.escape(p)
                      for p in parts)
    m = re.fullmatch(pattern, text)
    if m is None:
        return None
    kinds = [p for p in parts if p in ("{N}", "{P}")]
    return [float(g) / 100 if k == "{P}" else float(g) for g, k in zip(m.groups(), kinds)]


def _verdict(rep, not_rep):
    return REP if rep else NOT if not_rep else INC


def oracle_exponential(n, tb):
    d1, s1, d2, d3, s2 = n
    dp = tb["dissipation"]["p"]
    first, second = dp["eps_first_half"], dp["eps_second_half"]
    d, m = abs(second - first), 0.5 * (first + second)
    s = math.sqrt(dp["eps_first_half_err"] ** 2 + dp["eps_second_half_err"] ** 2)
    return _verdict(d <= d1 * m and s1 * s <= d2 * m, d > d3 * m and d > s2 * s)


def oracle_rate(n, tb):
    s1, s2 = n
    dp = tb["dissipation"]["p"]
    return _verdict(dp["eps"] > s1 * dp["eps_err"], dp["eps"] <= -s2 * dp["eps_err"])


def oracle_spectrum(n, tb):
    target, tol1, s1, s2, tol2 = n
    sp = tb["spectra"]["p"]
    inside = abs(sp["slope"] - target) <= tol1 + s1 * sp["slope_err"]
    return _verdict(inside and s2 * sp["slope_err"] <= tol2, not inside)


def oracle_differs(null):
    def oracle(n, tb):
        (s,) = n
        sp = tb["spectra"]["p"]
        err = math.sqrt(sp["slope_err"] ** 2 + sp[f"{null}_err"] ** 2)
        return _verdict(abs(sp["slope"] - sp[null]) > s * err, True)
    return oracle


def oracle_pdf(n, tb):
    s1, s2, margin, s3, resolution = n
    k, ke = tb["pdf"]["p"], tb["pdf"]["c"]
    rep = (k["kurtosis_normalised"] > s1 * k["kurtosis_normalised_err"] and
           abs(ke["kurtosis_normalised"]) <= s2 * ke["kurtosis_normalised_err"] + margin)
    return _verdict(rep, s3 * k["kurtosis_normalised_err"] <= resolution)


def oracle_eddy(n, tb):
    (s,) = n
    x, xe = tb["displacement"]["p"], tb["displacement"]["c"]
    above_null = x["vortex_number"] - x["vortex_null_mean"] > s * x["vortex_number_err"]
    above_control = x["vortex_number"] - xe["vortex_number"] > s * math.sqrt(
        x["vortex_number_err"] ** 2 + xe["vortex_number_err"] ** 2)
    return _verdict(above_null and above_control, not (above_null or above_control))


def oracle_lorentzian(n, tb):
    residual, s1, w1, tol, s2, s3, w2 = n
    a, b = tb["lorentzian"]["p"], tb["lorentzian"]["c"]
    fits = max(a["rms_log_residual"], b["rms_log_residual"]) <= residual
    one_scale = all(r["slow_weight"] + s1 * r["slow_weight_err"] <= w1 for r in (a, b))
    difference = abs(a["tau"] - b["tau"])
    same = (difference <= tol * 0.5 * (a["tau"] + b["tau"]) or
            difference <= s2 * math.sqrt(a["tau_err"] ** 2 + b["tau_err"] ** 2))
    maybe = all(r["slow_weight"] - s3 * r["slow_weight_err"] <= w2 for r in (a, b))
    return _verdict(fits and one_scale and same, not (fits and same and maybe))


ORACLES = dict(exponential=oracle_exponential, rate=oracle_rate, spectrum=oracle_spectrum,
               null=oracle_differs("null_slope"), drift_null=oracle_differs("drift_null_slope"),
               pdf=oracle_pdf, eddy=oracle_eddy, lorentzian=oracle_lorentzian)


def around(at, expected, h=H):
    """(offset name, value, expected verdict) just below, at and just above `at`; expected:
    the three verdicts."""
    return list(zip(("below", "at", "above"), (at - h, at, at + h), expected))


def cases(cid, t):
    """(case name, {(table, scene, column): value}, expected verdict) around each threshold."""
    S = t["sigmas"]
    out = []
    if cid == "exponential":
        D = t["eps_drift_max"]

        def halves(d, s, sign=1.0):
            return {("dissipation", "p", "eps_first_half"): 1.0 - sign * d / 2,
                    ("dissipation", "p", "eps_second_half"): 1.0 + sign * d / 2,
                    ("dissipation", "p", "eps_first_half_err"): s,
                    ("dissipation", "p", "eps_second_half_err"): 0.0}
        for sign in (1.0, -1.0):
            out += [(f"drift {sign:+g} {w} {D}", halves(d, D / (2 * S), sign), v)
                    for w, d, v in around(D, (REP, REP, NOT))]
        out += [(f"resolution {w} {D}", halves(0.0, x / S), v)
                for w, x, v in around(D, (REP, REP, INC))]
        out += [(f"significance {w} {2 * D}", halves(d, 2 * D / S), v)
                for w, d, v in around(2 * D, (INC, INC, NOT))]
    elif cid == "rate":
        e0 = 2.0 ** -10
        hx = S * e0 * 2.0 ** -20
        for at, expected in ((S * e0, (INC, INC, REP)), (-S * e0, (NOT, NOT, INC))):
            out += [(f"eps {w} {at:g}", {("dissipation", "p", "eps"): x,
                                         ("dissipation", "p", "eps_err"): e0}, v)
                    for w, x, v in around(at, expected, hx)]
    elif cid == "spectrum":
        tol = t["slope_tolerance"]
        e = tol / (2 * S)
        for sign in (1.0, -1.0):
            out += [(f"distance {sign:+g} {w}", {("spectra", "p", "slope"): -2.0 + sign * x,
                                                 ("spectra", "p", "slope_err"): e}, v)
                    for w, x, v in around(tol + S * e, (REP, REP, NOT))]
        out += [(f"error bar {w} {tol}", {("spectra", "p", "slope"): -2.0,
                                          ("spectra", "p", "slope_err"): x / S}, v)
                for w, x, v in around(tol, (REP, REP, INC))]
        out += [("outside, wide error", {("spectra", "p", "slope"): -2.0 + 3 * tol + H,
                                         ("spectra", "p", "slope_err"): tol / S}, NOT)]
    elif cid in ("null", "drift_null"):
        null = "null_slope" if cid == "null" else "drift_null_slope"
        e = 2.0 ** -4
        for sign in (1.0, -1.0):
            out += [(f"difference {sign:+g} {w}",
                     {("spectra", "p", "slope"): -2.0 + sign * x, ("spectra", "p", "slope_err"): e,
                      ("spectra", "p", null): -2.0, ("spectra", "p", f"{null}_err"): 0.0}, v)
                    for w, x, v in around(S * e, (NOT, NOT, REP))]
    elif cid == "pdf":
        M, R = t["gaussian_margin"], t["kurtosis_resolution"]
        ee = 2.0 ** -5
        y = S * ee + M

        def pdf(k, k_err, ke):
            return {("pdf", "p", "kurtosis_normalised"): k,
                    ("pdf", "p", "kurtosis_normalised_err"): k_err,
                    ("pdf", "c", "kurtosis_normalised"): ke,
                    ("pdf", "c", "kurtosis_normalised_err"): ee}
        out += [(f"e=0.5 kurtosis {w}", pdf(k, R / (2 * S), 0.0), v)
                for w, k, v in around(R / 2, (NOT, NOT, REP))]
        for sign in (1.0, -1.0):
            out += [(f"e=1 kurtosis {sign:+g} {w}", pdf(4 * R, R / (2 * S), sign * k), v)
                    for w, k, v in around(y, (REP, REP, NOT))]
        out += [(f"resolution, e=0.5 Gaussian, {w}", pdf(0.0, x / S, 0.0), v)
                for w, x, v in around(R, (NOT, NOT, INC))]
        out += [(f"resolution, e=1 non-Gaussian, {w}", pdf(100.0, x / S, y + 1.0), v)
                for w, x, v in around(R, (NOT, NOT, INC))]
        out += [("reproduced with a wide error bar", pdf(100.0, (R + H) / S, 0.0), REP)]
    elif cid == "eddy":
        null, err = 1.5, 4.0

        def eddy(n, ne):
            return {("displacement", "p", "vortex_number"): n,
                    ("displacement", "p", "vortex_number_err"): err,
                    ("displacement", "p", "vortex_null_mean"): null,
                    ("displacement", "c", "vortex_number"): ne,
                    ("displacement", "c", "vortex_number_err"): 0.0}
        out += [(f"null {w}", eddy(n, null - 100.0), v)
                for w, n, v in around(null + S * err, (INC, INC, REP))]
        out += [(f"control, above the null, {w}", eddy(100.0, 100.0 - z), v)
                for w, z, v in around(S * err, (INC, INC, REP))]
        out += [(f"control, at the null, {w}", eddy(null, null - z), v)
                for w, z, v in around(S * err, (NOT, NOT, INC))]
    elif cid == "lorentzian":
        R, W, tol = t["lorentzian_max_residual"], t["slow_weight_max"], t["tau_tolerance"]
        we, m = 2.0 ** -6, 128.0
        base = {("lorentzian", s, k): v for s in ("p", "c") for k, v in (
            ("tau", m), ("tau_err", 1.0), ("rms_log_residual", 2.0 ** -4), ("slow_weight", 0.0),
            ("slow_weight_err", we))}

        def lz(**edits):
            return {**base, **{("lorentzian", k[-1], k[:-2]): v for k, v in edits.items()}}
        for s in ("p", "c"):
            out += [(f"residual {s} {w}", lz(**{f"rms_log_residual_{s}": x}), v)
                    for w, x, v in around(R, (REP, REP, NOT))]
            out += [(f"weight {s} + sigma {w}", lz(**{f"slow_weight_{s}": W - S * we + x}), v)
                    for w, x, v in around(0.0, (REP, REP, INC))]
            out += [(f"weight {s} - sigma {w}", lz(**{f"slow_weight_{s}": W + S * we + x}), v)
                    for w, x, v in around(0.0, (INC, INC, NOT))]
            out += [(f"weight {s} straddles, residual {w}",
                     lz(**{f"slow_weight_{s}": W, f"rms_log_residual_{s}": x}), v)
                    for w, x, v in around(R, (INC, INC, NOT))]
        out += [(f"tau within {tol:.0%} {w}",
                 lz(tau_p=m + d / 2, tau_c=m - d / 2, tau_err_p=0.0, tau_err_c=0.0), v)
                for w, d, v in around(tol * m, (REP, REP, NOT))]
        e = 2 * tol * m / S  # the sigma bound beyond the relative one
        out += [(f"tau within sigma {w}",
                 lz(tau_p=m + d / 2, tau_c=m - d / 2, tau_err_p=e, tau_err_c=0.0), v)
                for w, d, v in around(S * e, (REP, REP, NOT))]
        out += [("weight straddles, taus differ",
                 lz(slow_weight_p=W, tau_p=m * (1 + 3 * tol), tau_err_p=0.0, tau_err_c=0.0),
                 NOT)]
    return out


def criterion_mismatches(cid, t, exact):
    """Cases where the row's verdict is not what its printed criterion says (or not the
    hand-written verdict of the case)."""
    readings = {"tight": {"paper": "p", "control": "c"}}
    found = []
    for name, edits, expected in cases(cid, t):
        tb = tables(["p"], "c")
        for (table, scene, column), value in edits.items():
            tb[table][scene][column] = value
        row = next(r for r in c.build_rows(readings, tb, t) if r["id"] == cid)
        numbers = read_criterion(cid, row["reference"])
        if numbers is None:
            found.append(f"{cid}: criterion not the tested rule: {row['reference']!r}")
            continue
        said = ORACLES[cid](numbers, tb)
        if said != row["verdict"]:
            found.append(f"{cid} {name}: verdict {row['verdict']!r}, criterion "
                         f"{row['reference']!r} says {said!r}")
        if (exact or " at " not in f" {name} ") and expected != row["verdict"]:
            found.append(f"{cid} {name}: verdict {row['verdict']!r}, expected {expected!r}")
    return found


@pytest.mark.parametrize("label, t, exact", THRESHOLD_SETS, ids=[s[0] for s in THRESHOLD_SETS])
@pytest.mark.parametrize("cid", list(TEMPLATES))
def test_every_verdict_is_its_printed_criterion(cid, label, t, exact):
    assert cases(cid, t), cid
    assert criterion_mismatches(cid, t, exact) == []


def test_the_criterion_check_sees_a_margin_the_text_does_not_state(monkeypatch):
    """As the PDF verdict was: a Gaussian margin of 0.1 whatever config says."""
    honest = c.verdict_non_gaussian
    monkeypatch.setattr(c, "verdict_non_gaussian",
                        lambda k, ke_, k_el, k_el_err, s, margin, res: honest(
                            k, ke_, k_el, k_el_err, s, 0.1, res))
    assert criterion_mismatches("pdf", OTHER, False)  # config: gaussian_margin 0
    # ... and a criterion that does not print the margin is not the rule the verdict applies.
    monkeypatch.setattr(c, "verdict_non_gaussian", honest)
    monkeypatch.setattr(c, "criterion_non_gaussian", lambda p, e, s, *_: (
        f"kurtosis at {p} > {s:g} sigma and at {e} within 0 ± ({s:g} sigma + 0) (Gaussian 0, "
        f"exponential 3); failing that, inconclusive if {s:g} sigma at {p} > 0.5, else not "
        f"reproduced"))
    assert criterion_mismatches("pdf", c.DEFAULT_THRESHOLDS, False)


def test_thresholds_are_the_schemas_and_each_is_documented():
    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    claims = schema["properties"]["claims"]["properties"]
    assert {k: v["default"] for k, v in claims.items()} == c.DEFAULT_THRESHOLDS
    assert all(v.get("description") for v in claims.values())
    readme = (ROOT / "config/README.md").read_text().split("## `claims`", 1)[1].split("\n## ")[0]
    for key, value in c.DEFAULT_THRESHOLDS.items():
        assert f"| `{key}` | {value} |" in readme, key
    # A caller's keys override the defaults; an unknown key is refused, not ignored.
    assert c.thresholds_of(dict(sigmas=3.0))["sigmas"] == 3.0
    with pytest.raises(KeyError, match="gausian_margin"):
        c.thresholds_of(dict(gausian_margin=0.1))


def test_the_verdict_functions_have_no_thresholds_of_their_own():
    for name in dir(c):
        if name.startswith("verdict_"):
            parameters = inspect.signature(getattr(c, name)).parameters.values()
            assert all(p.default is inspect.Parameter.empty for p in parameters), name


# ----------------------------------------------------------------------------- the manuscript
def test_manuscript_numbers_are_formatted_with_their_error_and_symbols():
    from edmd.pipeline import manuscript as m

    assert m.fmt_pm(1.0543e-3, 3.6e-5) == "(1.054 \\pm 0.036)\\times 10^{-3}"
    assert m.fmt_pm(-2.61, 0.052) == "-2.610 \\pm 0.052"
    assert m.fmt(10240.0) == "10240" and m.fmt(float("nan")) == "\\text{n/a}"
    assert m.prose("eddy-like field over dn = 20 x 64") == \
        "eddy-like field over $\\delta n = 20\\times 64$"
    assert m.prose("e=0.5 1.5e-05") == "e=0.5 1.5$\\times 10^{-5}$"


def test_manuscript_phrases_follow_the_parameters():
    from edmd.pipeline import manuscript as m

    assert m.phase_note(0.72) == "near the hard-disk hexatic/solid boundary"
    assert m.phase_note(0.49) == "where hard disks are liquid"
    assert m.phase_note(0.80) == "where hard disks are solid"
    same = m.both_readings({"tight": dict(e=0.5, r=1.0, phi=1.1, n_disks=256, seeds=10,
                                          transient=5120, collisions=10240, snapshot_every=256),
                            "literal": dict(e=0.5, r=1.0, phi=1.1, n_disks=256, seeds=10,
                                            transient=5120, collisions=10240,
                                            snapshot_every=256)})
    assert same["e"] == "$e=0.5$" and same["phi"] == "$\\phi=1.1$"
    differ = m.both_readings({"tight": dict(e=0.8, r=1.0, phi=1.3, n_disks=64, seeds=4,
                                            transient=1280, collisions=2560, snapshot_every=64),
                              "literal": dict(e=0.5, r=1.0, phi=1.1, n_disks=64, seeds=4,
                                              transient=1280, collisions=2560,
                                              snapshot_every=64)})
    assert differ["e"] == "$e=0.8$ (tight), $e=0.5$ (literal)" and differ["n_disks"] == "$N=64$"


def test_a_slow_weight_the_fits_do_not_pin_down_is_called_poorly_identified():
    from edmd.pipeline.claims import _identified

    row = dict(slow_weight=0.15, slow_weight_identified=False, slow_weight_identified_runs=4.0,
               seeds=10.0)
    assert _identified(row) == "; poorly identified: 4 of 10 runs"
    assert _identified(dict(row, slow_weight_identified=True)) == ""
    # No slow component at all (weight 0 on its bound) is not a poorly identified one.
    assert _identified(dict(row, slow_weight=0.0)) == ""


def test_the_rate_is_compared_with_the_dilute_limit_per_disk_disk_collision():
    """With count_walls, n_col counts wall hits too: eps per event is converted before it is
    set beside the dilute limit, which is per disk-disk collision."""
    from edmd.pipeline.claims import _rate_text

    row = dict(eps=0.004, eps_err=0.0001, wall_hits_per_collision=0.25)
    assert _rate_text(dict(row, count_walls=False)) == (
        "eps = 0.004 ± 0.0001 per disk-disk collision")
    text = _rate_text(dict(row, count_walls=True))
    assert "0.004 ± 0.0001 per event of n_col" in text
    assert text.endswith("0.005 ± 0.00013 per disk-disk collision")


def test_the_report_story_counts_every_claim_and_escapes_the_measured_text():
    from docutils.core import publish_parts

    from edmd.pipeline.story import story_rst

    info = dict(n_disks=64, phi=1.1, e=0.5, r=1.0, seeds=4, transient=1280, collisions=2560)
    scenes = {"paper_tight": info, "elastic_tight": dict(info, e=1.0),
              "stationary_tight": dict(info, transient=20480)}
    readings = {"tight": {"paper": "paper_tight", "control": "elastic_tight",
                          "stationary": "stationary_tight"}}
    rows = [dict(claim="PDF of v~_x non-Gaussian", reading="tight",
                 scenes="paper_tight, elastic_tight", measured="kurtosis |1.6| *big*",
                 verdict="reproduced"),
            dict(claim="a rate", reading="tight", scenes="paper_tight", measured="eps_1",
                 verdict="not reproduced"),
            dict(claim="a rate [stationary]", reading="tight", scenes="stationary_tight",
                 measured="eps", verdict="inconclusive")]
    text = story_rst(rows, scenes, readings, ["fig5_pdf.png"])
    assert "Of the 2 checks of the paper's claims on its own protocol: 1 reproduced, " \
           "1 not reproduced, 0 inconclusive" in text
    assert "0 reproduced, 0 not reproduced, 1 inconclusive" in text  # beyond the paper
    targets = "\n\n.. _claims.csv: x\n.. _fig5_pdf.png: x\n"
    html = publish_parts(text + targets, writer_name="html",
                         settings_overrides={"report_level": 5})["html_body"]
    assert "system-message" not in html and "v~_x" in html and "|1.6| *big*" in html


def test_an_inconclusive_pdf_claim_says_how_many_seeds_would_decide_it():
    """Kurtosis 0.6 +- 0.4 from 10 seeds: not 2 errors from 0, and 2 errors (0.8) wider than
    the resolution 0.5, so inconclusive; 10 (0.4 / 0.25)^2 = 26 seeds would resolve it."""
    t = tables(["p"], "c")
    t["pdf"]["p"].update(kurtosis_normalised=0.6, kurtosis_normalised_err=0.4)
    (row,) = [r for r in c.build_rows({"tight": {"paper": "p", "control": "c"}}, t,
                                      THRESHOLDS) if r["id"] == "pdf"]
    assert row["verdict"] == INC
    assert row["measured"].startswith(
        "inconclusive: 10 seeds give ± 0.4; 26 needed for 2 errors within 0.5; excess kurtosis")
    t["pdf"]["p"].update(kurtosis_normalised_err=0.1)  # resolved: no such note
    (row,) = [r for r in c.build_rows({"tight": {"paper": "p", "control": "c"}}, t,
                                      THRESHOLDS) if r["id"] == "pdf"]
    assert row["verdict"] == REP and "needed" not in row["measured"]
