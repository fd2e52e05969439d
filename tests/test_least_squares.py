"""The analyses' own least squares (edmd.analysis.least_squares) against closed forms and
against scipy.optimize, which it replaces in the fitting jobs."""

import subprocess
import sys

import numpy as np
import pytest

from edmd.analysis import lorentzian
from edmd.analysis.least_squares import FitError, covariance, levenberg_marquardt


def exponential(t):
    def residual(p, y):
        return p[0] * np.exp(-t / p[1]) - y

    def jacobian(p):
        e = np.exp(-t / p[1])
        return np.stack([e, p[0] * e * t / p[1] ** 2], axis=1)

    return residual, jacobian


def test_exact_data_give_the_exact_parameters():
    t = np.linspace(0.0, 10.0, 200)
    residual, jacobian = exponential(t)
    y = 2.5 * np.exp(-t / 1.7)
    fit = levenberg_marquardt(lambda p: residual(p, y), jacobian, (1.0, 5.0))
    assert np.allclose(fit.p, (2.5, 1.7), rtol=1e-10)
    assert fit.cost < 1e-20


def test_noisy_fit_and_its_covariance_equal_scipys_curve_fit():
    from scipy.optimize import curve_fit

    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 10.0, 300)
    residual, jacobian = exponential(t)
    y = 2.5 * np.exp(-t / 1.7) + rng.normal(0.0, 0.05, t.size)
    fit = levenberg_marquardt(lambda p: residual(p, y), jacobian, (1.0, 5.0))
    popt, pcov = curve_fit(lambda x, a, tau: a * np.exp(-x / tau), t, y, p0=(1.0, 5.0))
    # curve_fit stops at a relative tolerance of 1.5e-8; the minimum is the same.
    assert np.allclose(fit.p, popt, rtol=1e-6)
    assert np.allclose(covariance(fit), pcov, rtol=1e-4)
    # The covariance is right: the spread of refits of fresh noise matches it.
    taus = [levenberg_marquardt(
        lambda p, y=2.5 * np.exp(-t / 1.7) + rng.normal(0.0, 0.05, t.size): residual(p, y),
        jacobian, (1.0, 5.0)).p[1] for _ in range(200)]
    assert np.std(taus) == pytest.approx(np.sqrt(pcov[1, 1]), rel=0.15)


def test_a_bound_holds_and_the_others_take_their_constrained_optimum():
    # y = a x + b with a <= 1 while the data's slope is 2: the constrained minimum is
    # a = 1, b = mean(y - x), in closed form.
    rng = np.random.default_rng(5)
    x = np.linspace(0.0, 1.0, 50)
    y = 2.0 * x + 0.3 + rng.normal(0.0, 0.01, x.size)
    design = np.stack([x, np.ones_like(x)], axis=1)
    fit = levenberg_marquardt(lambda p: design @ p - y, lambda p: design, (0.0, 0.0),
                              lower=(-np.inf, -np.inf), upper=(1.0, np.inf))
    assert fit.p[0] == 1.0
    assert fit.p[1] == pytest.approx(np.mean(y - x), rel=1e-9)


def test_a_start_where_the_residual_is_not_finite_is_refused():
    with pytest.raises(FitError):
        levenberg_marquardt(lambda p: np.array([np.inf]), lambda p: np.ones((1, 1)),
                            (-1.0,))


def test_one_exponential_has_a_single_reported_form():
    # Both w = 0 and w = 1 describe one exponential: it is reported with w = 0.
    t = np.arange(0, 2000, 8.0)
    for tau in (30.0, 100.0, 400.0):
        fit = lorentzian.two_timescale_fit(t, np.exp(-t / tau))
        assert fit["slow_weight"] == 0.0 or fit["slow_weight"] < 1e-6
        assert fit["tau_fast"] == pytest.approx(tau, rel=1e-4)
        assert fit["tau_slow"] >= 2.0 * fit["tau_fast"] * (1 - 1e-9)


def test_fitting_jobs_do_not_import_scipy_optimize():
    code = (
        "import sys, numpy as np\n"
        "from edmd.analysis import lorentzian as L\n"
        "f = np.linspace(0, 0.5, 200); L.fit_lorentzian(f, L.lorentzian(f, 2.0, 9.0))\n"
        "t = np.arange(0, 800, 4.0)\n"
        "L.two_timescale_fit(t, 0.7 * np.exp(-t / 20) + 0.3 * np.exp(-t / 200))\n"
        "assert 'scipy.optimize' not in sys.modules, 'scipy.optimize was imported'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
