"""Tests of edmd.analysis: each asserts a law or a known number, with fixed seeds."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

try:
    import edmd  # noqa: F401
except ImportError:  # running from a checkout without an installed package
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from edmd.analysis import billiard, dissipation, displacement, lorentzian, pdf, scaled, spectra


def ar1(rng, tau, n, n_series):
    """AR(1) series x_k = rho x_(k-1) + noise, rho = exp(-1/tau): C(k) = rho^k exactly."""
    from scipy.signal import lfilter

    rho = np.exp(-1.0 / tau)
    noise = rng.standard_normal((n_series, n + 1000))
    return lfilter([1.0], [1.0, -rho], noise, axis=1)[:, 1000:]  # drop the start-up transient


# ---------------------------------------------------------------- package


def test_package_import_does_not_load_scipy():
    code = (
        "import sys; import edmd.analysis, edmd.analysis.spectra, edmd.analysis.lorentzian, "
        "edmd.analysis.pdf, edmd.analysis.displacement, edmd.analysis.billiard, "
        "edmd.analysis.dissipation, edmd.analysis.scaled; "
        "print(any(m.startswith('scipy') for m in sys.modules))"
    )
    src = str(Path(__file__).resolve().parents[1] / "src")
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env={"PYTHONPATH": src}
    )
    assert out.stdout.strip() == "False", out.stderr


# ---------------------------------------------------------------- dissipation


def close(a, b):
    return abs(a - b) <= 1e-12 * max(1.0, abs(b))


def test_dissipation_rate_telescopes_the_papers_sum():
    rng = np.random.default_rng(1)
    log_E = np.cumsum(-0.0015 + 0.01 * rng.standard_normal(5001))
    per_step = -np.mean(np.diff(log_E))  # the paper's -(1/n_tot) sum log E(n+1)/E(n)
    assert close(dissipation.dissipation_rate(log_E), per_step)
    assert close(
        dissipation.dissipation_rate(log_E, 1000, 3000), -np.mean(np.diff(log_E[1000:3001]))
    )
    # Entries every 4 steps: the rate is per step.
    from_strided = dissipation.dissipation_rate(log_E[::4], stride=4)
    assert close(from_strided, -(log_E[5000] - log_E[0]) / 5000)


def test_dissipation_rate_of_an_exact_exponential_decay():
    """E(n) = E0 exp(-eps n): the estimator returns eps to 1e-12."""
    eps, n = 1.4648e-3, np.arange(10241)
    log_E = np.log(37.5) - eps * n
    assert abs(dissipation.dissipation_rate(log_E) / eps - 1) < 1e-12
    assert abs(dissipation.dissipation_rate(log_E, 5120, 10240) / eps - 1) < 1e-12


def test_windowed_rates_follow_a_change_of_eps():
    n = np.arange(2001)
    log_E = np.where(n <= 1000, -0.002 * n, -2.0 - 0.001 * (n - 1000))
    centres, eps = dissipation.windowed_dissipation_rates(log_E, 250)
    assert np.allclose(centres, [125, 375, 625, 875, 1125, 1375, 1625, 1875])
    assert np.allclose(eps, [0.002] * 4 + [0.001] * 4)


def test_ensemble_rate_mean_and_standard_error():
    mean, se = dissipation.ensemble_dissipation_rate([1.0, 2.0, 3.0, 4.0])
    assert mean == 2.5
    assert np.isclose(se, np.std([1, 2, 3, 4], ddof=1) / 2.0)
    assert np.isnan(dissipation.ensemble_dissipation_rate([1.0])[1])


def test_exponential_fit_quality():
    n = np.arange(4000)
    exact = dissipation.exponential_fit_quality(np.log(3.0) - 1.4648e-3 * n)
    assert np.isclose(exact["eps_fit"], 1.4648e-3) and np.isclose(exact["intercept"], np.log(3.0))
    assert np.isclose(exact["r_squared"], 1.0) and exact["rms_residual"] < 1e-10
    rng = np.random.default_rng(2)
    noisy = dissipation.exponential_fit_quality(-1e-3 * n + 0.05 * rng.standard_normal(n.size), 100)
    assert noisy["n_points"] == 3900
    assert abs(noisy["rms_residual"] - 0.05) < 0.003  # residual = the added scatter
    assert abs(noisy["eps_fit"] - 1e-3) < 1e-5


# ---------------------------------------------------------------- scaled state


def test_scaled_energy_removes_the_mean_decay_without_overflow():
    eps = 1.4648e-3
    n = np.arange(0, 2_000_000, 100)
    log_E = 2.0 - eps * n  # E itself underflows a double after ~5e5 collisions
    assert np.allclose(scaled.scaled_log_energy(log_E, eps, stride=100), 2.0)
    assert np.allclose(scaled.scaled_log_energy(log_E[10:], eps, n0=1000, stride=100), 2.0)
    e_mean = scaled.scaled_energy(log_E + 0.1 * np.sin(n / 1e5), eps, stride=100)
    assert np.all(np.isfinite(e_mean)) and np.isclose(e_mean.mean(), 1.0)
    e_init = scaled.scaled_energy(log_E, eps, stride=100, normalise="initial")
    assert np.allclose(e_init, 1.0)


def test_scaled_velocities_give_the_scaled_energy():
    # E~ = sum v~^2 / 2 must equal exp(log E + eps n): checks the exponent eps n / 2.
    rng = np.random.default_rng(3)
    S, N, eps = 5, 256, 1.5e-3
    v = rng.uniform(-0.5, 0.5, (S, N, 2))
    log_unit = rng.uniform(-300.0, -1.0, S)
    n_col = np.arange(S) * 256 + 40_000
    log_E = np.log(0.5 * np.sum(v**2, axis=(1, 2))) + 2.0 * log_unit
    vt = scaled.scaled_velocities(v, log_unit, n_col, eps)
    assert vt.shape == v.shape
    assert np.allclose(np.log(0.5 * np.sum(vt**2, axis=(1, 2))), log_E + eps * n_col)
    with pytest.raises(ValueError):
        scaled.scaled_velocities(v, log_unit[:3], n_col, eps)


# ---------------------------------------------------------------- spectra


@pytest.mark.parametrize("length", [1024, 1023])
@pytest.mark.parametrize("window", ["hann", None])
def test_power_spectrum_normalisation(length, window):
    from scipy.signal import periodogram

    rng = np.random.default_rng(4)
    x = 1.7 * rng.standard_normal((200, length))
    f, P, err = spectra.power_spectrum(x, dt=0.5, window=window)
    # One segment equals scipy's density periodogram; white noise integrates to its variance.
    f_ref, p_ref = periodogram(
        x[0], fs=2.0, window="hann" if window else "boxcar", detrend="constant"
    )
    assert np.allclose(f, f_ref) and np.allclose(
        spectra.power_spectrum(x[:1], 0.5, window)[1], p_ref
    )
    assert abs(np.sum(P) * (f[1] - f[0]) / 1.7**2 - 1.0) < 0.01
    assert np.all(err[1:] > 0)


def test_random_walk_slope_is_minus_two():
    rng = np.random.default_rng(5)
    walk = np.cumsum(rng.standard_normal((64, 1024)), axis=1)
    f, P, err = spectra.power_spectrum(walk)
    slope, slope_err = spectra.loglog_slope(f, P, fmax=0.1, P_err=err)
    assert abs(slope + 2.0) < 0.1 and slope_err < 0.05
    slope_pooled, _ = spectra.loglog_slope(f, P, fmax=0.1)  # errors from the scatter instead
    assert abs(slope_pooled + 2.0) < 0.1


def test_white_noise_slope_is_zero():
    rng = np.random.default_rng(6)
    f, P, err = spectra.power_spectrum(rng.standard_normal((64, 1024)))
    slope, slope_err = spectra.loglog_slope(f, P, P_err=err)
    assert abs(slope) < 0.1 and abs(slope) < 4 * slope_err + 0.02


def test_shuffled_increment_null_is_a_random_walk_with_the_same_losses():
    # A log E whose losses oscillate smoothly: its own spectrum is not 1/f^2, the null's is.
    rng = np.random.default_rng(7)
    n = np.arange(10 * 1024 * 10)
    steps = -1.5e-3 + 0.02 * np.sin(2 * np.pi * n / 37.0) + 0.02 * rng.standard_normal(n.size)
    log_E = np.concatenate(([0.0], np.cumsum(steps)))
    null = spectra.shuffled_increment_null(log_E, rng)
    assert np.isclose(null[0], log_E[0]) and np.isclose(null[-1], log_E[-1])
    assert np.allclose(np.sort(np.diff(null)), np.sort(np.diff(log_E)))
    eps = dissipation.dissipation_rate(null)
    segments = spectra.sample_series(scaled.scaled_log_energy(null, eps), 10, 1024, 10)
    f, P, err = spectra.power_spectrum(segments, dt=10.0)
    slope, _ = spectra.loglog_slope(f, P, fmax=0.01, P_err=err)
    assert abs(slope + 2.0) < 0.15


def test_sample_series_follows_the_papers_protocol():
    series = np.arange(40 * 256 * 10 + 5)
    seg = spectra.sample_series(series, every=10, length=1024, n_segments=10)
    assert seg.shape == (10, 1024)
    assert seg[3, 7] == (3 * 1024 + 7) * 10
    with pytest.raises(ValueError):
        spectra.sample_series(series, every=10, length=1024, n_segments=11)


# ---------------------------------------------------------------- PDFs


def test_velocity_pdf_is_a_normalised_density_with_poisson_errors():
    rng = np.random.default_rng(8)
    x = rng.standard_normal(100_000)
    edges = np.linspace(-6, 6, 61)
    c, dens, err = pdf.velocity_pdf(x, bins=edges)
    assert np.isclose(np.sum(dens * np.diff(edges)), 1.0)
    ok = dens > 0
    chi2 = np.sum(((dens - pdf.gaussian_density(c, 0.0, 1.0))[ok] / err[ok]) ** 2) / ok.sum()
    assert chi2 < 1.5  # bin width effects are well below the counting error here


@pytest.mark.parametrize(
    "name, value",
    [("laplace", 3.0), ("normal", 0.0), ("uniform", -1.2)],
)
def test_excess_kurtosis_known_values(name, value):
    rng = np.random.default_rng(9)
    x = getattr(rng, name)(size=200_000)
    g2, se = pdf.excess_kurtosis(x)
    assert abs(g2 - value) < 3 * se


def test_kurtosis_error_formula():
    rng = np.random.default_rng(10)
    n = 100_000
    _, se = pdf.excess_kurtosis(rng.standard_normal(n))
    assert abs(se / np.sqrt(24.0 / n) - 1.0) < 0.05  # textbook Gaussian value
    # The delta-method error predicts the spread of g2 over repeated Laplace samples, and
    # both equal the asymptotic Laplace value sqrt(var / n), var = (8! - 24^2)/2^4
    # - 4 * 24 (6! - 24 * 2)/2^5 + 4 * 24^2 (24 - 2^2)/2^6 = 1188 (moments E x^k = k! b^k).
    samples = rng.laplace(size=(300, 4000))
    estimates = np.array([pdf.excess_kurtosis(s) for s in samples])
    spread, rms_se = estimates[:, 0].std(ddof=1), np.sqrt(np.mean(estimates[:, 1] ** 2))
    assert abs(spread / np.sqrt(1188.0 / 4000) - 1.0) < 0.15
    assert abs(rms_se / spread - 1.0) < 0.15
    g2, se_boot = pdf.excess_kurtosis(samples[0], method="bootstrap", rng=rng, n_boot=400)
    assert abs(se_boot / estimates[0, 1] - 1.0) < 0.2


def test_pooling_snapshots_of_different_energy_inflates_kurtosis():
    rng = np.random.default_rng(11)
    scales = np.exp(rng.uniform(-1.5, 1.5, 40))  # 40 snapshots, energies spread by e^3
    v = rng.standard_normal((40, 256, 2)) * scales[:, None, None]
    g_pooled, se_pooled = pdf.excess_kurtosis(v)
    vn = pdf.per_snapshot_normalised(v)
    g_norm, se_norm = pdf.excess_kurtosis(vn)
    assert g_pooled > 10 * se_pooled  # a Gaussian in each snapshot, yet non-Gaussian pooled
    assert abs(g_norm) < 3 * se_norm
    assert np.allclose(np.mean(vn**2, axis=(1, 2)), 1.0)


def test_gaussian_and_exponential_fits_known_likelihoods():
    rng = np.random.default_rng(12)
    n = 200_000
    lap = pdf.compare_gaussian_exponential(rng.laplace(scale=0.3, size=n))
    assert abs(lap["exponential"]["b"] / 0.3 - 1.0) < 0.01
    # Per sample, for Laplace data: log L_exp - log L_gauss = 0.5 log(4 pi) - log 2 - 0.5.
    expected = 0.5 * np.log(4 * np.pi) - np.log(2.0) - 0.5
    assert abs(lap["delta_loglik_per_sample"] - expected) < 3 * lap["delta_loglik_per_sample_err"]
    assert lap["preferred"] == "exponential"
    gau = pdf.compare_gaussian_exponential(rng.normal(scale=2.0, size=n))
    assert abs(gau["gaussian"]["sigma"] / 2.0 - 1.0) < 0.01
    # Gaussian data: b = sigma sqrt(2/pi), difference 0.5 log(2 pi) + 0.5 - log(2 sqrt(2/pi)) - 1
    expected = 0.5 * np.log(2 * np.pi) + 0.5 - np.log(2 * np.sqrt(2 / np.pi)) - 1.0
    assert abs(gau["delta_loglik_per_sample"] - expected) < 3 * gau["delta_loglik_per_sample_err"]
    assert gau["preferred"] == "gaussian"
    free = pdf.fit_exponential(rng.laplace(loc=0.5, size=n), loc=None)
    assert free["n_params"] == 2 and abs(free["mu"] - 0.5) < 0.01


# ---------------------------------------------------------------- displacements

W, H = 32.0, 28.0


def lattice_in_cells(nx, ny, per_cell=4):
    """Points on a regular sub-grid, symmetric in every cell: cell mean position = centre."""
    xs = (np.arange(nx * per_cell) + 0.5) * W / (nx * per_cell)
    ys = (np.arange(ny * per_cell) + 0.5) * H / (ny * per_cell)
    X, Y = np.meshgrid(xs, ys)
    return np.column_stack([X.ravel(), Y.ravel()])


def rotation(p, centre=(W / 2, H / 2)):
    rel = p - np.asarray(centre)
    return np.column_stack([-rel[:, 1], rel[:, 0]])


def test_vorticity_of_known_fields():
    p = lattice_in_cells(8, 8)
    assert np.allclose(displacement.coarse_grained_vorticity(p, rotation(p), W, H, 8), 2.0)
    p = lattice_in_cells(8, 7)
    shear = np.column_stack([p[:, 1], np.zeros(len(p))])  # u = (y, 0): omega = -1
    assert np.allclose(displacement.coarse_grained_vorticity(p, shear, W, H, (8, 7)), -1.0)
    translation = np.tile([0.3, -0.2], (len(p), 1))
    assert np.allclose(displacement.coarse_grained_vorticity(p, translation, W, H, 8), 0.0)
    p = lattice_in_cells(8, 8)
    edges_nan = displacement.coarse_grained_vorticity(p, rotation(p), W, H, 8, boundary="nan")
    assert np.isnan(edges_nan[0]).all() and np.allclose(edges_nan[1:-1, 1:-1], 2.0)


def test_coarse_grained_field_wraps_periodic_positions():
    rng = np.random.default_rng(13)
    p = rng.uniform(0, 1, (300, 2)) * [W, H]
    u = rng.standard_normal((300, 2))
    shifted = p + np.array([W, -2 * H])  # unwrapped positions, other images
    a = displacement.coarse_grained_field(p, u, W, H, 5, periodic=True)
    b = displacement.coarse_grained_field(shifted, u, W, H, 5, periodic=True)
    assert all(np.allclose(x, y, equal_nan=True) for x, y in zip(a, b))
    assert a[4].sum() == 300
    assert np.allclose(displacement.displacement_field(p, shifted), [W, -2 * H])


def test_eddy_strength_separates_rotation_from_noise():
    rng = np.random.default_rng(14)
    p = rng.uniform(0, 1, (256, 2)) * [W, H]
    eddy = displacement.eddy_strength(p, rotation(p), W, H, 6, rng)
    assert eddy["z_score"] > 5 and eddy["ratio"] > 3 and eddy["p_value"] < 0.01
    noise = displacement.eddy_strength(p, rng.standard_normal((256, 2)), W, H, 6, rng)
    assert abs(noise["ratio"] - 1.0) < 3 * noise["ratio_err"]
    assert noise["null"].shape == (200,)


def test_displacement_correlation():
    rng = np.random.default_rng(15)
    p = rng.uniform(0, 1, (400, 2)) * [W, H]
    r_bins = np.linspace(0, 36, 10)
    r, c, err, counts = displacement.displacement_correlation(
        p, rng.standard_normal((400, 2)), r_bins
    )
    ok = counts > 50
    assert np.all(np.abs(c[ok]) < 4 * err[ok] + 0.02)  # independent: no correlation
    r, c, err, counts = displacement.displacement_correlation(p, rotation(p), r_bins)
    assert c[0] > 0.8  # neighbours move together
    assert c[counts > 50][-1] < -0.5  # opposite sides of an eddy move against each other


# ---------------------------------------------------------------- Lorentzian


def test_lorentzian_fit_recovers_exact_parameters():
    f = np.linspace(0, 0.5, 500)
    P = lorentzian.lorentzian(f, 3.0, 12.0)
    fit = lorentzian.fit_lorentzian(f, P)
    assert np.isclose(fit["tau"], 12.0, rtol=1e-6) and np.isclose(fit["A"], 3.0, rtol=1e-6)


def test_ar1_correlation_time_from_spectrum_and_autocorrelation():
    rng = np.random.default_rng(16)
    tau = 20.0
    v = ar1(rng, tau, 2**16, 16).T  # time on axis 0, 16 realisations
    f, P, _ = lorentzian.velocity_spectrum(v, segment_length=4096)
    fit = lorentzian.fit_lorentzian(f, P, fmax=0.1)
    assert abs(fit["tau"] / tau - 1.0) < 0.05
    acf = lorentzian.autocorrelation_time(v, max_lag=200)
    assert abs(acf["tau"] / tau - 1.0) < 0.05
    assert abs(acf["tau"] - tau) < 4 * acf["tau_err"]
    # Time units: the same samples taken every dt = 0.5 have tau = 10.
    f2, P2, _ = lorentzian.velocity_spectrum(v, dt=0.5, segment_length=4096)
    assert np.isclose(lorentzian.fit_lorentzian(f2, P2, fmax=0.2)["tau"], fit["tau"] / 2)
    assert np.isclose(
        lorentzian.autocorrelation_time(v, dt=0.5, max_lag=200)["tau"], acf["tau"] / 2
    )


# ---------------------------------------------------------------- billiard (Fig. 7)


def test_cage_geometry():
    phi = 1.1
    c = billiard.cage(phi)
    assert np.allclose(np.linalg.norm(c, axis=1), 2 * phi)
    assert np.allclose(np.linalg.norm(c - np.roll(c, 1, axis=0), axis=1), 2 * phi)
    # The corner at 30 degrees is where the exclusion circles of fixed disks 0 and 1 cross.
    rho = billiard.corner_radius(phi)
    corner = rho * np.array([np.cos(np.pi / 6), np.sin(np.pi / 6)])
    assert np.allclose(np.linalg.norm(c[:2] - corner, axis=1), 2.0)
    for bad in (1.0, 2.0, 0.9):
        with pytest.raises(ValueError):
            billiard.reachable_region(bad)


def test_reachable_region_boundary_and_area():
    phi = 1.1
    poly = billiard.reachable_region(phi, n=600)
    dist = np.linalg.norm(poly[:, None, :] - billiard.cage(phi)[None], axis=2)
    assert np.all(dist >= 2.0 - 1e-12) and np.allclose(dist.min(axis=1), 2.0)
    x, _, mask = billiard.reachable_mask(phi, n=400)
    area_mask = mask.sum() * (x[1] - x[0]) ** 2
    area_poly = billiard.polygon_area(poly)
    assert abs(area_mask / area_poly - 1.0) < 0.01
    assert abs(area_poly / billiard.reachable_area(phi) - 1.0) < 1e-4


def segment_distances(points, centre):
    p0, p1 = points[:-1], points[1:]
    d = p1 - p0
    t = np.clip(np.sum((centre - p0) * d, axis=1) / np.sum(d * d, axis=1), 0.0, 1.0)
    return np.linalg.norm(p0 + t[:, None] * d - centre, axis=1)


@pytest.mark.parametrize("phi", [1.1, 1.9])
def test_billiard_trajectory_laws(phi):
    n = 20_000 if phi == 1.1 else 500
    traj = billiard.billiard_trajectory(phi, [0.0, 0.0], [np.cos(0.3), np.sin(0.3)], n)
    for c in billiard.cage(phi):  # never inside an exclusion circle
        assert segment_distances(traj.points, c).min() > 2.0 - 1e-9
    speed = np.linalg.norm(traj.velocities, axis=1)
    assert np.allclose(speed, 1.0, rtol=1e-9, atol=0)  # specular reflection conserves |v|
    assert np.all(
        np.linalg.norm(traj.points, axis=1) <= billiard.corner_radius(phi) + 1e-9
    )  # caged
    if phi == 1.1:  # Santalo: mean free path = pi A / perimeter for an ergodic billiard
        assert abs(np.mean(np.diff(traj.times)) / billiard.mean_free_path(phi) - 1.0) < 0.02
        assert set(np.unique(traj.obstacles)) == set(range(6))
    with pytest.raises(ValueError):
        billiard.billiard_trajectory(phi, [2 * phi - 1.0, 0.0], [1.0, 0.0], 5)


# ---------------------------------------------------------------- added: components, eddies,
# single-disk time scales, drift-aware null


def test_per_snapshot_normalisation_of_anisotropic_velocities():
    # <v_x^2> / <v_y^2> = 0.5 (the literal box): "each" gives v_x unit variance, "joint" not.
    rng = np.random.default_rng(21)
    v = rng.standard_normal((40, 256, 2)) * [np.sqrt(0.5), 1.0]
    v *= np.exp(rng.uniform(-1, 1, 40))[:, None, None]
    each = pdf.per_snapshot_normalised(v)
    assert np.allclose(np.mean(each**2, axis=1), 1.0)  # every snapshot, every component
    joint = pdf.per_snapshot_normalised(v, components="joint")
    assert np.allclose(np.mean(joint**2, axis=(1, 2)), 1.0)
    assert abs(np.mean(joint[..., 0] ** 2) - 2.0 / 3.0) < 0.02  # 0.5 / ((0.5 + 1) / 2)
    g, se = pdf.excess_kurtosis(each[..., 0])
    assert abs(g) < 3 * se
    with pytest.raises(ValueError):
        pdf.per_snapshot_normalised(v, components="x")


def test_energy_normalised_velocities_remove_the_global_energy():
    rng = np.random.default_rng(22)
    M, N = 50, 64
    v = rng.standard_normal((M, N, 2))
    log_unit = rng.uniform(-50, 0, M)
    log_E = np.log(0.5 * np.sum(v**2, axis=(1, 2))) + 2 * log_unit
    u = scaled.energy_normalised_velocities(v, log_unit, log_E, N)
    assert np.allclose(np.mean(u**2, axis=(1, 2)), 1.0)  # <u_c^2> = 1 at every time
    # Independent of the global scale: multiplying E by any factor leaves u unchanged.
    u2 = scaled.energy_normalised_velocities(v, log_unit + 3.0, log_E + 6.0, N)
    assert np.allclose(u, u2)


def test_two_timescale_fit_recovers_a_slow_component_and_rejects_a_spurious_one():
    # An exact two-exponential autocorrelation: w, tau_slow, tau_fast to 1e-6, identified.
    t = np.arange(0, 3000, 8.0)
    for w, ts, tf in ((0.4, 1100.0, 90.0), (0.1, 400.0, 50.0), (0.7, 600.0, 20.0)):
        fit = lorentzian.two_timescale_fit(t, w * np.exp(-t / ts) + (1 - w) * np.exp(-t / tf))
        assert fit["slow_weight"] == pytest.approx(w, rel=1e-6)
        assert fit["tau_slow"] == pytest.approx(ts, rel=1e-6)
        assert fit["tau_fast"] == pytest.approx(tf, rel=1e-6)
        assert fit["slow_weight_identified"] and not fit["on_bound"]
    # One exponential: no slow weight, on the bound w = 0, so not identified.
    single = lorentzian.two_timescale_fit(t, np.exp(-t / 100.0))
    assert single["slow_weight"] == 0.0 and single["tau_fast"] == pytest.approx(100.0, rel=1e-6)
    assert single["on_bound"] and not single["slow_weight_identified"]
    # AR(1) data: a single time scale, no slow weight beyond the noise.
    rng = np.random.default_rng(23)
    lags, acf = lorentzian.autocorrelation(ar1(rng, 20.0, 2**14, 8).T, max_lag=150)
    ar = lorentzian.two_timescale_fit(lags, acf.mean(axis=0))
    assert ar["slow_weight"] < 0.05
    assert not ar["slow_weight_identified"] or ar["slow_weight"] < 2 * ar["slow_weight_err"]


def test_windowed_shuffled_null_keeps_each_windows_rate():
    rng = np.random.default_rng(24)
    n = np.arange(8000)
    steps = np.where(n < 4000, -2e-3, -1e-3) + 0.01 * rng.standard_normal(n.size)
    log_E = np.concatenate(([0.0], np.cumsum(steps)))
    null = spectra.windowed_shuffled_increment_null(log_E, 1000, rng)
    _, eps_data = dissipation.windowed_dissipation_rates(log_E, 1000)
    _, eps_null = dissipation.windowed_dissipation_rates(null, 1000)
    assert np.allclose(eps_data, eps_null)  # the drift of eps is kept
    assert not np.allclose(np.diff(null), np.diff(log_E))  # the order inside is not
    full = spectra.windowed_shuffled_increment_null(log_E, 10**6, rng)
    assert np.allclose(np.sort(np.diff(full)), np.sort(steps))


def cellular_flow(p, kx, ky):
    """Stream function sin(kx pi x / W) sin(ky pi y / H): kx x ky counter-rotating eddies."""
    x, y = p[:, 0] / W, p[:, 1] / H
    ax, ay = kx * np.pi, ky * np.pi
    return np.column_stack([np.sin(ax * x) * np.cos(ay * y) * ay / H * W,
                            -np.cos(ax * x) * np.sin(ay * y) * ax])


def test_coherence_of_known_fields():
    rng = np.random.default_rng(25)
    p = rng.uniform(0, 1, (256, 2)) * [W, H]
    assert np.isclose(displacement.coherence(p, np.tile([1.0, 2.0], (256, 1)), W, H, 4), 1.0)
    noise = displacement.shuffled_null(
        lambda q, u: displacement.coherence(q, u, W, H, 4), p, rng.standard_normal((256, 2)),
        rng, 50)
    assert abs(noise["ratio"] - 1.0) < 0.1  # ~ 1 / (disks per cell) for data and null alike


@pytest.mark.parametrize("field, level", [("box", 0), ("four", 1)])
def test_vortex_number_finds_one_big_eddy_and_several_small_ones(field, level):
    rng = np.random.default_rng(26)
    p = rng.uniform(0, 1, (256, 2)) * [W, H]
    u = rotation(p) if field == "box" else cellular_flow(p, 2, 2)
    u = u / np.sqrt(np.mean(np.sum(u**2, axis=1)))
    noisy = u + 2.0 * rng.standard_normal(u.shape)  # eddy carries 1/5 of <|dx|^2>
    vn = displacement.vortex_number(p, noisy, W, H, rng, n_shuffles=60)
    assert vn["level"] == level and vn["z_score"] > 5 and vn["p_value"] < 0.05
    assert vn["number"] > 5 * vn["null_mean"]


def test_vortex_number_ignores_noise_and_drift():
    rng = np.random.default_rng(27)
    p = rng.uniform(0, 1, (256, 2)) * [W, H]
    for u in (rng.standard_normal((256, 2)), 0.3 + rng.standard_normal((256, 2))):
        vn = displacement.vortex_number(p, u, W, H, rng, n_shuffles=60)
        assert abs(vn["number"] - vn["null_mean"]) < 4 * vn["null_std"]
    shear = np.column_stack([p[:, 1] - H / 2, np.zeros(256)])  # simple shear: half rotation
    assert displacement.vortex_number(p, shear, W, H, rng, 30)["z_score"] > 5


# ----------------------------------------------------------------------------- the spectrum protocol
def test_the_fit_band_runs_from_the_lowest_frequency_to_a_tenth_of_the_sampling_rate():
    from edmd.analysis.spectra import FIT_CUTOFF, fit_band, samples_for_fit

    f = np.fft.rfftfreq(1024, d=10.0)
    assert fit_band(f, 10.0) == (f[1], 0.01) and FIT_CUTOFF == 0.1
    # 12 fit bins need 120 samples: the band then holds 12 frequencies.
    assert samples_for_fit(12) == 120
    g = np.fft.rfftfreq(120, d=10.0)
    assert np.sum((g >= fit_band(g, 10.0)[0]) & (g <= fit_band(g, 10.0)[1])) == 12


def test_scaled_energy_segments_of_a_pure_exponential_are_flat():
    """log E = -eps n exactly: E~ is constant (1 after normalising to its mean), sampled
    every `every` entries into segments of `length` points."""
    from edmd.analysis.spectra import scaled_energy_segments

    eps, stride = 1e-3, 2
    n = stride * np.arange(5001)
    segs = scaled_energy_segments(-eps * n[100:], eps, every=5, length=100, n_segments=9,
                                  n0=200, stride=stride)
    assert segs.shape == (9, 100) and np.allclose(segs, 1.0)


def test_the_spectrum_slope_of_a_random_walk_is_minus_two():
    """A random walk sampled every dt has a 1/f^2 spectrum below the fit band's edge."""
    from edmd.analysis.spectra import power_spectrum, spectrum_slope

    rng = np.random.default_rng(7)
    walk = np.cumsum(rng.normal(size=(40, 1024)), axis=1)
    f, P, P_err = power_spectrum(walk, dt=10.0, window="hann")
    slope, err = spectrum_slope(f, P, 10.0, 12, P_err=P_err)
    assert abs(slope + 2.0) < 3 * err + 0.05 and err < 0.1


