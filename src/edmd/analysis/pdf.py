"""Velocity distributions (paper Fig. 5: the PDF of v~_x is non-Gaussian, exponential-like).

docs/model.md: pooling snapshots of different energy inflates kurtosis (a mixture of Gaussians
of different widths is not Gaussian), so report per-snapshot-normalised PDFs beside pooled
ones; uniform initial velocities have kurtosis 1.8 (excess -1.2), so skip a transient.
"""

from __future__ import annotations

import numpy as np


def velocity_pdf(samples, bins=50, value_range=None):
    """Histogram density of all values in `samples` with its counting (Poisson) error.

    density_b = n_b / (n_total * width_b), error_b = sqrt(n_b) / (n_total * width_b).
    `bins` and `value_range` as numpy.histogram's bins and range. Returns (centres, density, error).
    """
    x = np.asarray(samples, dtype=float).ravel()
    counts, edges = np.histogram(x, bins=bins, range=value_range)
    norm = x.size * np.diff(edges)
    return 0.5 * (edges[1:] + edges[:-1]), counts / norm, np.sqrt(counts) / norm


def excess_kurtosis(x, method: str = "delta", rng=None, n_boot: int = 1000):
    """Excess kurtosis g2 = m4 / m2^2 - 3 (sample central moments) and its standard error.

    g2 = 0 for a Gaussian, 3 for an exponential (Laplace) PDF, -1.2 for a uniform one.
    Error, method="delta" (default): the large-sample (delta-method) formula for any
    distribution with a finite 8th moment, from the influence function of g2,
        IF_i = (d_i^4 - m4 - 4 m3 d_i) / m2^2 - 2 m4 (d_i^2 - m2) / m2^3,  d_i = x_i - mean,
    SE = std(IF) / sqrt(n); for a Gaussian this reduces to the textbook sqrt(24 / n).
    method="bootstrap": std of g2 over `n_boot` resamples drawn with `rng`.
    Both assume independent samples; velocities of one snapshot are weakly correlated.
    For heavy tails and small n the single-sample error scatters widely (it rests on the
    sample 8th moment) and is more often low than high; its rms over samples is unbiased.
    """
    x = np.asarray(x, dtype=float).ravel()
    if x.size < 4:
        raise ValueError("need at least 4 samples")
    d = x - x.mean()
    m2, m3, m4 = (np.mean(d**k) for k in (2, 3, 4))
    g2 = m4 / m2**2 - 3.0
    if method == "delta":
        influence = (d**4 - m4 - 4.0 * m3 * d) / m2**2 - 2.0 * m4 * (d**2 - m2) / m2**3
        return float(g2), float(influence.std() / np.sqrt(x.size))
    if method == "bootstrap":
        if rng is None:
            raise ValueError("method='bootstrap' needs rng")
        boot = np.empty(n_boot)
        for b in range(n_boot):
            r = rng.choice(x, size=x.size, replace=True)
            r = r - r.mean()
            boot[b] = np.mean(r**4) / np.mean(r**2) ** 2 - 3.0
        return float(g2), float(boot.std(ddof=1))
    raise ValueError(f"method must be 'delta' or 'bootstrap', got {method!r}")


def per_snapshot_normalised(v, components: str = "each"):
    """Each snapshot's velocities divided by that snapshot's rms, so pooled snapshots show the
    shape of the distribution, not the spread of snapshot energies.

    v: [S, N, 2] (snapshot, disk, component), or [S, N] for one component.
    components="each" (default): every component over its own rms in that snapshot,
        v_s,c / sqrt(<v_s,c^2>_disks). Use this for PDFs of one component: in the inelastic
        runs the components differ (literal box <v_x^2> / <v_y^2> ~ 0.5), and dividing v_x by
        an rms that mixes in v_y would give it a width != 1 that changes from run to run.
    components="joint": every component over the rms over disks and components,
        sqrt(<|v_s|^2> / 2) = sqrt(E_s / N) in 2D (the snapshot's temperature); keeps the
        anisotropy visible. Both give unit mean-square component per snapshot.
    """
    v = np.asarray(v, dtype=float)
    if components == "each":
        axes = (1,)
    elif components == "joint":
        axes = tuple(range(1, v.ndim))
    else:
        raise ValueError(f"components must be 'each' or 'joint', got {components!r}")
    rms = np.sqrt(np.mean(v**2, axis=axes, keepdims=True))
    return v / rms


def fit_gaussian(x, loc: float | None = 0.0) -> dict:
    """Maximum-likelihood Gaussian P(v) = exp(-(v - mu)^2 / (2 s^2)) / sqrt(2 pi s^2).

    loc=0 fixes mu = 0 (velocity components are symmetric; one free parameter, as for
    `fit_exponential`); loc=None fits mu = mean. MLE s^2 = mean((v - mu)^2).
    Returns dict: mu, sigma, n_params, log_likelihood, log_likelihood_per_sample, aic, n.
    """
    x = np.asarray(x, dtype=float).ravel()
    mu = float(x.mean()) if loc is None else float(loc)
    var = float(np.mean((x - mu) ** 2))
    loglik = -0.5 * x.size * (np.log(2.0 * np.pi * var) + 1.0)
    k = 2 if loc is None else 1
    return _fit_result(x.size, k, loglik, mu=mu, sigma=np.sqrt(var))


