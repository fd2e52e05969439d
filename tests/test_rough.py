"""Rough disks that rotate (docs/model.md, "Rough disks that rotate") against laws with
known answers.

The collision rule is checked pair by pair (conservation laws, the defining restitutions,
the closed-form energy loss), against its limits (smooth disks, infinite inertia = the
paper's rule), and the gas against the two-temperature kinetic theory of rough disks
(src/edmd/analysis/kinetic_theory.py; Huthmann & Zippelius, PRE 56, R6275 (1997); Luding, Huthmann,
McNamara & Zippelius, PRE 58, 3416 (1998); for disks and the Sonine corrections Santos,
Kremer & dos Santos, Phys. Fluids 23, 030604 (2011) and Megias & Santos (2023),
arXiv:2303.00057), whose d = 2 coefficients are first checked here by Monte Carlo.
"""

import math

import numpy as np
import pytest

from edmd.sim import geometry, kernels as K
from edmd import simulate
from edmd.sim.engine import Simulation
from edmd.sim.spec import RunSpec, SpecError
from edmd.analysis.kinetic_theory import TwoTemperatureTheory, eta

RNG = np.random.default_rng(12)


def one_collision(vi, vj, ui, uj, n, alpha, beta, kappa):
    """The kernel's rule on one pair: (v_i', v_j', u_i', u_j', loss, rotational gain)."""
    d = np.zeros(2, K.DISK)
    d["vx"], d["vy"] = np.array([vi, vj]).T
    spin = np.array([ui, uj], float)
    loss, gn, gain = K.collide_rough(d, spin, 0, 1, n[0], n[1], alpha, beta, kappa)
    v = np.stack([d["vx"], d["vy"]], axis=1)
    return v[0], v[1], spin[0], spin[1], loss, gain


def contact_velocity(vi, vj, ui, uj, n):
    """(g_cn, g_ct): the contact points' relative velocity, t = z x n (a = 1)."""
    t = np.array([-n[1], n[0]])
    g = np.asarray(vi) - np.asarray(vj)
    return g @ n, g @ t + ui + uj


def random_pair():
    phi = RNG.uniform(0, 2 * math.pi)
    return (RNG.normal(size=2), RNG.normal(size=2), RNG.normal(), RNG.normal(),
            np.array([math.cos(phi), math.sin(phi)]))


# ------------------------------------------------------------------ one collision
def test_collision_conserves_momenta_and_obeys_its_restitutions():
    """Linear momentum, angular momentum about the contact point (sum r x m v + I w, with
    r_i - c = -a n, r_j - c = +a n), g_cn' = -alpha g_cn, g_ct' = -beta g_ct, and the
    energy change equals m/4 (1-alpha^2) g_cn^2 + m/4 kappa/(1+kappa) (1-beta^2) g_ct^2,
    for random (alpha, beta, kappa)."""
    for _ in range(300):
        alpha, beta, kappa = RNG.uniform(0.05, 1), RNG.uniform(-1, 1), RNG.uniform(0.05, 5)
        vi, vj, ui, uj, n = random_pair()
        vi2, vj2, ui2, uj2, loss, gain = one_collision(vi, vj, ui, uj, n, alpha, beta, kappa)
        np.testing.assert_allclose(vi2 + vj2, vi + vj, atol=1e-14)

        def cross(r, p):
            return r[0] * p[1] - r[1] * p[0]

        def angular(a, b, wa, wb):  # z-component; I w = kappa m a^2 w = kappa u (a = m = 1)
            return cross(-n, a) + cross(n, b) + kappa * (wa + wb)
        assert angular(vi2, vj2, ui2, uj2) == pytest.approx(angular(vi, vj, ui, uj), abs=1e-13)
        gcn, gct = contact_velocity(vi, vj, ui, uj, n)
        gcn2, gct2 = contact_velocity(vi2, vj2, ui2, uj2, n)
        assert gcn2 == pytest.approx(-alpha * gcn, abs=1e-14)
        assert gct2 == pytest.approx(-beta * gct, abs=1e-13)

        def energy(a, b, wa, wb):
            return 0.5 * (a @ a + b @ b) + 0.5 * kappa * (wa * wa + wb * wb)
        closed = 0.25 * (1 - alpha ** 2) * gcn ** 2 + 0.25 * kappa / (1 + kappa) * (
            1 - beta ** 2) * gct ** 2
        lost = energy(vi, vj, ui, uj) - energy(vi2, vj2, ui2, uj2)
        assert lost == pytest.approx(closed, abs=1e-13)
        assert loss == pytest.approx(closed, rel=1e-14, abs=1e-15)
        assert gain == pytest.approx(0.5 * kappa * (ui2 ** 2 + uj2 ** 2 - ui ** 2 - uj ** 2),
                                     abs=1e-13)


