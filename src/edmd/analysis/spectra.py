"""Power spectra and their log-log slopes (paper Fig. 4: E~ has a spectrum close to 1/f^2).

Protocol (paper): sample E~ every 10 collisions, 1024 points per sample, average the
spectra of 10 samples. docs/model.md asks for averaged windowed periodograms, slopes fitted on
log-binned spectra with error bars, and a comparison with a null model: a random walk made
of the same per-collision log-losses in shuffled order, which also gives 1/f^2.
"""

from __future__ import annotations

import numpy as np


def _window(window, length: int) -> np.ndarray:
    """Taper of `length` points: "hann" (periodic), None/"boxcar", an array, or a scipy name."""
    if window is None or (isinstance(window, str) and window in ("boxcar", "rectangular", "none")):
        return np.ones(length)
    if isinstance(window, str) and window == "hann":
        # Periodic Hann (as scipy.signal.get_window): exact DFT-bin leakage of 3 bins.
        return 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(length) / length)
    if isinstance(window, str) or isinstance(window, tuple):
        from scipy.signal import get_window  # lazy: scipy.signal is slow to import

        return get_window(window, length)
    w = np.asarray(window, dtype=float)
    if w.shape != (length,):
        raise ValueError(f"window array has shape {w.shape}, need ({length},)")
    return w


def power_spectrum(segments, dt: float = 1.0, window="hann"):
    """Averaged one-sided power spectral density of equal-length segments [n_segments, L].

    Each segment x_j (j = 0..L-1) has its mean removed and is tapered by w_j; then
        P(f_k) = c_k * dt * |sum_j w_j x_j exp(-2 pi i j k / L)|^2 / sum_j w_j^2,
    f_k = k / (L dt), k = 0..L//2, c_k = 2 except c = 1 at f = 0 and (L even) at Nyquist.
    This is the density normalisation (scipy.signal.periodogram, scaling="density"):
    sum_k P(f_k) df = variance of x for white noise, whatever the window.

    Returns (f, P_mean, P_sem): P averaged over segments and its standard error
    std(ddof=1)/sqrt(n_segments) (NaN for a single segment).
    """
    x = np.atleast_2d(np.asarray(segments, dtype=float))
    n_seg, length = x.shape
    if length < 2:
        raise ValueError("segments must have at least 2 points")
    w = _window(window, length)
    x = (x - x.mean(axis=1, keepdims=True)) * w
    spectrum = np.abs(np.fft.rfft(x, axis=1)) ** 2 * (dt / np.sum(w**2))
    spectrum[:, 1:] *= 2.0  # one-sided: fold negative frequencies onto positive ones
    if length % 2 == 0:
        spectrum[:, -1] /= 2.0  # the Nyquist bin has no negative-frequency partner
    f = np.fft.rfftfreq(length, d=dt)
    mean = spectrum.mean(axis=0)
    sem = spectrum.std(axis=0, ddof=1) / np.sqrt(n_seg) if n_seg > 1 else np.full_like(mean, np.nan)
    return f, mean, sem


def fit_range(f, P, fmin=None, fmax=None):
    """(f, P, mask) with mask selecting f > 0, P > 0 and fmin <= f <= fmax (None: open)."""
    f = np.asarray(f, dtype=float)
    P = np.asarray(P, dtype=float)
    keep = (f > 0) & (P > 0)
    if fmin is not None:
        keep &= f >= fmin
    if fmax is not None:
        keep &= f <= fmax
    return f, P, keep


def log_binned_spectrum(f, P, fmin=None, fmax=None, n_bins: int = 12, P_err=None):
    """Average log10 P in bins equally spaced in log10 f over [fmin, fmax] (f > 0 only).

    Bin value: mean of log10 P over the frequencies in the bin (geometric mean; for an
    averaged periodogram its bias is the same in every bin, so slopes are unaffected), at the
    bin's mean log10 f. Bin error: from `P_err` when given, sigma_log = P_err / (P ln 10)
    per frequency, combined as sqrt(sum sigma^2) / m; otherwise the per-frequency scatter of
    log10 P about the bin means, pooled over all bins, divided by sqrt(m).
    Empty bins are dropped. Returns (log10_f, log10_P, log10_P_err, counts).
    """
    f, P, keep = fit_range(f, P, fmin, fmax)
    if keep.sum() < 3:
        raise ValueError("fewer than 3 positive frequencies in the fit range")
    lf, lp = np.log10(f[keep]), np.log10(P[keep])
    edges = np.linspace(lf.min(), lf.max(), n_bins + 1)
    idx = np.clip(np.searchsorted(edges, lf, side="right") - 1, 0, n_bins - 1)
    counts = np.bincount(idx, minlength=n_bins)
    used = counts > 0
    m = counts[used]
    x = (np.bincount(idx, lf, n_bins)[used]) / m
    y = (np.bincount(idx, lp, n_bins)[used]) / m
    if P_err is not None:
        s = np.asarray(P_err, dtype=float)[keep] / (P[keep] * np.log(10.0))
        err = np.sqrt(np.bincount(idx, s**2, n_bins)[used]) / m
    else:
        resid = lp - (np.bincount(idx, lp, n_bins) / np.maximum(counts, 1))[idx]
        dof = lp.size - used.sum()
        if dof < 1:
            raise ValueError("every bin holds one point: pass P_err or use fewer bins")
        sigma_point = np.sqrt(np.sum(resid**2) / dof)
        err = sigma_point / np.sqrt(m)
    return x, y, err, m


