"""Verdict rules of edmd.pipeline.claims: reproduced / not reproduced / inconclusive on known numbers."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

try:
    import edmd  # noqa: F401
except ImportError:  # running from a checkout without an installed package
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from edmd.pipeline import claims as c
from edmd.pipeline.claims import INCONCLUSIVE as INC
from edmd.pipeline.claims import NOT_REPRODUCED as NOT
from edmd.pipeline.claims import REPRODUCED as REP

NAN = float("nan")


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
    assert c.verdict_non_gaussian(1.5, 0.3, 0.01, 0.02, 2) == REP
    assert c.verdict_non_gaussian(0.02, 0.02, 0.0, 0.02, 2) == NOT
    assert c.verdict_non_gaussian(0.3, 0.4, 0.0, 0.02, 2) == INC


def test_eddy_verdict():
    assert c.verdict_eddies(200.0, 10.0, 13.0, 5.0, 1.6, 2) == REP
    assert c.verdict_eddies(1.7, 0.2, 1.6, 0.1, 1.6, 2) == NOT  # at the null: no eddies
    assert c.verdict_eddies(90.0, 38.0, 49.0, 13.0, 1.7, 2) == INC  # eddies, elastic too
    assert c.verdict_eddies(NAN, 1.0, 1.0, 1.0, 1.6, 2) == INC


def test_lorentzian_verdict():
    ok = dict(residual_a=0.05, residual_b=0.05, tolerance=0.2, sigmas=2)
    single = (0.01, 0.01, 0.0, 0.01)
    assert c.verdict_lorentzian(100, 3, 105, 3, weight_a=single[0], weight_err_a=single[1],
                                weight_b=single[2], weight_err_b=single[3], **ok) == REP
    assert c.verdict_lorentzian(100, 3, 200, 3, 0.05, 0.05, *single, 0.2, 2) == NOT  # taus
    assert c.verdict_lorentzian(100, 3, 100, 3, 0.9, 0.1, *single, 0.2, 2) == NOT  # bad fit
    # The literal box: a slow component of weight 0.45 +- 0.05 at e = 0.5 -> two time scales.
    assert c.verdict_lorentzian(124, 3, 104, 2, 0.05, 0.05, 0.45, 0.05, 0.04, 0.02, 0.2, 2) \
        == NOT
    # Weight 0.15 +- 0.06 straddles 0.1: cannot tell.
    assert c.verdict_lorentzian(106, 2, 117, 5, 0.05, 0.05, 0.15, 0.06, 0.0, 0.0, 0.2, 2) == INC
    assert c.verdict_lorentzian(NAN, 3, 100, 3, 0.05, 0.05, *single, 0.2, 2) == INC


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
                   kurtosis_pooled_err=0.4) for k in scenes}
    pdf[control] = dict(kurtosis_normalised=0.0, kurtosis_normalised_err=0.02,
                        kurtosis_pooled=0.0, kurtosis_pooled_err=0.02)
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