@pytest.mark.parametrize("beta", [-1.0, 1.0])
def test_elastic_smooth_and_perfectly_rough_collisions_conserve_energy(beta):
    for _ in range(100):
        kappa = RNG.uniform(0.05, 5)
        vi, vj, ui, uj, n = random_pair()
        vi2, vj2, ui2, uj2, loss, _ = one_collision(vi, vj, ui, uj, n, 1.0, beta, kappa)
        e0 = 0.5 * (vi @ vi + vj @ vj) + 0.5 * kappa * (ui ** 2 + uj ** 2)
        e1 = 0.5 * (vi2 @ vi2 + vj2 @ vj2) + 0.5 * kappa * (ui2 ** 2 + uj2 ** 2)
        assert loss == 0.0
        assert e1 == pytest.approx(e0, rel=1e-14)


def test_maxwellian_averages_of_the_rule_give_the_d2_theory():
    """The two-temperature theory's <dE_tr>, <dE_rot> per collision, checked by Monte
    Carlo: the kernel's rule applied to Maxwellian pairs (T_tr, T_rot) weighted by the
    approach speed g.n (positive for approaching pairs), i.e. sampled as in a collision.
    Agreement within 5 standard errors of the weighted means; the d = 3 coefficients
    (normal loss (1-alpha^2)/4 per omega) or a rotational equation without the factor 2
    are off by tens of standard errors."""
    samples = 200_000
    for alpha, beta, kappa, t_rot in [(0.8, -0.5, 0.5, 0.3), (1.0, 0.5, 0.5, 1.2),
                                      (0.6, 0.9, 0.25, 0.05), (0.9, 0.0, 1.0, 0.7)]:
        theory = TwoTemperatureTheory(alpha, beta, kappa)
        t_tr = 1.0
        v = RNG.normal(scale=math.sqrt(t_tr), size=(2, samples, 2))  # m <v_x^2> = T_tr
        u = RNG.normal(scale=math.sqrt(t_rot / kappa), size=(2, samples))  # I <w^2> = T_rot
        ang = RNG.uniform(0, 2 * math.pi, samples)
        n = np.stack([np.cos(ang), np.sin(ang)], axis=1)
        vi2, vj2, ui2, uj2 = reference_rule(v[0], v[1], u[0], u[1], n, alpha, beta, kappa)
        v2, u2 = np.stack([vi2, vj2]), np.stack([ui2, uj2])
        de_tr = 0.5 * ((v2 ** 2).sum(axis=(0, 2)) - (v ** 2).sum(axis=(0, 2)))
        de_rot = 0.5 * kappa * ((u2 ** 2).sum(axis=0) - (u ** 2).sum(axis=0))
        weight = np.maximum(np.einsum("ij,ij->i", v[0] - v[1], n), 0.0)
        expected = theory.mean_changes(t_tr, t_rot)
        for values, want in zip((de_tr, de_rot), expected):
            mean = np.average(values, weights=weight)
            # Standard error of a ratio estimator sum(w x) / sum(w).
            err = math.sqrt(np.sum(weight ** 2 * (values - mean) ** 2)) / weight.sum()
            assert abs(mean - want) < 5 * err, (alpha, beta, kappa, mean, want, err)


def reference_rule(vi, vj, ui, uj, n, alpha, beta, kappa):
    """The rule vectorised over pairs (rows), written from the impulse: J = J_n n + J_t t
    on i, -J on j, J_n = -(1+alpha)/2 g_cn, J_t = -eta g_ct (m = a = 1); both spins change
    by J_t / kappa."""
    t = np.stack([-n[:, 1], n[:, 0]], axis=1)
    g = vi - vj
    g_cn = np.einsum("ij,ij->i", g, n)
    g_ct = np.einsum("ij,ij->i", g, t) + ui + uj
    j_n = -0.5 * (1 + alpha) * g_cn
    j_t = -eta(kappa, beta) * g_ct
    impulse = j_n[:, None] * n + j_t[:, None] * t
    return vi + impulse, vj - impulse, ui + j_t / kappa, uj + j_t / kappa