def loglog_slope(f, P, fmin=None, fmax=None, n_bins: int = 12, P_err=None):
    """Slope alpha of log10 P = c + alpha log10 f (P ~ f^alpha; paper: alpha close to -2).

    Weighted least squares on the log-binned spectrum (`log_binned_spectrum`), weights
    1/err^2. Error: the fit's standard error sqrt[(A^T W A)^-1]_slope, multiplied by
    sqrt(chi^2/dof) when that exceeds 1, so curvature (a spectrum that is not a single
    power law over the range) widens the error instead of hiding behind small bin errors.

    Discrete-time caveat: a random walk on a lattice of spacing dt has P ~ 1/sin^2(pi f dt),
    which flattens near Nyquist; fit below ~0.1/dt to measure the continuum slope.
    Returns (slope, slope_error).
    """
    x, y, err, _ = log_binned_spectrum(f, P, fmin=fmin, fmax=fmax, n_bins=n_bins, P_err=P_err)
    if x.size < 3:
        raise ValueError("need at least 3 non-empty bins for a slope with an error")
    wgt = 1.0 / err**2
    A = np.column_stack([np.ones_like(x), x])
    cov = np.linalg.inv(A.T @ (A * wgt[:, None]))
    c, slope = cov @ (A.T @ (wgt * y))
    chi2 = float(np.sum(wgt * (y - c - slope * x) ** 2))
    scale = max(1.0, chi2 / (x.size - 2))
    return float(slope), float(np.sqrt(cov[1, 1] * scale))


def shuffled_increment_null(log_E, rng):
    """Surrogate log E: the same per-collision increments diff(log_E), in random order, summed.

    It keeps the start, the end (hence eps) and the distribution of single-collision losses,
    and destroys their time order; its scaled energy is a random walk bridge, so a 1/f^2
    spectrum of E~ is only physics if it differs from this null (docs/model.md).
    """
    log_E = np.asarray(log_E, dtype=float)
    steps = rng.permutation(np.diff(log_E))
    return log_E[0] + np.concatenate(([0.0], np.cumsum(steps)))


def sample_series(series, every: int, length: int, n_segments: int, start: int = 0):
    """Cut `n_segments` consecutive segments of `length` points, sampled every `every` entries.

    The paper's Fig. 4: every=10 collisions, length=1024 points (40 x 256 collisions),
    10 samples. Returns an array [n_segments, length] for `power_spectrum`.
    """
    s = np.asarray(series)[start::every]
    need = length * n_segments
    if s.size < need:
        raise ValueError(
            f"series gives {s.size} points at every={every} from start={start}, need {need}"
        )
    return s[:need].reshape(n_segments, length)


def windowed_shuffled_increment_null(log_E, window: int, rng):
    """Drift-aware surrogate log E: the increments shuffled only within windows of `window`.

    Each window keeps its own total loss, hence its own eps (the slow drift of the
    dissipation rate that `dissipation.windowed_dissipation_rates` measures), while the
    order inside it is destroyed. If eps drifts, E~ made with one eps per run is bent
    (U-shaped) and its spectrum steeper than 1/f^2 at frequencies below ~1 / window; this
    null carries the same bend, so a slope that differs from it is more than drift plus a
    random walk. A trailing partial window is shuffled on its own. window >= len(log_E) - 1
    is `shuffled_increment_null`.
    """
    log_E = np.asarray(log_E, dtype=float)
    steps = _shuffle_within(np.diff(log_E), window, rng)
    return log_E[0] + np.concatenate(([0.0], np.cumsum(steps)))


def _shuffle_within(steps, window: int, rng):
    """`steps` [n] permuted within consecutive windows of `window` (the last may be shorter):
    one rng.permutation per window, in order."""
    window = int(window)
    if window < 1:
        raise ValueError(f"window must be >= 1, got {window}")
    out = np.empty_like(steps)
    for a in range(0, steps.size, window):
        out[a : a + window] = rng.permutation(steps[a : a + window])
    return out


# ----------------------------------------------------------------------------- the protocol
# Spectra are fitted from the lowest frequency up to FIT_CUTOFF / dt: a random walk sampled
# every dt has P ~ 1/sin^2(pi f dt), which bends away from 1/f^2 towards Nyquist (loglog_slope).
# The Fig. 4 slope, the Lorentzian fits of Fig. S1, the estimator benchmark and the config
# check (enough samples for the fit bins) all use this one band.
FIT_CUTOFF = 0.1


def fit_band(f, dt: float):
    """(fmin, fmax) of every spectral fit: the lowest non-zero frequency to FIT_CUTOFF / dt."""
    return f[1], FIT_CUTOFF / dt