def fit_exponential(x, loc: float | None = 0.0) -> dict:
    """Maximum-likelihood exponential (Laplace) PDF P(v) = exp(-|v - mu| / b) / (2 b).

    The paper's "exponential distribution" for a signed velocity. loc=0 fixes mu = 0;
    loc=None fits mu = median. MLE b = mean |v - mu|. Same keys as `fit_gaussian`, with b.
    """
    x = np.asarray(x, dtype=float).ravel()
    mu = float(np.median(x)) if loc is None else float(loc)
    b = float(np.mean(np.abs(x - mu)))
    loglik = -x.size * (np.log(2.0 * b) + 1.0)
    k = 2 if loc is None else 1
    return _fit_result(x.size, k, loglik, mu=mu, b=b)


def _fit_result(n: int, k: int, loglik: float, **params) -> dict:
    out = {key: float(val) for key, val in params.items()}
    out.update(
        n_params=k,
        log_likelihood=float(loglik),
        log_likelihood_per_sample=float(loglik / n),
        aic=float(2 * k - 2 * loglik),
        n=int(n),
    )
    return out


def gaussian_density(v, mu: float, sigma: float):
    """Gaussian PDF at v (for overlaying `fit_gaussian` on a histogram)."""
    v = np.asarray(v, dtype=float)
    return np.exp(-0.5 * ((v - mu) / sigma) ** 2) / (np.sqrt(2.0 * np.pi) * sigma)


def exponential_density(v, mu: float, b: float):
    """Laplace PDF exp(-|v - mu| / b) / (2 b) at v (for overlaying `fit_exponential`)."""
    v = np.asarray(v, dtype=float)
    return np.exp(-np.abs(v - mu) / b) / (2.0 * b)


def compare_gaussian_exponential(x, loc: float | None = 0.0) -> dict:
    """Which of the two fits describes x better: both fits and their log-likelihood difference.

    delta_loglik_per_sample = (log L_exp - log L_gauss) / n: > 0 favours the exponential.
    Its standard error is the std of the per-sample log-density difference / sqrt(n)
    (a Vuong-type test for non-nested models); `preferred` is the model with lower AIC.
    """
    x = np.asarray(x, dtype=float).ravel()
    g, e = fit_gaussian(x, loc), fit_exponential(x, loc)
    diff = np.log(exponential_density(x, e["mu"], e["b"])) - np.log(
        gaussian_density(x, g["mu"], g["sigma"])
    )
    return {
        "gaussian": g,
        "exponential": e,
        "delta_loglik_per_sample": float(diff.mean()),
        "delta_loglik_per_sample_err": float(diff.std(ddof=1) / np.sqrt(x.size)),
        "preferred": "exponential" if e["aic"] < g["aic"] else "gaussian",
    }


def pdf_protocol(snapshots, eps, transient: int, collisions: int, bins: int,
                 range_sigmas: float) -> dict:
    """Fig. 5 for the runs of one scene: the PDF of v~_x, pooled and per snapshot.

    snapshots: one dict per run with "n_col" [S], "velocities" [S, N, 2] and
    "log_velocity_unit" [S]; eps: each run's rate. The snapshots inside the observation
    (transient <= n < transient + collisions; the paper's 40, one every 256 collisions) are
    scaled to v~ = v exp(eps n / 2). Pooled: v~_x over its rms over the whole ensemble;
    normalised: each snapshot's v~_x over its own rms (components="each": an inelastic run is
    anisotropic, and the PDF's shape is asked). Histograms of `bins` bins over +-range_sigmas,
    Gaussian and exponential fits, and the excess kurtosis of each run (errors over runs:
    snapshots of one run are correlated). Returns the scene's pdf.npz arrays and the numbers
    of its row of the pdf table.
    """
    from edmd.analysis.errors import mean_and_error
    from edmd.analysis.scaled import scaled_velocities

    pooled, normalised, anisotropy = [], [], []
    for snap, e in zip(snapshots, eps):
        n_col = snap["n_col"]
        keep = (n_col >= transient) & (n_col < transient + collisions)
        v = scaled_velocities(snap["velocities"][keep], snap["log_velocity_unit"][keep],
                              n_col[keep], e)
        pooled.append(v[..., 0])
        normalised.append(per_snapshot_normalised(v, components="each")[..., 0])
        anisotropy.append(np.mean(v[..., 0] ** 2) / np.mean(v[..., 1] ** 2))
    pooled, normalised = np.array(pooled), np.array(normalised)  # [runs, S, N]
    pooled_units = pooled / np.sqrt(np.mean(pooled**2))
    edges = (-range_sigmas, range_sigmas)
    centres, density, error = velocity_pdf(pooled_units, bins, edges)
    _, density_n, error_n = velocity_pdf(normalised, bins, edges)
    kp, kp_err = mean_and_error([excess_kurtosis(x)[0] for x in pooled])
    kn, kn_err = mean_and_error([excess_kurtosis(x)[0] for x in normalised])
    fits = compare_gaussian_exponential(pooled_units)
    fits_n = compare_gaussian_exponential(normalised)
    return dict(
        v=centres, density=density, error=error, density_normalised=density_n,
        error_normalised=error_n, gauss_sigma=fits["gaussian"]["sigma"],
        exp_b=fits["exponential"]["b"], gauss_sigma_normalised=fits_n["gaussian"]["sigma"],
        exp_b_normalised=fits_n["exponential"]["b"], kurtosis_pooled=kp,
        kurtosis_pooled_err=kp_err, kurtosis_normalised=kn, kurtosis_normalised_err=kn_err,
        snapshots=pooled.shape[1], runs=pooled.shape[0],
        kurtosis_all_pooled=excess_kurtosis(pooled_units)[0],
        delta_loglik_exp_vs_gauss=fits_n["delta_loglik_per_sample"],
        delta_loglik_err=fits_n["delta_loglik_per_sample_err"],
        preferred_fit=fits_n["preferred"], vx2_over_vy2=float(np.mean(anisotropy)),
    )