def test_reference_rule_is_the_kernels():
    for _ in range(50):
        alpha, beta, kappa = RNG.uniform(0.05, 1), RNG.uniform(-1, 1), RNG.uniform(0.05, 5)
        vi, vj, ui, uj, n = random_pair()
        got = one_collision(vi, vj, ui, uj, n, alpha, beta, kappa)[:4]
        want = reference_rule(vi[None], vj[None], np.array([ui]), np.array([uj]), n[None],
                              alpha, beta, kappa)
        for a, b in zip(got, want):
            np.testing.assert_allclose(a, b[0], rtol=0, atol=1e-14)


# ------------------------------------------------------------------ limits of the model
SMOOTH_GAS = dict(geometry="random", n_disks=256, area_fraction=0.2, boundary="periodic",
                  collisions=5000, record_pairs=True, seed=4)


def test_smooth_rough_disks_are_smooth_disks_bit_for_bit():
    """beta = -1 (eta = 0): no tangential impulse, so the run is the non-rotating one with
    e = 1, bit for bit (alpha < 1: the collisions' dissipation included)."""
    plain = simulate(RunSpec(**SMOOTH_GAS, normal_restitution=0.9,
                             tangential_restitution=1.0))
    rough = simulate(RunSpec(**SMOOTH_GAS, normal_restitution=0.9,
                             moment_of_inertia=0.5, roughness=-1.0))
    np.testing.assert_array_equal(rough.pairs, plain.pairs)
    np.testing.assert_array_equal(rough.final_positions, plain.final_positions)
    np.testing.assert_array_equal(rough.log_E, plain.log_E)
    assert np.all(rough.final_w == 0.0) and np.all(np.isneginf(rough.log_E_rot))


def test_smooth_rough_disks_keep_their_spin():
    """beta = -1 with spinning disks: every w is untouched (stored a*w only rescaled by the
    same power of two as the velocities), the trajectory is the smooth disks' bit for bit
    (power-of-two rescaling is exact), and E_rot stays exactly constant."""
    spec = RunSpec(**SMOOTH_GAS, moment_of_inertia=0.5, roughness=-1.0)
    plain_spec = RunSpec(**SMOOTH_GAS, tangential_restitution=1.0)
    pos, vel, w, h = geometry.initial_state(spec)
    spinning = Simulation(spec, pos, vel, w, h)
    spin0 = RNG.normal(size=spec.n_disks)
    spinning.spin[:] = spin0
    plain = Simulation(plain_spec, pos, vel, w, h)
    for sim in (spinning, plain):
        sim.start()
        sim.run_to(spec.collisions)
    np.testing.assert_array_equal(spinning.positions_now(), plain.positions_now())
    np.testing.assert_array_equal(spinning.pairs, plain.pairs)
    scale = spinning.spin / spin0
    assert np.all(scale == scale[0]) and math.log2(scale[0]).is_integer()
    e_rot0 = 0.25 * (spin0 ** 2).sum()
    assert spinning.log_rotational_energy() == pytest.approx(math.log(e_rot0), abs=1e-14)


def test_infinite_inertia_with_beta_minus_e_is_the_paper_rule():
    """kappa = 1e12, beta = -e: the paper's e = 0.5 model at its parameters (tight, phi =
    1.1, walls, N = 256). Same 1000 colliding pairs, positions agree to 1e-8: the two rules
    differ by ~1e-12 (the spins a*w ~ 1e-12 g enter g_ct; eta = (1-e)/2 (1 - 1e-12)), and
    4 collisions per disk of chaotic dynamics amplify that by far less than 1e4."""
    base = dict(geometry="tight", phi=1.1, collisions=1000, record_pairs=True)
    paper = simulate(RunSpec(**base, tangential_restitution=0.5))
    limit = simulate(RunSpec(**base, moment_of_inertia=1e12, roughness=-0.5))
    np.testing.assert_array_equal(limit.pairs, paper.pairs)
    np.testing.assert_allclose(limit.final_positions, paper.final_positions, rtol=0,
                               atol=1e-8)
    np.testing.assert_allclose(limit.log_E, paper.log_E, rtol=0, atol=1e-10)