def test_the_fig4_protocol_on_independent_losses_matches_its_null():
    """log E with independent per-collision losses: E~ is a random walk, so its slope is
    -2 and indistinguishable from the shuffled-increment null (which is the same process)."""
    from edmd.analysis.spectra import energy_spectrum_protocol

    rng = np.random.default_rng(11)
    transient, collisions, eps = 100, 10240, 1e-3
    steps = -eps + 1e-3 * rng.normal(size=(10, transient + collisions))
    log_E = np.concatenate([np.zeros((10, 1)), np.cumsum(steps, axis=1)], axis=1)
    eps_runs = -(log_E[:, -1] - log_E[:, transient]) / collisions
    s = energy_spectrum_protocol(log_E, eps_runs, transient, 1, collisions, 10, "hann", 12, 3,
                                 8, rng)
    assert s["length"] == 1024 and s["segments"] == 10 and s["fit_fmax"] == 0.01
    assert abs(s["slope"] + 2) < 3 * s["slope_err"] + 0.1
    assert abs(s["slope"] - s["null_slope"]) < 3 * np.hypot(s["slope_err"], s["null_slope_err"])
    with pytest.raises(ValueError, match="not a multiple of the energy stride 4"):
        energy_spectrum_protocol(log_E, eps_runs, transient, 4, collisions, 10, "hann", 12, 3,
                                 8, rng)


