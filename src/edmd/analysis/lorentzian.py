"""Single-disk velocity spectra: the paper's claim that they are Lorentzian.

A Lorentzian P(f) = A / (1 + (2 pi f tau)^2) is the spectrum of an exponentially decaying
autocorrelation C(t) = exp(-|t| / tau), so the paper reads it as "individual motion stays
chaotic" and says it cannot tell e = 1 from e = 0.5. Both routes to tau are here: a fit of
the spectrum and an exponential fit of the autocorrelation.

Discrete-time note: a series with C(k) = rho^k (AR(1), rho = exp(-dt / tau)) has
P ~ 1 / (1 + 4 rho sin^2(pi f dt) / (1 - rho)^2): Lorentzian with tau_L = sqrt(rho) dt /
(1 - rho) = tau (1 - dt^2 / (24 tau^2) + ...) at low f, but flattening near Nyquist.
Fit Lorentzians below ~0.1 / dt.

Which series and which number the claims table uses (edmd.pipeline.stages.single_disk_spectrum):
the velocity over the instantaneous rms, v_x / sqrt(E(n)/N)
(`scaled.energy_normalised_velocities`), not v~_x with one eps per run; the tau of
`fit_lorentzian`; and the slow weight of `two_timescale_fit` to decide whether one time scale
describes the motion. Measured (paper protocol, N = 256): the energy normalisation changes
tau_acf by < 2% (1066 -> 1053 collisions, literal box), so the long autocorrelation time is
not the global E~ drift but a slow component of weight ~0.45 (tau ~ 1200) that e = 1 lacks.
The raw v~_x results are reported beside it.
"""

from __future__ import annotations

import numpy as np

from edmd.analysis.spectra import power_spectrum


def _series(v) -> np.ndarray:
    """Time on axis 0, every other axis (disks, components) a separate series: [n, M]."""
    v = np.asarray(v, dtype=float)
    return v.reshape(v.shape[0], -1).T


def velocity_spectrum(v, dt: float = 1.0, segment_length: int | None = None, window="hann"):
    """Averaged power spectrum of velocity series v [M] or [M, ...] (time on axis 0).

    Every column (disk, component) is one series; with `segment_length` each is further cut
    into non-overlapping segments of that length, and all spectra are averaged
    (`spectra.power_spectrum`, density normalisation). Returns (f, P, P_sem).
    """
    x = _series(v)
    if segment_length is not None:
        n_per = x.shape[1] // segment_length
        if n_per < 1:
            raise ValueError(f"series of {x.shape[1]} points is shorter than {segment_length}")
        x = x[:, : n_per * segment_length].reshape(-1, segment_length)
    return power_spectrum(x, dt=dt, window=window)


def lorentzian(f, A: float, tau: float):
    """P(f) = A / (1 + (2 pi f tau)^2)."""
    return A / (1.0 + (2.0 * np.pi * np.asarray(f, dtype=float) * tau) ** 2)