def samples_for_fit(fit_bins: int) -> int:
    """Samples a series needs so that the fit band holds `fit_bins` frequencies."""
    return int(round(fit_bins / FIT_CUTOFF))


def spectrum_slope(f, P, dt: float, fit_bins: int, P_err=None):
    """(slope, error) of a spectrum over the fit band (`fit_band`, `loglog_slope`)."""
    fmin, fmax = fit_band(f, dt)
    return loglog_slope(f, P, fmin, fmax, fit_bins, P_err=P_err)


def scaled_energy_segments(log_E, eps: float, every: int, length: int, n_segments: int = 1,
                           n0: int = 0, stride: int = 1):
    """The paper's Fig. 4 sampling of one run: E~ = E exp(eps n) of the log E series `log_E`
    (starting at collision n0, one entry every `stride` collisions), one point every `every`
    entries, cut into `n_segments` segments of `length` points for `power_spectrum`."""
    from edmd.analysis.scaled import scaled_energy

    tilde = scaled_energy(log_E, eps, n0=n0, stride=stride)
    return sample_series(tilde, every, length, n_segments)


def energy_spectrum_protocol(log_E, eps, transient: int, stride: int, collisions: int,
                             sample_every: int, window: str, fit_bins: int, null_repeats: int,
                             null_windows: int, rng) -> dict:
    """Fig. 4 for the runs of one scene: the spectrum of E~, its fitted slope and two nulls.

    log_E [runs, entries]: log E every `stride` collisions from n = 0; eps [runs]: each run's
    rate over the observation (the `collisions` after `transient`). Each run gives one segment
    of collisions / sample_every points of E~ sampled every `sample_every` collisions (paper:
    10240 / 10 = 1024), the periodograms (taper `window`) are averaged over runs, and the
    slope is fitted over `fit_band` on `fit_bins` log bins. Nulls, `null_repeats` surrogates
    per run: all per-collision log-losses of a run shuffled (a random walk bridge, 1/f^2 by
    itself), and shuffled only within `null_windows` windows, so each window keeps its eps and
    the null carries the bend a drifting eps gives E~. Returns the arrays and numbers of the
    scene's spectrum.npz (f, power, slope, null_power, ..., fit_fmin, fit_fmax, binned_*).
    """
    from edmd.analysis.scaled import scaled_energy

    if sample_every % stride:
        raise ValueError(f"sample_every = {sample_every} is not a multiple of the energy "
                         f"stride {stride}")
    log_E, eps = np.asarray(log_E, dtype=float), np.asarray(eps, dtype=float)
    start, every = transient // stride, sample_every // stride
    length, dt = collisions // sample_every, float(sample_every)
    segments = np.concatenate([
        scaled_energy_segments(row[start:], e, every, length, n0=transient, stride=stride)
        for row, e in zip(log_E, eps)])
    f, P, P_err = power_spectrum(segments, dt=dt, window=window)

    def null_spectrum(shuffle):
        # shuffled_increment_null / windowed_shuffled_increment_null of every run null_repeats
        # times, and scaled_energy_segments of each surrogate (n0 = 0): run by run, the rng
        # called as by that row-by-row definition (same calls, order and sizes), the scaled
        # energy of the run's null_repeats rows at once. The data's segments above have as
        # many entries per run: they already checked that the sampling fits.
        segs = []
        for row, e in zip(log_E[:, start:], eps):
            steps = np.diff(row)
            walks = np.empty((null_repeats, row.size))  # row[0] + [0, cumsum(shuffled)]
            walks[:, 0] = 0.0
            for walk in walks:
                np.cumsum(shuffle(steps), out=walk[1:])
            walks += row[0]
            segs.append(scaled_energy(walks, e, stride=stride)[:, ::every][:, :length])
        return power_spectrum(np.concatenate(segs), dt=dt, window=window)[1:]

    P_null, P_null_err = null_spectrum(rng.permutation)
    drift_window = collisions // null_windows // stride
    P_drift, P_drift_err = null_spectrum(lambda steps: _shuffle_within(steps, drift_window, rng))
    fmin, fmax = fit_band(f, dt)
    slope, slope_err = spectrum_slope(f, P, dt, fit_bins, P_err=P_err)
    null_slope, null_slope_err = spectrum_slope(f, P_null, dt, fit_bins, P_err=P_null_err)
    drift_slope, drift_slope_err = spectrum_slope(f, P_drift, dt, fit_bins, P_err=P_drift_err)
    bx, by, berr, _ = log_binned_spectrum(f, P, fmin, fmax, fit_bins, P_err=P_err)
    return dict(
        f=f, power=P, power_err=P_err, null_power=P_null, null_power_err=P_null_err,
        slope=slope, slope_err=slope_err, null_slope=null_slope, null_slope_err=null_slope_err,
        drift_null_power=P_drift, drift_null_power_err=P_drift_err, drift_null_slope=drift_slope,
        drift_null_slope_err=drift_slope_err, drift_window=drift_window * stride,
        fit_fmin=fmin, fit_fmax=fmax, binned_log_f=bx, binned_log_P=by, binned_err=berr,
        segments=len(eps), length=length, dt=dt, null_repeats=null_repeats, window=window,
    )