def test_the_dissipation_protocol_reads_the_rates_of_each_half():
    """log E falling at 2e-3 per collision, then 1e-3 from the middle of the observation:
    eps is their mean, each half gives its own rate, a single rate fits a straight line."""
    from edmd.analysis.dissipation import dissipation_protocol

    stride, transient, observed = 2, 100, 1000
    n = stride * np.arange((transient + observed) // stride + 1)
    middle = transient + observed // 2
    two = -2e-3 * np.minimum(n, middle) - 1e-3 * np.maximum(n - middle, 0)
    d = dissipation_protocol(np.array([two, two, two]), stride, transient, windows=4)
    assert d["eps"] == pytest.approx(1.5e-3) and d["eps_err"] == pytest.approx(0, abs=1e-12)
    assert d["eps_first_half"] == pytest.approx(2e-3)
    assert d["eps_second_half"] == pytest.approx(1e-3)
    assert np.allclose(d["eps_windows"][0], [2e-3, 2e-3, 1e-3, 1e-3])
    assert list(d["window_centres"]) == [225, 475, 725, 975]
    one = dissipation_protocol(np.array([-1e-3 * n] * 2), stride, transient, windows=4)
    assert one["r_squared_min"] == pytest.approx(1.0)
    assert one["eps_window_min"] == pytest.approx(one["eps_window_max"]) == pytest.approx(1e-3)
    assert np.allclose(one["log_E_scaled"], 0.0)


def test_the_pdf_protocol_of_gaussian_velocities_has_no_excess_kurtosis():
    """Gaussian, isotropic velocities at eps = 0: excess kurtosis 0 within its error, the
    Gaussian fit preferred, <v_x^2> / <v_y^2> = 1; only snapshots inside the observation."""
    from edmd.analysis.errors import mean_and_error
    from edmd.analysis.pdf import pdf_protocol

    rng = np.random.default_rng(5)
    n_col = np.arange(0, 3000, 100)  # 30 snapshots, 10 of them inside [1000, 2000)
    snaps = [dict(n_col=n_col, velocities=rng.normal(size=(n_col.size, 400, 2)),
                  log_velocity_unit=np.zeros(n_col.size)) for _ in range(6)]
    d = pdf_protocol(snaps, np.zeros(6), 1000, 1000, 41, 6.0)
    assert d["snapshots"] == 10 and d["runs"] == 6
    assert abs(d["kurtosis_normalised"]) < 3 * d["kurtosis_normalised_err"] + 0.02
    assert d["preferred_fit"] == "gaussian" and d["vx2_over_vy2"] == pytest.approx(1, abs=0.03)
    assert np.sum(d["density"]) * (d["v"][1] - d["v"][0]) == pytest.approx(1, abs=1e-3)
    assert mean_and_error([1.0, 3.0]) == (2.0, 1.0)


def test_the_displacement_protocol_finds_a_rigid_vortex_and_not_random_steps():
    """A field rotating rigidly about the box centre has a vortex number far above its
    shuffled null; independent random steps sit at the null."""
    from edmd.analysis.displacement import displacement_protocol

    rng = np.random.default_rng(3)
    g = np.stack(np.meshgrid(np.arange(2.0, 30, 2), np.arange(2.0, 30, 2)), -1).reshape(-1, 2)
    centre, angle = np.array([16.0, 16.0]), 0.05
    rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    spin = [g]
    walk = [g]
    for _ in range(4):
        spin.append((spin[-1] - centre) @ rot.T + centre)
        walk.append(walk[-1] + rng.normal(0, 0.3, g.shape))

    def runs(frames):
        return [dict(n_col=np.arange(5) * 100, positions=np.array(frames), box_width=32.0,
                     box_height=32.0, seed=s) for s in (1, 2)]

    vortex = displacement_protocol(runs(spin), 100, 2, 4, 20, 2, rng)
    noise = displacement_protocol(runs(walk), 100, 2, 4, 20, 2, rng)
    assert vortex["lag_collisions"] == 200 and vortex["runs"] == 2
    assert vortex["vortex_number"] > 5 * vortex["vortex_null_mean"]
    assert noise["vortex_number"] < 3 * noise["vortex_null_mean"]


def test_the_single_disk_protocol_recovers_the_time_of_an_exponential_memory():
    """v_x an AR(1) series (C(t) = exp(-t / tau), tau = 80 collisions, sampled every 8) at
    E = N: the autocorrelation time is tau, one time scale (no slow weight), and the
    Lorentzian time agrees with it within the discrete-time correction (docstring above)."""
    from edmd.analysis.lorentzian import single_disk_protocol

    rng = np.random.default_rng(9)
    dt, tau, m, disks = 8.0, 80.0, 4096, 8
    rho = np.exp(-dt / tau)
    traces, log_E = [], []
    for _ in range(3):
        v = np.zeros((m, disks, 2))
        v[0] = rng.normal(size=(disks, 2))
        for k in range(1, m):
            v[k] = rho * v[k - 1] + np.sqrt(1 - rho**2) * rng.normal(size=(disks, 2))
        n_col = np.arange(m) * dt
        traces.append(dict(n_col=n_col, velocities=v, log_velocity_unit=np.zeros(m),
                           n_disks=disks))
        log_E.append(np.full(m, np.log(disks)))
    d = single_disk_protocol(traces, np.zeros(3), dict(n_col=n_col, log_E=np.array(log_E)),
                             0, 256)
    assert d["series"] == 3 * disks and d["dt"] == dt and d["fit_fmax"] == 0.1 / dt
    assert d["tau_acf"] == pytest.approx(tau, rel=0.1)
    assert d["tau"] == pytest.approx(np.sqrt(rho) * dt / (1 - rho), rel=0.15)
    assert d["slow_weight"] < 0.1
    # One time scale: the slow weight is not identified, or consistent with 0.
    assert isinstance(d["slow_weight_identified"], bool)
    assert not d["slow_weight_identified"] or d["slow_weight"] < 2 * d["slow_weight_err"]


# The spectrum's nulls, computed run by run with all repeats at once, equal the row-by-row
# definition bit for bit (the random stream included).
def _synthetic_log_E(rng, runs=3, transient=40, collisions=2560, stride=2, extra=14):
    """log E every `stride` collisions, a little longer than transient + collisions, so the
    drift null has a trailing partial window."""
    entries = (transient + collisions) // stride + 1 + extra
    steps = -1e-3 * stride + 2e-3 * rng.normal(size=(runs, entries - 1))
    log_E = np.concatenate([np.zeros((runs, 1)), np.cumsum(steps, axis=1)], axis=1)
    eps = -(log_E[:, -1] - log_E[:, transient // stride]) / (entries * stride - transient)
    return log_E, eps


def _reference_nulls(log_E, eps, transient, stride, collisions, sample_every, window,
                     null_repeats, null_windows, rng):
    """The definition: one surrogate row at a time, from the public functions."""
    start, every = transient // stride, sample_every // stride
    length, dt = collisions // sample_every, float(sample_every)

    def null(make):
        rows = [make(row[start:]) for row in log_E for _ in range(null_repeats)]
        segs = np.concatenate([
            spectra.scaled_energy_segments(r, e, every, length, stride=stride)
            for r, e in zip(rows, np.repeat(eps, null_repeats))])
        return spectra.power_spectrum(segs, dt=dt, window=window)[1:]

    drift_window = collisions // null_windows // stride
    return (null(lambda r: spectra.shuffled_increment_null(r, rng))
            + null(lambda r: spectra.windowed_shuffled_increment_null(r, drift_window, rng)))


def test_protocol_nulls_equal_the_row_by_row_definition():
    log_E, eps = _synthetic_log_E(np.random.default_rng(3))
    args = (40, 2, 2560, 10, "hann")
    null_repeats, null_windows = 4, 3  # drift window 426 steps: 1294 steps = 3 x 426 + 16
    rng_new, rng_ref = np.random.default_rng(7), np.random.default_rng(7)
    s = spectra.energy_spectrum_protocol(log_E, eps, *args, 6, null_repeats, null_windows,
                                         rng_new)
    ref = _reference_nulls(log_E, eps, *args, null_repeats, null_windows, rng_ref)
    for key, want in zip(("null_power", "null_power_err", "drift_null_power",
                          "drift_null_power_err"), ref):
        assert s[key].dtype == want.dtype and np.array_equal(s[key], want), key
    assert rng_new.bit_generator.state == rng_ref.bit_generator.state
    assert (log_E.shape[1] - 1 - 40 // 2) % (2560 // null_windows // 2) != 0  # partial window


def test_scaled_energy_of_rows_equals_each_row_alone():
    rng = np.random.default_rng(5)
    log_E = np.cumsum(-1e-3 + 1e-2 * rng.normal(size=(6, 2049)), axis=1)
    eps = 1e-3 * (1 + rng.random(6))
    for normalise in ("mean", "initial"):
        got = scaled.scaled_energy(log_E, eps, n0=7, stride=3, normalise=normalise)
        want = [scaled.scaled_energy(r, e, n0=7, stride=3, normalise=normalise)
                for r, e in zip(log_E, eps)]
        assert np.array_equal(got, want), normalise
        one = scaled.scaled_energy(log_E, eps[0], stride=3, normalise=normalise)  # one eps
        assert np.array_equal(one, [scaled.scaled_energy(r, eps[0], stride=3,
                                                         normalise=normalise) for r in log_E])


def test_windowed_null_is_one_permutation_per_window_in_order():
    log_E = np.cumsum(np.random.default_rng(1).normal(size=1001))
    a, b = np.random.default_rng(2), np.random.default_rng(2)
    got = spectra.windowed_shuffled_increment_null(log_E, 300, a)
    steps = np.diff(log_E)
    out = np.concatenate([b.permutation(steps[i:i + 300]) for i in range(0, 1000, 300)])
    assert np.array_equal(got, log_E[0] + np.concatenate(([0.0], np.cumsum(out))))
    assert a.bit_generator.state == b.bit_generator.state


# The single-disk protocol's shortcut equals its definition bit for bit: each run's
# autocorrelation cut from the transform of all runs' series.
def _ar1_series(rng, tau, n, series):
    rho = np.exp(-1.0 / tau)
    x = np.empty((n, series))
    x[0] = rng.normal(size=series)
    noise = np.sqrt(1 - rho**2) * rng.normal(size=(n, series))
    for k in range(1, n):
        x[k] = rho * x[k - 1] + noise[k]
    return x


def test_each_runs_two_timescale_fit_is_that_of_its_own_autocorrelation():
    rng = np.random.default_rng(3)
    runs, segment = [_ar1_series(rng, 12.0, 1024, 6) for _ in range(3)], 32
    lags, c = lorentzian.autocorrelation(np.concatenate(runs, axis=1))
    shared = lorentzian._two_timescale_per_run(lags, c, runs, [8.0] * 3, segment)
    for u, fit in zip(runs, shared):
        own_lags, own_c = lorentzian.autocorrelation(u, max_lag=min(len(u) // 4, 4 * segment))
        own = lorentzian.two_timescale_fit(own_lags * 8.0, own_c.mean(axis=0))
        assert np.array_equal(list(fit.values()), list(own.values()), equal_nan=True)


# ---------------------------------------------------------------- the fits through scipy


def test_noisy_lorentzian_recovers_tau_within_its_error():
    # A mean of K = 16 periodograms: P = A / (1 + (2 pi f tau)^2) times Gamma(K, 1/K) noise.
    rng = np.random.default_rng(31)
    f, K, tau = np.linspace(0, 0.5, 257), 16, 12.0
    fits = [lorentzian.fit_lorentzian(f, lorentzian.lorentzian(f, 3.0, tau)
                                      * rng.gamma(K, 1.0 / K, f.size)) for _ in range(200)]
    taus, errs = np.array([r["tau"] for r in fits]), np.array([r["tau_err"] for r in fits])
    assert abs(taus[0] - tau) < 3 * errs[0]
    assert abs(np.mean(taus) - tau) < 3 * np.std(taus) / np.sqrt(taus.size)  # no bias
    assert np.std(taus) == pytest.approx(np.mean(errs), rel=0.2)  # the error bar is right
    assert 0.55 < np.mean(np.abs(taus - tau) < errs) < 0.8  # ~68% within one error


def test_lorentzian_errors_are_curve_fits_pcov():
    from scipy.optimize import curve_fit

    rng = np.random.default_rng(32)
    f = np.linspace(0, 0.5, 300)
    P = lorentzian.lorentzian(f, 2.0, 7.0) * np.exp(0.1 * rng.normal(size=f.size))
    fit = lorentzian.fit_lorentzian(f, P)
    popt, pcov = curve_fit(lambda x, la, lt: la - np.log1p((2 * np.pi * x * np.exp(lt)) ** 2),
                           f[1:], np.log(P[1:]), p0=(0.0, 1.0))
    assert fit["tau"] == pytest.approx(np.exp(popt[1]), rel=1e-6)
    assert fit["tau_err"] == pytest.approx(np.exp(popt[1]) * np.sqrt(pcov[1, 1]), rel=1e-4)
    # Given P_err, an absolute error scale: the error does not follow the residuals.
    absolute = lorentzian.fit_lorentzian(f, P, P_err=0.2 * P)
    assert absolute["tau_err"] == pytest.approx(2 * fit["tau_err"] * 0.1
                                                / np.std(np.log(P[1:]) - popt[0]
                                                         + np.log1p((2 * np.pi * f[1:]
                                                                     * np.exp(popt[1])) ** 2),
                                                         ddof=2), rel=1e-3)


def test_one_exponential_has_a_single_reported_form():
    # Both w = 0 and w = 1 describe one exponential: it is reported with w = 0, on a bound.
    t = np.arange(0, 2000, 8.0)
    for tau in (30.0, 100.0, 400.0):
        fit = lorentzian.two_timescale_fit(t, np.exp(-t / tau))
        assert fit["slow_weight"] == 0.0 and fit["tau_fast"] == pytest.approx(tau, rel=1e-6)
        assert fit["tau_slow"] == 2.0 * fit["tau_fast"]
        assert fit["on_bound"] and not fit["slow_weight_identified"]


def test_noisy_two_exponentials_have_error_bars_and_are_identified():
    rng = np.random.default_rng(33)
    t = np.arange(0, 3000, 8.0)
    exact = 0.6 * np.exp(-t / 90.0) + 0.4 * np.exp(-t / 1100.0)
    fits = [lorentzian.two_timescale_fit(t, exact + 0.01 * rng.normal(size=t.size))
            for _ in range(100)]
    for key, want in (("slow_weight", 0.4), ("tau_slow", 1100.0), ("tau_fast", 90.0)):
        values = np.array([r[key] for r in fits])
        errs = np.array([r[f"{key}_err"] for r in fits])
        assert abs(values[0] - want) < 3 * errs[0], key
        assert np.std(values) == pytest.approx(np.mean(errs), rel=0.25), key
    assert all(r["slow_weight_identified"] for r in fits)
    # A tiny slow part lost in the same noise: not identified.
    faint = np.exp(-t / 90.0) * 0.995 + 0.005 * np.exp(-t / 300.0)
    fit = lorentzian.two_timescale_fit(t, faint + 0.01 * rng.normal(size=t.size))
    assert not fit["slow_weight_identified"]


def test_the_scenes_slow_weight_identification_rule():
    def fit(w, tf=100.0, ts=1000.0, identified=True):
        return dict(tau_fast=tf, tau_slow=ts, slow_weight=w, slow_weight_identified=identified)

    def row(fits):
        from edmd.analysis.errors import mean_and_error

        out = {}
        for key in ("tau_fast", "tau_slow", "slow_weight"):
            out[key], out[f"{key}_err"] = mean_and_error([r[key] for r in fits])
        return out

    rule = lorentzian.slow_weight_identified
    good = [fit(w) for w in (0.3, 0.35, 0.4, 0.25)]
    assert rule(row(good), good)
    scattered = [fit(w) for w in (0.0, 0.6, 0.0, 0.0)]  # one run carries it: error = mean
    assert not rule(row(scattered), scattered)
    half = [fit(0.3, identified=False)] * 2 + good[:2]  # half of the runs' own fits
    assert not rule(row(half), half) and rule(row(half + good[:1]), half + good[:1])
    close = [fit(0.3, tf, 2 * tf) for tf in (10.0, 10.0, 10.0, 370.0)]  # times unresolved
    assert not rule(row(close), close)
    failed = good[:3] + [fit(float("nan"))]
    assert not rule(row(failed), failed) and not rule({}, [])
    # One run: no standard error (NaN), the fit's own errors decide.
    one = dict(fit(0.3), tau_fast_err=5.0, tau_slow_err=50.0, slow_weight_err=0.05)
    assert np.isnan(row([one])["slow_weight_err"]) and rule(row([one]), [one])
    assert not rule(row([one]), [dict(one, slow_weight_err=0.4)])


def test_the_single_disk_protocol_identifies_a_slow_component():
    """v_x the sum of two AR(1) series, C(t) = 0.6 exp(-t / 40) + 0.4 exp(-t / 400): the
    runs' mean two-exponential fit recovers w, tau_slow and tau_fast within their errors,
    and the slow weight is identified by the runs and by the scene."""
    from scipy.signal import lfilter

    from edmd.analysis.lorentzian import single_disk_protocol

    rng = np.random.default_rng(41)
    dt, m, disks, runs, w, tf, ts = 8.0, 4096, 16, 4, 0.4, 40.0, 400.0

    def ar(tau):
        rho = np.exp(-dt / tau)
        x = rng.normal(size=(m + 2000, disks, 2))
        return lfilter([np.sqrt(1 - rho**2)], [1.0, -rho], x, axis=0)[2000:]

    traces = [dict(n_col=np.arange(m) * dt, velocities=np.sqrt(1 - w) * ar(tf)
                   + np.sqrt(w) * ar(ts), log_velocity_unit=np.zeros(m), n_disks=disks)
              for _ in range(runs)]
    energy = dict(n_col=np.arange(m) * dt, log_E=np.full((runs, m), np.log(disks)))
    d = single_disk_protocol(traces, np.zeros(runs), energy, 0, 256)
    for key, want in (("slow_weight", w), ("tau_slow", ts), ("tau_fast", tf)):
        assert abs(d[key] - want) < 3 * d[f"{key}_err"], key
    assert d["slow_weight_identified"] is True and d["slow_weight_identified_runs"] == runs