def test_omitted_roughness_is_minus_e_and_roughness_needs_rotation():
    assert RunSpec(moment_of_inertia=0.5, tangential_restitution=0.5).roughness_used == -0.5
    with pytest.raises(SpecError, match="roughness"):
        RunSpec(roughness=0.5).validate()
    with pytest.raises(SpecError, match="roughness"):
        RunSpec(moment_of_inertia=0.5, roughness=1.5).validate()
    with pytest.raises(SpecError, match="moment_of_inertia"):
        RunSpec(moment_of_inertia=-1.0).validate()


# ------------------------------------------------------------------ energies and files
def test_translational_and_rotational_log_energies_stay_exact(tmp_path):
    """Over 3 x 10^5 collisions (log E falls by ~170, several renormalisations, E itself
    would be 1e-74), log E and log E_rot at the last step equal the logs of the energies
    summed from the final state to 1e-12; snapshots carry w, the run file log_E_rot."""
    from edmd.sim.runfile import read_run

    spec = RunSpec(geometry="tight", phi=1.1, collisions=300_000, moment_of_inertia=0.5,
                   roughness=-0.5, snapshot_every=100_000, snapshot_start=100_000)
    run = simulate(spec, out=tmp_path / "rough.h5")
    assert run.counters["renormalisations"] >= 3
    back = read_run(tmp_path / "rough.h5")
    unit = math.exp(back.attrs["final_log_velocity_unit"])
    v, u = back.final_velocities * unit, back.final_w * unit
    e_tr, e_rot = 0.5 * (v ** 2).sum(), 0.25 * (u ** 2).sum()
    assert back.log_E_rot.shape == back.log_E.shape
    assert back.log_E[-1] == pytest.approx(math.log(e_tr + e_rot), abs=1e-12)
    assert back.log_E_rot[-1] == pytest.approx(math.log(e_rot), abs=1e-12)
    assert back.log_E[-1] - back.log_E[0] < -150
    s = back.snapshots
    assert s.w.shape == (3, 256)
    u_snap = s.w[-1] * math.exp(s.log_velocity_unit[-1])
    assert math.log(0.25 * (u_snap ** 2).sum()) == pytest.approx(back.log_E_rot[s.n_col[-1]],
                                                                   abs=1e-12)
    assert back.attrs["moment_of_inertia"] == 0.5 and back.attrs["roughness"] == -0.5


def test_checkpoint_restores_the_spins(tmp_path):
    spec = RunSpec(geometry="tight", phi=1.1, collisions=4000, segment_collisions=2000,
                   moment_of_inertia=0.5, roughness=0.0)
    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h)
    sim.start()
    sim.run_to(4000, stop_at_boundary=True)
    sim.save_checkpoint(tmp_path / "now.h5")
    restored = Simulation(spec, pos, vel, w, h)
    restored.load_checkpoint(tmp_path / "now.h5")  # raises CheckpointError if refused
    np.testing.assert_array_equal(restored.spin, sim.spin)
    sim.run_to(4000)
    restored.run_to(4000)
    np.testing.assert_array_equal(restored.spin, sim.spin)
    np.testing.assert_array_equal(restored.positions_now(), sim.positions_now())


# ------------------------------------------------------------------ the cooling gas
DILUTE = dict(geometry="random", n_disks=1024, area_fraction=0.02, boundary="periodic")


def cooling_run(alpha, beta, kappa, collisions_per_disk, seed, **extra):
    spec = RunSpec(**DILUTE, normal_restitution=alpha, moment_of_inertia=kappa,
                   roughness=beta, collisions=int(collisions_per_disk * 512),
                   log_energy_stride=128, seed=seed, **extra)
    run = simulate(spec)
    e, e_rot = np.exp(run.log_E), np.exp(run.log_E_rot)
    k = np.arange(len(e)) * 128 * 2 / spec.n_disks  # collisions per disk
    return k, 2 * e_rot / (e - e_rot), np.log(e - e_rot)  # T_rot/T_tr, log E_tr


# alpha = 1 and 0.95 at beta < 0, = 0, > 0, and kappa = 1/4, 1/2, 1 (ring).
HCS_CASES = [(1.0, -0.5, 0.5), (1.0, 0.5, 0.5), (0.95, 0.0, 0.5), (0.95, -0.5, 0.5),
             (0.9, 1.0, 0.5), (1.0, -0.5, 1.0), (0.95, 0.5, 0.25)]