def fit_lorentzian(f, P, P_err=None, fmin=None, fmax=None) -> dict:
    """Fit P(f) = A / (1 + (2 pi f tau)^2) by least squares on log P (f > 0 only).

    Log space because a periodogram's relative error is the same at every frequency, so
    equal weights in log P are the right ones (given `P_err`, weights 1/(P_err/P)^2 and an
    absolute error scale are used instead). The fit is scipy.optimize.curve_fit
    (Levenberg-Marquardt, analytic Jacobian, no bounds) in the parameters log A and log tau.
    Errors: sqrt of the diagonal of curve_fit's pcov (pinv(J^T J) scaled by the residual
    variance |r|^2 / (n - 2), or unscaled given `P_err`), propagated to A and tau; a taper
    correlates neighbouring frequencies, so treat it as somewhat low.
    A is the geometric-mean amplitude: low by ~1/(2K) for a mean of K periodograms;
    tau is unaffected. Returns dict: tau, tau_err, A, A_err, n_points, rms_log_residual.
    """
    from scipy.optimize import curve_fit

    from edmd.analysis.spectra import fit_range

    f, P, keep = fit_range(f, P, fmin, fmax)
    fk, lp = f[keep], np.log(P[keep])
    if fk.size < 3:
        raise ValueError("need at least 3 positive frequencies to fit a Lorentzian")
    sigma = None if P_err is None else np.asarray(P_err, dtype=float)[keep] / P[keep]

    def model(x, log_A, log_tau):
        return log_A - np.log1p((2.0 * np.pi * x * np.exp(log_tau)) ** 2)

    def jacobian(x, log_A, log_tau):
        x2 = (2.0 * np.pi * x * np.exp(log_tau)) ** 2
        return np.stack([np.ones_like(x), -2.0 * x2 / (1.0 + x2)], axis=1)

    # Start: plateau from the lowest frequencies, corner where P falls to half of it.
    A0 = np.exp(np.mean(lp[: max(3, fk.size // 50)]))
    below = np.nonzero(lp < np.log(A0 / 2.0))[0]
    f_half = fk[below[0]] if below.size else fk[-1]
    p0 = (np.log(A0), np.log(1.0 / (2.0 * np.pi * f_half)))
    popt, pcov = curve_fit(model, fk, lp, p0=p0, sigma=sigma, absolute_sigma=P_err is not None,
                           jac=jacobian, xtol=1e-12, ftol=1e-14)
    A, tau = np.exp(popt)
    err = np.sqrt(np.diag(pcov))
    resid = lp - model(fk, *popt)
    return {
        "tau": float(tau),
        "tau_err": float(tau * err[1]),
        "A": float(A),
        "A_err": float(A * err[0]),
        "n_points": int(fk.size),
        "rms_log_residual": float(np.sqrt(np.mean(resid**2))),
    }


def autocorrelation(v, max_lag: int | None = None):
    """Normalised autocorrelation C(k) = <d_j d_(j+k)> / <d_j^2>, d = v - mean, per series.

    v [M] or [M, ...] (time on axis 0). Estimated by FFT with the unbiased 1/(M - k) norm.
    Returns (lags, C) with C of shape [n_series, max_lag + 1] (default max_lag = M // 4).
    """
    x = _series(v)
    x = x - x.mean(axis=1, keepdims=True)
    n = x.shape[1]
    max_lag = n // 4 if max_lag is None else int(max_lag)
    size = 1 << int(np.ceil(np.log2(2 * n)))  # zero-pad: linear, not circular, correlation
    spec = np.fft.rfft(x, n=size, axis=1)
    acov = np.fft.irfft(np.abs(spec) ** 2, n=size, axis=1)[:, : max_lag + 1]
    acov /= n - np.arange(max_lag + 1)
    return np.arange(max_lag + 1), acov / acov[:, :1]


def _exp_decay_fit(lags, c):
    slope, intercept = np.polyfit(lags, np.log(c), 1)
    return -1.0 / slope, np.exp(intercept)


_C_MIN = 0.1  # autocorrelation_time's default c_min


def autocorrelation_time(
    v, dt: float = 1.0, c_min: float = _C_MIN, max_lag: int | None = None
) -> dict:
    """tau from C(k) = amplitude * exp(-k dt / tau), a line fit of log C over C > c_min.

    The fit uses lags from 0 up to (not including) the first lag where the series-averaged C
    falls below `c_min` (below it, noise dominates log C). Error: with several series
    (columns of v), the standard error of the per-series tau fitted on the same lags; with
    one series, the line fit's covariance error (an underestimate: C(k) values are
    correlated). Returns dict: tau, tau_err, amplitude, n_lags, lags, acf (series mean).
    """
    lags, c = autocorrelation(v, max_lag=max_lag)
    return _autocorrelation_time(lags, c, dt, c_min)


def _autocorrelation_time(lags, c, dt: float = 1.0, c_min: float = _C_MIN) -> dict:
    """`autocorrelation_time` from the `autocorrelation` (lags, C) of the series."""
    mean_c = c.mean(axis=0)
    low = np.nonzero(mean_c < c_min)[0]
    k_end = int(low[0]) if low.size else lags.size
    if k_end < 4:
        raise ValueError(f"C falls below c_min={c_min} within {k_end} lags: sample more often")
    fit_lags = lags[:k_end].astype(float)
    tau, amplitude = _exp_decay_fit(fit_lags, mean_c[:k_end])
    if c.shape[0] > 1:
        rows = c[:, :k_end]
        taus = [_exp_decay_fit(fit_lags, row)[0] for row in rows if np.all(row > 0)]
        tau_err = np.std(taus, ddof=1) / np.sqrt(len(taus)) if len(taus) > 1 else np.nan
    else:
        (slope, _), cov = np.polyfit(fit_lags, np.log(mean_c[:k_end]), 1, cov=True)
        tau_err = np.sqrt(cov[0, 0]) / slope**2
    return {
        "tau": float(tau * dt),
        "tau_err": float(tau_err * dt),
        "amplitude": float(amplitude),
        "n_lags": k_end,
        "lags": lags * dt,
        "acf": mean_c,
    }


_ON_BOUND = 1e-6  # on a bound: w this close to 0 or 1, tau_slow / (2 tau_fast) - 1 or
# last lag / tau_slow this small (`two_timescale_fit`)


def _covariance(jac, cost2: float) -> np.ndarray:
    """The parameters' covariance as scipy.optimize.curve_fit computes it from the Jacobian
    at the minimum: pinv(J^T J) (singular values below round-off dropped), scaled by the
    residual variance cost2 / (n - p) (cost2 = |r|^2). inf wherever J is rank-deficient (a
    parameter the residual does not feel is not identified) or n <= p."""
    _, s, vt = np.linalg.svd(jac, full_matrices=False)
    n, m = jac.shape
    if n <= m or not np.all(np.isfinite(s)) or s[-1] <= np.finfo(float).eps * max(n, m) * s[0]:
        return np.full((m, m), np.inf)
    return (vt.T / s**2) @ vt * (cost2 / (n - m))


def two_timescale_fit(lags, acf, max_lag: float | None = None) -> dict:
    """Fit C(t) = (1 - w) exp(-t / tau_fast) + w exp(-t / tau_slow), tau_slow >= 2 tau_fast.

    The two times are kept a factor >= 2 apart so that w is identifiable: for a single
    exponential the fit puts w ~ 0 instead of splitting one decay between two equal times.

    A single-disk velocity that is Lorentzian has w = 0 (or tau_slow = tau_fast). A slow
    component of weight w (e.g. a disk carried by a long-lived collective flow) makes the
    spectrum a sum of two Lorentzians; `autocorrelation_time` then returns a time between the
    two. `lags` in time units, `acf` the series-averaged C (C(0) = 1); fit up to `max_lag`
    (default: all lags).

    scipy.optimize.least_squares (trust-region reflective, analytic Jacobian) in the
    parameters log tau_fast, log(tau_slow / tau_fast - 2) and w, with the box 0 <= w <= 1,
    from tau_fast = half the 1/e time, tau_slow = 10 tau_fast, w = 0.3. The fit is local: a
    measured autocorrelation close to one exponential has several nearby minima of similar
    cost, and which one is found depends on the start (so w of such a series is uncertain
    beyond its error bar). One exponential has two equal forms, w = 0 with tau_fast its time
    and w = 1 with tau_slow its time; the second is reported as the first, and with w = 0
    tau_slow as 2 tau_fast, the least it may be.

    Errors (`*_err`): from the covariance of the parameters as curve_fit computes it
    (`_covariance`: pinv(J^T J) times |r|^2 / (n - p); C(t) values are correlated, so they
    are low), propagated to the times; inf when the Jacobian is rank-deficient.
    `on_bound`: the fit sits on a bound or at a limit of its parameters: w within 1e-6 of 0
    or 1, tau_slow within a factor 1 + 1e-6 of 2 tau_fast, or tau_slow above 1e6 times the
    last lag (the slow part a constant). There the errors are those of the free parameters
    with the others held: w = 0 or 1, the one exponential refitted alone (tau_fast_err
    only); tau_slow at 2 tau_fast or at infinity, the errors of tau_fast and w (and of
    tau_slow = 2 tau_fast at the first). Weights below 1e-6 are reported as 0.

    `slow_weight_identified` is True if and only if the fit succeeded, is not `on_bound`,
    slow_weight_err < slow_weight (relative error below 1) and
    tau_slow - tau_slow_err > tau_fast + tau_fast_err (the two times resolved within their
    errors). Returns dict: tau_fast, tau_slow, slow_weight, rms_residual, tau_fast_err,
    tau_slow_err, slow_weight_err, on_bound, slow_weight_identified (NaNs, False, False if
    the fit fails).
    """
    from scipy.optimize import least_squares

    t = np.asarray(lags, dtype=float)
    c = np.asarray(acf, dtype=float)
    if max_lag is not None:
        c, t = c[t <= max_lag], t[t <= max_lag]
    nan = float("nan")
    failed = {"tau_fast": nan, "tau_slow": nan, "slow_weight": nan, "rms_residual": nan,
              "tau_fast_err": nan, "tau_slow_err": nan, "slow_weight_err": nan,
              "on_bound": False, "slow_weight_identified": False}
    if t.size < 4 or not np.all(np.isfinite(c)):
        return failed

    def model(p):
        t1 = np.exp(p[0])
        return ((1.0 - p[2]) * np.exp(-t / t1)
                + p[2] * np.exp(-t / (t1 * (2.0 + np.exp(p[1])))))

    def jacobian(p):
        t1, stretch, w = np.exp(p[0]), np.exp(p[1]), p[2]
        t2 = t1 * (2.0 + stretch)
        e1, e2 = np.exp(-t / t1), np.exp(-t / t2)
        fast, slow = e1 * t / t1, e2 * t / t2  # d e / d log t of each exponential
        return np.stack([(1.0 - w) * fast + w * slow, w * slow * stretch / (2.0 + stretch),
                         e2 - e1], axis=1)

    below = np.nonzero(c < np.exp(-1.0))[0]
    t_e = t[below[0]] if below.size else t[-1]
    p0 = (np.log(0.5 * t_e + 1e-12), np.log(8.0), 0.3)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        try:
            fit = least_squares(lambda p: model(p) - c, p0, jac=jacobian,
                                bounds=([-np.inf, -np.inf, 0.0], [np.inf, np.inf, 1.0]),
                                method="trf", x_scale="jac", xtol=1e-14, ftol=1e-14,
                                gtol=1e-14, max_nfev=2000)
        except (RuntimeError, ValueError, np.linalg.LinAlgError):
            return failed
        if fit.status <= 0 or not np.all(np.isfinite(fit.x)):
            return failed
        cost2 = 2.0 * float(fit.cost)  # least_squares' cost is |r|^2 / 2
        t1 = float(np.exp(fit.x[0]))
        stretch = float(np.exp(fit.x[1]))
        t2 = float(t1 * (2.0 + stretch))
        weight = float(fit.x[2])
        if not (np.isfinite(t1) and np.isfinite(t2) and np.isfinite(cost2)):
            return failed
        J = jacobian(fit.x)
        g = stretch / (2.0 + stretch)  # d log tau_slow / d log(stretch)
        at_zero, at_one = weight <= _ON_BOUND, weight >= 1.0 - _ON_BOUND
        at_limit = stretch <= 2.0 * _ON_BOUND  # tau_slow = 2 tau_fast (1 + stretch / 2)
        at_infinity = t[-1] <= _ON_BOUND * t2  # the slow part a constant over the lags
        on_bound = bool(at_zero or at_one or at_limit or at_infinity)
        if at_zero or at_one:  # one exponential: refitted alone, w and tau_slow held
            try:
                one = least_squares(lambda q: np.exp(-t / np.exp(q[0])) - c,
                                    [np.log(t1 if at_zero else t2)], method="lm",
                                    xtol=1e-15, ftol=1e-15, gtol=1e-15,
                                    jac=lambda q: (np.exp(-t / np.exp(q[0])) * t
                                                   / np.exp(q[0]))[:, None])
            except (RuntimeError, ValueError, np.linalg.LinAlgError):
                return failed
            tau, cost2 = float(np.exp(one.x[0])), 2.0 * float(one.cost)
            var = _covariance(one.jac, cost2)[0, 0]
            t1, t2, weight = tau, 2.0 * tau, 0.0  # reported as w = 0, tau_slow the least
            err_t1, err_t2, err_w = tau * np.sqrt(var), nan, nan
        elif at_limit or at_infinity:  # tau_slow / tau_fast held: errors of tau_fast, w
            cov = _covariance(J[:, [0, 2]], cost2)
            err_t1 = t1 * np.sqrt(cov[0, 0])
            err_t2 = t2 * np.sqrt(cov[0, 0]) if at_limit else nan
            err_w = np.sqrt(cov[1, 1])
        else:
            cov = _covariance(J, cost2)
            err_t1 = t1 * np.sqrt(cov[0, 0])
            err_t2 = t2 * np.sqrt(max(cov[0, 0] + 2.0 * g * cov[0, 1] + g * g * cov[1, 1], 0.0))
            err_w = np.sqrt(cov[2, 2])
    identified = bool(not on_bound and err_w < weight and t2 - err_t2 > t1 + err_t1)
    return {
        "tau_fast": t1,
        "tau_slow": t2,
        "slow_weight": weight,
        "rms_residual": float(np.sqrt(cost2 / t.size)),
        "tau_fast_err": float(err_t1),
        "tau_slow_err": float(err_t2),
        "slow_weight_err": float(err_w),
        "on_bound": on_bound,
        "slow_weight_identified": identified,
    }


def _two_timescale_per_run(lags, c, runs, dts, segment: int) -> list:
    """`two_timescale_fit` of each run's series-averaged autocorrelation, up to 4 segments.

    (lags, c): `autocorrelation` of all runs' series side by side, run after run. The FFTs
    are per series and all runs have the same length, so a run's block of rows (first
    4 segments of lags) is what autocorrelation(run) would return, in the same memory
    layout (a series' lags strided, one series next to the other), so its mean over the
    series adds in the same order too: one transform of all series does for every run.
    """
    fits, start = [], 0
    for u, dt in zip(runs, dts):
        n_lags = min(len(u) // 4, int(4 * segment)) + 1
        c_run = c[start : start + u.shape[1], :n_lags]
        start += u.shape[1]
        fits.append(two_timescale_fit(lags[:n_lags] * dt, c_run.mean(axis=0)))
    return fits


def single_disk_protocol(traces, eps, energy, transient: int, segment: int) -> dict:
    """Fig. S1 for the runs of one scene: single-disk spectra and their Lorentzian fits.

    traces: one dict per run with "n_col" [M], "velocities" [M, D, 2] and
    "log_velocity_unit" [M] of its traced disks and "n_disks"; eps: each run's rate; energy:
    dict(n_col [n], log_E [runs, n]), the runs' log E series. Two normalisations of v_x after
    the transient, each disk of each run one series: "raw", v~_x over each series' rms, and
    the claim's u_x = v_x / sqrt(E(n) / N) (free of eps and of the global energy). For each:
    the averaged periodogram of `segment` samples, its Lorentzian fit over the fit band
    (analysis.spectra.fit_band) and the exponential fit of the autocorrelation; and, per run,
    a two-exponential fit of u_x's autocorrelation, the weight of its slow part telling how far
    the motion is from one Lorentzian. Returns the arrays of the scene's lorentzian.npz
    (keys with suffix "" for u_x and "_raw") and the numbers of its table row: among them
    tau_fast, tau_slow, slow_weight (mean over runs) with `*_err` (standard error over runs,
    NaN for one run), and next to them `slow_weight_identified` (bool, the
    rule of `slow_weight_identified`: every fit finite, more than half of the runs' own fits
    identifying it, slow_weight_err < slow_weight, tau_slow - tau_slow_err > tau_fast +
    tau_fast_err) and `slow_weight_identified_runs` (how many runs' own fits identify it).
    """
    from edmd.analysis.errors import mean_and_error
    from edmd.analysis.scaled import energy_normalised_velocities, scaled_velocities
    from edmd.analysis.spectra import fit_band

    raw, normalised, run_dts = [], [], []
    for k, (run, e) in enumerate(zip(traces, eps)):
        n_col, velocities, log_unit = run["n_col"], run["velocities"], run["log_velocity_unit"]
        keep = n_col >= transient
        v_x = velocities[keep][..., 0]  # the rescalings act per element: v_y is not needed
        v = scaled_velocities(v_x, log_unit[keep], n_col[keep], e)
        raw.append(v / np.sqrt(np.mean(v**2, axis=0, keepdims=True)))
        # log E at the trace times (exact for stride 1; E is constant when e = r = 1).
        log_E = np.interp(n_col[keep], energy["n_col"], energy["log_E"][k])
        u = energy_normalised_velocities(v_x, log_unit[keep], log_E, run["n_disks"])
        normalised.append(u)
        dt = float(n_col[1] - n_col[0])
        run_dts.append(dt)
    arrays, row = {}, dict(runs=len(raw), series=sum(x.shape[1] for x in raw), dt=dt)
    for name, series in (("", normalised), ("_raw", raw)):
        v = np.concatenate(series, axis=1)  # every disk of every run is one series
        f, P, P_err = velocity_spectrum(v, dt=dt, segment_length=segment)
        fit = fit_lorentzian(f, P, fmax=fit_band(f, dt)[1])
        lags, c = autocorrelation(v)
        acf = _autocorrelation_time(lags, c, dt=dt)
        if name == "":  # u_x: each run's two-exponential fit, from the same transform
            two_per_run = _two_timescale_per_run(lags, c, series, run_dts, segment)
        arrays.update({f"f{name}": f, f"power{name}": P, f"power_err{name}": P_err,
                       f"tau{name}": fit["tau"], f"tau_err{name}": fit["tau_err"],
                       f"A{name}": fit["A"], f"tau_acf{name}": acf["tau"],
                       f"tau_acf_err{name}": acf["tau_err"], f"lags{name}": acf["lags"],
                       f"acf{name}": acf["acf"]})
        row.update({f"tau{name}": fit["tau"], f"tau_err{name}": fit["tau_err"],
                    f"rms_log_residual{name}": fit["rms_log_residual"],
                    f"tau_acf{name}": acf["tau"], f"tau_acf_err{name}": acf["tau_err"]})
    row["fit_fmax"] = fit_band(f, dt)[1]
    for key in ("tau_fast", "tau_slow", "slow_weight"):
        row[key], row[f"{key}_err"] = mean_and_error([r[key] for r in two_per_run])
    row["slow_weight_identified"] = slow_weight_identified(row, two_per_run)
    row["slow_weight_identified_runs"] = sum(r["slow_weight_identified"] for r in two_per_run)
    return dict(arrays=arrays, **row)


def slow_weight_identified(row: dict, fits: list) -> bool:
    """Whether the scene's slow weight (the mean over runs of `two_timescale_fit`) is
    identified: True if and only if
      1. every run's fit succeeded (finite tau_fast, tau_slow, slow_weight),
      2. more than half of the runs' own fits identify it (their `slow_weight_identified`:
         off every bound, relative error below 1, the two times resolved),
      3. slow_weight_err < slow_weight (relative error of the mean below 1), and
      4. tau_slow - tau_slow_err > tau_fast + tau_fast_err (the two mean times resolved),
    with the means and errors of `row` (errors: standard errors over the runs; for one run,
    whose standard error is NaN, that fit's own covariance errors)."""
    if not fits:
        return False
    finite = all(np.isfinite([r["tau_fast"], r["tau_slow"], r["slow_weight"]]).all()
                 for r in fits)
    identified = sum(bool(r["slow_weight_identified"]) for r in fits)
    e = fits[0] if len(fits) == 1 else row  # where the errors come from
    w, w_err = row["slow_weight"], e["slow_weight_err"]
    resolved = row["tau_slow"] - e["tau_slow_err"] > row["tau_fast"] + e["tau_fast_err"]
    return bool(finite and 2 * identified > len(fits) and w_err < w and resolved)