@pytest.mark.parametrize("alpha,beta,kappa", HCS_CASES)
def test_homogeneous_cooling_temperature_ratio(alpha, beta, kappa):
    """From w = 0, T_rot/T_tr follows the theory's relaxation and settles to its stationary
    root; the translational temperature cools at the theory's rate per collision.

    Measured over the 20 collisions per disk after the theory's transient has decayed to
    1% (4 seeds, N = 1024, area fraction 0.02). Within 8% for the ratio and 4% for the
    cooling rate: the Maxwellian closure neglects the fourth cumulants (the Sonine
    corrections to T_rot/T_tr and the cooling rate are a few percent here, Santos et al.
    2011, Megias & Santos 2023); the finite density adds velocity correlations, and for
    alpha < 1 the periodic box, 15 mean free paths wide, lets slow shear modes grow, whose
    flow energy counts in T_tr but does not feed the spins (lowering the ratio); the seeds'
    spread is 1-2%. Measured: -4.5% to +1.9% (ratio), -1.3% to +0.3% (rate)."""
    theory = TwoTemperatureTheory(alpha, beta, kappa)
    start = math.log(100) / theory.relaxation_rate
    ratios, rates, early = [], [], []
    for seed in range(1, 5):
        k, ratio, log_e_tr = cooling_run(alpha, beta, kappa, start + 20, seed)
        late = k >= start
        ratios.append(ratio[late].mean())
        rates.append(-np.polyfit(k[late], log_e_tr[late], 1)[0])
        half = np.searchsorted(k, 0.5 * start)  # mid-transient: the relaxation curve
        early.append(ratio[half] / theory.ratio_after(k[half]))
    assert np.mean(ratios) == pytest.approx(theory.ratio, rel=0.08)
    assert np.mean(rates) == pytest.approx(theory.cooling_rate, rel=0.04)
    assert np.mean(early) == pytest.approx(1.0, abs=0.1)


def test_haff_law_with_the_enskog_frequency():
    """Haff's law T_tr(t) = T0 / (1 + t/t0)^2 in physical time, t0 = 2 / (omega_0 (A - B R))
    with the Enskog collision frequency omega_0 = 2 n sigma chi sqrt(pi T0 / m), chi =
    (1 - 7 phi/16)/(1 - phi)^2 at area fraction phi = 0.05: from the end of the transient,
    over 60 collisions per disk. sqrt(T0/T) - 1 is linear in t, and its slope 1/t0 agrees
    within 4% (Sonine corrections to the cooling rate and to the collision frequency, a
    few percent; velocity correlations at phi = 0.05). Measured: 0.991."""
    alpha, beta, kappa = 0.9, 1.0, 0.5
    theory = TwoTemperatureTheory(alpha, beta, kappa)
    n_disks, phi = 1024, 0.05
    spec = RunSpec(geometry="random", n_disks=n_disks, area_fraction=phi,
                   boundary="periodic", normal_restitution=alpha, moment_of_inertia=kappa,
                   roughness=beta, collisions=40 * n_disks, log_energy_stride=0, seed=2)
    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h)
    sim.start()
    times, temps = [], []
    start = int(math.log(100) / theory.relaxation_rate) + 2
    for k in range(start, start + 61):  # k collisions per disk
        sim.run_to(k * n_disks // 2)
        e_tr = math.exp(sim.log_energy()) - math.exp(sim.log_rotational_energy())
        times.append(sim.pressure()["log_elapsed_time"])
        temps.append(e_tr / n_disks)
    t = np.exp(times) - math.exp(times[0])
    y = np.sqrt(temps[0] / np.array(temps)) - 1
    slope = np.polyfit(t, y, 1)[0]
    t0 = theory.haff_time(temps[0], n_disks / (w * h), phi)
    assert math.log(temps[0] / temps[-1]) > 3  # T_tr falls 30-fold: t reaches ~5 t0
    # Algebraic, not exponential, decay: sqrt(T0/T) - 1 is a straight line in t (an
    # exponential with the same start would bend it by a factor ~3), slope 1/t0.
    residual = np.polyval(np.polyfit(t, y, 1), t) - y
    assert np.abs(residual).max() < 0.05 * y[-1]
    assert slope * t0 == pytest.approx(1.0, rel=0.04)
