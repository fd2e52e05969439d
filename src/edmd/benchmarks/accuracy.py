"""Run time against error: how much compute buys how much accuracy, and where the engine breaks.

Three measurements of run time against error, each a pure function returning rows
(lists of dicts) that the workflow scripts write as CSV and `edmd.plots.benchmarks` draws:

- `estimator_costs`: the error bar of eps, of the spectral exponent of E~ and of the excess
  kurtosis of v~_x against CPU seconds, from independent seeds, varying the collisions per run
  and the number of runs. The estimators are the analysis library's (`edmd.analysis`).
- `engine_trajectory` / `deviation` / `horizon` / `lyapunov_fit`: the engine against an
  independent numpy re-run of the same initial state (edmd.sim.reference.reference_run) in extended precision
  (`np.longdouble`, 64-bit mantissa on x86-64: 2^-64 = 5e-20 against 2^-53 = 1e-16 for float64).
  Why longdouble: the collision arithmetic needs square roots (contact times, unit normals), so
  exact rationals cannot represent it; mpmath would run at ~10^2 events/s, too slow to reach
  the horizon of a float64 trajectory (a few thousand collisions at N = 256). Extended
  precision is 2000x more precise than float64, so its own error stays ~ 2000x (7.6 e-folds)
  below the float64 error over the whole stretch compared, which is all a reference must do.
- `stress_long` / `stress_large`: 10^8 collisions at the paper's parameters and N = 10^6.

A float64 trajectory of a chaotic billiard departs from the exact one like 1e-16 exp(lambda n);
beyond the horizon only ensemble statistics are meaningful, and `ensemble_agreement` checks
that those agree between the engine and the reference although the trajectories differ.
"""

from __future__ import annotations

import math
import resource
import time

import numpy as np

from edmd.sim import geometry
from edmd.analysis.dissipation import dissipation_rate
from edmd.analysis.pdf import excess_kurtosis, per_snapshot_normalised
from edmd.analysis.scaled import scaled_velocities
from edmd.analysis.spectra import power_spectrum, scaled_energy_segments, spectrum_slope
from edmd.sim.engine import Simulation
from edmd.sim.spec import RunSpec
from edmd.sim.runner import collect


def cpu_seconds() -> float:
    """CPU time of this process (user + system), the cost unit of every benchmark here."""
    return time.process_time()


# ============================================================================ 1. estimators
def estimator_samples(spec: RunSpec, transient: int, lengths, sample_every: int = 10,
                      segment_points: int = 1024, snapshot_every: int = 256,
                      window: str = "hann"):
    """One run of `spec` (its seed) observed for each prefix length in `lengths` after the
    transient. Returns one dict per length: CPU seconds to reach transient + length (start
    included), eps, the averaged windowed periodogram of E~ (segments of
    min(segment_points, length / sample_every) points, sampled every `sample_every`
    collisions, as the paper's Fig. 4) and the excess kurtosis of v~_x (snapshots every
    `snapshot_every` collisions, per-snapshot normalised and pooled, as Fig. 5)."""
    lengths = sorted(int(n) for n in lengths)
    total = transient + lengths[-1]
    spec = RunSpec(**{**vars(spec), "collisions": total, "log_energy_stride": 1,
                      "snapshot_every": snapshot_every, "snapshot_start": transient,
                      "trace_every": 0, "trace_disks": []}).validate()
    t0 = cpu_seconds()
    positions, velocities, width, height = geometry.initial_state(spec)
    sim = Simulation(spec, positions, velocities, width, height)
    sim.start()
    cpu = []
    for n in lengths:
        sim.run_to(transient + n)
        cpu.append(cpu_seconds() - t0)
    run = collect(sim, positions, velocities, width, height)
    out = []
    for n, c in zip(lengths, cpu):
        log_E = run.log_E[: transient + n + 1]
        eps = dissipation_rate(log_E, n_start=transient)
        points = min(segment_points, n // sample_every)
        n_seg = n // (sample_every * points)
        segments = scaled_energy_segments(log_E[transient:], eps, sample_every, points, n_seg,
                                          n0=transient)
        f, P, _ = power_spectrum(segments, dt=float(sample_every), window=window)
        snap = run.snapshots
        keep = (snap.n_col >= transient) & (snap.n_col < transient + n)
        v = scaled_velocities(snap.velocities[keep], snap.log_velocity_unit[keep],
                              snap.n_col[keep], eps)
        vx = per_snapshot_normalised(v[..., :1])[..., 0]
        out.append(dict(length=n, cpu_s=c, eps=eps, f=f, power=P, segments=n_seg,
                        points=points, kurtosis=excess_kurtosis(vx)[0],
                        kurtosis_pooled=excess_kurtosis(v[..., 0])[0],
                        snapshots=int(keep.sum())))
    return out


def spectral_slope(f, P, sample_every: int = 10, fit_bins: int = 12) -> float:
    """The pipeline's Fig. 4 slope (analysis.spectra.spectrum_slope over the same fit band);
    a k-run average has no per-frequency error here, so the bins weigh by their scatter."""
    return spectrum_slope(f, P, float(sample_every), fit_bins)[0]


def estimator_costs(samples, runs_per_estimate, rng, subsets: int = 200,
                    sample_every: int = 10, fit_bins: int = 12):
    """Error bar of each estimator from k runs, for every length and k in `runs_per_estimate`.

    samples: {seed: estimator_samples(...)} of M independent seeds. The estimate from k runs
    is the mean of the k per-run eps (or kurtosis), and for the spectrum the slope of the
    k-run averaged periodogram (the paper's protocol). Its standard deviation is measured
    over `subsets` random k-subsets of the M seeds, times the finite-population correction
    sqrt((M - 1) / (M - k)) (subsets drawn without replacement overlap). k <= M / 2.
    Cost: k times the mean CPU seconds of one run of that length.
    """
    seeds = sorted(samples)
    m = len(seeds)
    rows = []
    n_lengths = len(samples[seeds[0]])
    for li in range(n_lengths):
        per = [samples[s][li] for s in seeds]
        eps = np.array([p["eps"] for p in per])
        kurt = np.array([p["kurtosis"] for p in per])
        power = np.array([p["power"] for p in per])
        f = per[0]["f"]
        cpu = float(np.mean([p["cpu_s"] for p in per]))
        for k in runs_per_estimate:
            if not 1 <= k <= m // 2:
                raise ValueError(f"runs per estimate {k}: need 1 <= k <= M/2 = {m // 2}")
            picks = [rng.choice(m, size=k, replace=False) for _ in range(subsets)]
            fpc = math.sqrt((m - 1) / (m - k))
            est = {
                "eps": [eps[p].mean() for p in picks],
                "kurtosis": [kurt[p].mean() for p in picks],
                "slope": [spectral_slope(f, power[p].mean(axis=0), sample_every, fit_bins)
                          for p in picks],
            }
            row = dict(length=per[0]["length"], runs=k, cpu_s=k * cpu,
                       segments_per_run=per[0]["segments"], points=per[0]["points"],
                       snapshots_per_run=per[0]["snapshots"], seeds=m)
            for name, values in est.items():
                values = np.asarray(values)
                row[name] = float(values.mean())
                row[f"{name}_err"] = float(values.std(ddof=1) * fpc)
            rows.append(row)
    return rows


# ============================================================================ 2. reference
# The extended-precision re-run is edmd.sim.reference.reference_run.


def engine_trajectory(spec: RunSpec, initial, record_every: int = 1):
    """The engine's positions and velocities after every `record_every` collisions from
    `initial` = (positions, velocities, width, height), as float64 [R, N, 2] in physical
    units, with log E after every collision and the engine's wall-clock rate."""
    spec = RunSpec(**{**vars(spec), "log_energy_stride": 1, "snapshot_every": record_every,
                      "snapshot_start": 0, "trace_every": 0, "trace_disks": []}).validate()
    positions, velocities, width, height = initial
    sim = Simulation(spec, np.asarray(positions, float), np.asarray(velocities, float),
                     width, height)
    sim.start()
    sim.run_to(spec.collisions)
    v = sim.snap_vel * np.exp(sim.snap_unit)[:, None, None]
    return dict(n=sim.snap_n.copy(), x=sim.snap_pos.copy(), v=v, log_E=sim.log_e.copy(),
                counters=sim.counters())


def deviation(a, b) -> np.ndarray:
    """Largest displacement between two recorded trajectories at each record: max_i |dx_i|
    (in disk radii), computed in the wider of the two precisions."""
    dt = np.result_type(a.dtype, b.dtype)
    d = np.asarray(a, dt) - np.asarray(b, dt)
    return np.sqrt((d * d).sum(axis=-1)).max(axis=-1).astype(np.float64)


def horizon(n, dev, threshold: float = 1e-6) -> int:
    """First recorded collision count at which `dev` exceeds `threshold` (-1: never)."""
    above = np.nonzero(np.asarray(dev) > threshold)[0]
    return int(n[above[0]]) if above.size else -1


def lyapunov_fit(n, dev, lo: float = 1e-10, hi: float = 1e-4):
    """Growth rate lambda per collision of dev ~ exp(lambda n), least squares on log dev
    over the records with lo <= dev <= hi (before saturation). Returns (lambda, error,
    number of points); NaN if fewer than 3 points."""
    n, dev = np.asarray(n, float), np.asarray(dev, float)
    use = (dev >= lo) & (dev <= hi)
    if use.sum() < 3:
        return math.nan, math.nan, int(use.sum())
    coef, cov = np.polyfit(n[use], np.log(dev[use]), 1, cov=True)
    return float(coef[0]), float(math.sqrt(cov[0, 0])), int(use.sum())


def perturbed(initial, size: float, rng):
    """The initial state with every position moved by `size` in a random direction."""
    positions, velocities, width, height = initial
    angle = rng.uniform(0, 2 * np.pi, len(positions))
    shift = size * np.column_stack([np.cos(angle), np.sin(angle)])
    return positions + shift, velocities, width, height


def collision_rate(t_col, log_E, n_disks: int, start: int = 0) -> float:
    """Disk-disk collisions per disk per unit time at unit temperature T = E / N, over
    collisions start+1 .. end: nu* = (2 n / N) / integral sqrt(T(t)) dt, T piecewise constant
    between collisions (wall hits do not change E). Speed-scale free, so comparable along a
    decaying run. t_col[k]: time of collision k+1; log_E[k]: log E after k collisions."""
    t_col = np.asarray(t_col, np.float64)
    t_prev = np.concatenate(([0.0], t_col[:-1]))
    dt = (t_col - t_prev)[start:]
    temp = np.exp(np.asarray(log_E[:-1], np.float64)[start:]) / n_disks
    return 2.0 * dt.size / n_disks / float(np.sum(dt * np.sqrt(temp)))


def engine_collision_times(spec: RunSpec, initial=None):
    """Drive the engine one collision at a time (stopping inside a segment does not perturb
    the run) and return (physical time of every collision, log E after each, entry 0 the
    start). The time comes from the engine's own log-space elapsed-time bookkeeping."""
    spec = RunSpec(**{**vars(spec), "log_energy_stride": 1, "snapshot_every": 0,
                      "trace_every": 0, "trace_disks": []}).validate()
    if initial is None:
        initial = geometry.initial_state(spec)
    positions, velocities, width, height = initial
    sim = Simulation(spec, np.asarray(positions, float), np.asarray(velocities, float),
                     width, height)
    sim.start()
    times = np.empty(spec.collisions)
    for k in range(spec.collisions):
        sim.run_to(k + 1)
        times[k] = math.exp(sim.pressure()["log_elapsed_time"])
    return times, sim.log_e.copy()


# ============================================================================ 5. stress
def min_pair_distance(positions, width=None, height=None) -> float:
    """Smallest centre distance among disks (walls box; brute force below 2048 disks)."""
    x = np.asarray(positions, float)
    if len(x) < 2:
        return math.inf
    if len(x) <= 2048:
        d = x[:, None, :] - x[None, :, :]
        r2 = (d * d).sum(-1)
        np.fill_diagonal(r2, np.inf)
        return float(np.sqrt(r2.min()))
    from scipy.spatial import cKDTree

    dist, _ = cKDTree(x).query(x, k=2)
    return float(dist[:, 1].min())


def wall_clearance(positions, width, height) -> float:
    """Smallest distance from a disk centre to a wall (>= 1 - round-off without overlap)."""
    x = np.asarray(positions, float)
    return float(min(x[:, 0].min(), width - x[:, 0].max(), x[:, 1].min(),
                     height - x[:, 1].max()))


def peak_rss_mb() -> float:
    """Peak resident memory of this process (resource.getrusage maxrss, KiB on Linux)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def stress_run(spec: RunSpec, chunks: int = 100, out=None):
    """Run `spec` in `chunks` equal stretches and check laws at every stop: no overlap
    (min pair distance >= 2 (1 - 1e-9)), no disk through a wall, log E finite and equal to
    the log of the energy re-summed from the velocities (the running energy is E_0 minus the
    summed per-collision losses), and the collisions per second of each stretch (no
    degradation of the cell grid). With `out`, the run file (counters, including the
    renormalisations, in /counters) is written there. Returns (rows per stop, summary)."""
    spec.validate()
    positions, velocities, width, height = geometry.initial_state(spec)
    t0, c0 = time.perf_counter(), cpu_seconds()
    sim = Simulation(spec, positions, velocities, width, height)
    sim.start()
    setup = cpu_seconds() - c0
    rows = []
    step = max(1, spec.collisions // chunks)
    log_e0 = sim.log_energy()
    run_cpu = 0.0  # CPU time inside the event loop only (the checks below are not timed)
    while sim.step < spec.collisions:
        before_cpu, before_n = cpu_seconds(), sim.step
        sim.run_to(min(spec.collisions, sim.step + step))
        cpu = cpu_seconds()
        run_cpu += cpu - before_cpu
        x = sim.positions_now()
        log_running = sim.log_energy()
        v = sim.vel
        resummed = 0.5 * float(np.sum(v * v))  # in the current velocity unit, O(N)
        log_resummed = math.log(resummed) + 2 * sim.clock[3]
        c = sim.counters()
        rows.append(dict(
            n_col=sim.step, log_E=log_running, log_E_resummed=log_resummed,
            # In the current unit (E ~ N / 2), not of log E itself, whose float64 spacing
            # grows with |log E| (5.7e-14 at 467): the relative energy discrepancy.
            log_E_difference=math.log(sim.clock[1]) - math.log(resummed),
            eps_so_far=-(log_running - log_e0) / sim.step,
            min_pair_distance=min_pair_distance(x),
            wall_clearance=wall_clearance(x, width, height) if spec.boundary == "walls"
            else math.nan,
            renormalisations=c["renormalisations"], wall_hits=c["wall_hits"],
            collisions_per_cpu_s=(sim.step - before_n) / max(cpu - before_cpu, 1e-12),
            cpu_s=cpu - c0, wall_s=time.perf_counter() - t0, peak_rss_mb=peak_rss_mb()))
    summary = dict(
        n_disks=sim.n, collisions=sim.step, geometry=spec.geometry, phi=spec.phi,
        e=spec.tangential_restitution, area_fraction=geometry.area_fraction(sim.n, width,
                                                                            height),
        setup_cpu_s=setup, cpu_s=cpu_seconds() - c0, wall_s=time.perf_counter() - t0,
        run_cpu_s=run_cpu, collisions_per_cpu_s=sim.step / max(run_cpu, 1e-12),
        peak_rss_mb=peak_rss_mb(),
        min_pair_distance=min(r["min_pair_distance"] for r in rows),
        min_wall_clearance=min(r["wall_clearance"] for r in rows),
        max_abs_log_E_difference=max(abs(r["log_E_difference"]) for r in rows),
        log_E_finite=bool(all(math.isfinite(r["log_E"]) for r in rows)),
        log_E_final=rows[-1]["log_E"], eps=rows[-1]["eps_so_far"],
        **{k: v for k, v in sim.counters().items()})
    if out is not None:
        from edmd.sim.runfile import write_run

        write_run(out, collect(sim, positions, velocities, width, height))
    return rows, summary


def plain(row: dict) -> dict:
    """A row with numpy scalars turned into Python ones (for CSV writers that repr floats)."""
    out = {}
    for key, value in row.items():
        if isinstance(value, np.generic):
            value = value.item()
        out[key] = value
    return out


def accuracy_of_seed(spec: RunSpec, record_every: int, threshold: float, perturbation: float,
                     fit_lo: float, fit_hi: float, brute_force_collisions: int = 0):
    """Benchmark 2 for one seed of `spec` (its collisions): the engine against the
    long-double re-run of the same initial state (edmd.sim.reference.reference_run), against
    itself from a state perturbed by `perturbation`, and (brute_force_collisions > 0) the
    float64 re-run against both. Returns (row, records): the seed's horizons (first record
    where the deviation exceeds `threshold`; -2: not measured), Lyapunov rates (fit between
    fit_lo and fit_hi), CPU seconds, eps and collision rate of the engine and the reference
    over the run and its second half (where the trajectories have diverged); records: the
    deviations at every `record_every` collisions."""
    from edmd.sim.reference import reference_run

    e, r, n_disks, collisions = (spec.tangential_restitution, spec.normal_restitution,
                                 spec.disk_count, spec.collisions)
    init = geometry.initial_state(spec)
    t0 = cpu_seconds()
    ref = reference_run(*init, e, r, collisions, np.longdouble, record_every)
    ref_cpu = cpu_seconds() - t0
    t0 = cpu_seconds()
    eng = engine_trajectory(spec, init, record_every)
    eng_cpu = cpu_seconds() - t0
    pert = engine_trajectory(spec, perturbed(init, perturbation,
                                             np.random.default_rng(spec.seed)), record_every)
    dev_ref = deviation(eng["x"], ref["x"])
    dev_pert = deviation(eng["x"], pert["x"])
    row = dict(seed=spec.seed, reference_cpu_s=ref_cpu, engine_cpu_s=eng_cpu)
    dev_bf = dev_bf_eng = np.full(len(dev_ref), np.nan)
    if brute_force_collisions:
        t0 = cpu_seconds()
        bf = reference_run(*init, e, r, brute_force_collisions, np.float64, record_every)
        row["brute_force_cpu_s"] = cpu_seconds() - t0
        m = len(bf["n"])
        dev_bf, dev_bf_eng = np.full(len(dev_ref), np.nan), np.full(len(dev_ref), np.nan)
        dev_bf[:m] = deviation(bf["x"], ref["x"][:m])
        dev_bf_eng[:m] = deviation(bf["x"], eng["x"][:m])
        row["brute_force_horizon"] = horizon(bf["n"], dev_bf[:m], threshold)
        row["brute_force_vs_engine_horizon"] = horizon(bf["n"], dev_bf_eng[:m], threshold)
    else:
        row.update(brute_force_cpu_s=np.nan, brute_force_horizon=-2,
                   brute_force_vs_engine_horizon=-2)
    records = [dict(seed=spec.seed, n_col=int(eng["n"][k]), engine_vs_reference=dev_ref[k],
                    engine_vs_perturbed=dev_pert[k], brute_force_vs_reference=dev_bf[k],
                    brute_force_vs_engine=dev_bf_eng[k]) for k in range(len(dev_ref))]
    lam, lam_err, _ = lyapunov_fit(eng["n"], dev_pert, fit_lo, fit_hi)
    lam_ref, lam_ref_err, _ = lyapunov_fit(eng["n"], dev_ref, fit_lo, fit_hi)
    half = collisions // 2
    t_eng, log_e_eng = engine_collision_times(spec, init)
    ref_log_e = ref["log_E"].astype(np.float64)
    row.update(
        horizon=horizon(eng["n"], dev_ref, threshold),
        perturbed_horizon=horizon(eng["n"], dev_pert, threshold),
        lyapunov=lam, lyapunov_err=lam_err, lyapunov_vs_reference=lam_ref,
        lyapunov_vs_reference_err=lam_ref_err,
        deviation_at_half=float(dev_ref[np.searchsorted(eng["n"], half)]),
        engine_eps_second_half=dissipation_rate(log_e_eng, n_start=half),
        reference_eps_second_half=dissipation_rate(ref_log_e, n_start=half),
        engine_rate_second_half=collision_rate(t_eng, log_e_eng, n_disks, half),
        reference_rate_second_half=collision_rate(ref["t_col"], ref_log_e, n_disks, half),
        engine_eps=dissipation_rate(log_e_eng), reference_eps=dissipation_rate(ref_log_e),
        max_log_E_difference_first_1000=float(np.abs(log_e_eng[:1001] - ref_log_e[:1001]).max()),
    )
    return row, records


def accuracy_summary(runs: list[dict]) -> dict:
    """Benchmark 2, one reading: its seeds' rows (`accuracy_of_seed`, as read back from the
    table) summarised: horizons, Lyapunov rates (mean and error over seeds) and the horizon
    they predict from float64 round-off, and whether engine and reference agree on eps and
    on the collision rate (within twice their combined errors)."""
    from edmd.analysis.errors import mean_and_error

    first = runs[0]
    col = {k: np.array([r[k] for r in runs], float) for k in runs[0] if not isinstance(
        runs[0][k], str)}
    row = dict(reading=first["reading"], geometry=first["geometry"], phi=first["phi"],
               e=first["e"], n_disks=int(first["n_disks"]), seeds=len(runs),
               collisions=int(first["collisions"]), threshold=first["threshold"],
               reference_dtype=first["reference_dtype"],
               reference_eps_machine=first["reference_eps_machine"])
    h = col["horizon"]
    row.update(horizon_min=float(h.min()), horizon_median=float(np.median(h)),
               horizon_max=float(h.max()))
    for name in ("lyapunov", "lyapunov_vs_reference"):
        row[name], row[f"{name}_err"] = mean_and_error(col[name])
    # Expected horizon: float64 round-off (~1e-16 of a unit) grown to the threshold.
    row["horizon_from_lyapunov"] = math.log(first["threshold"] / 1e-16) / row["lyapunov"]
    bf = col["brute_force_horizon"][col["brute_force_horizon"] > -2]
    row["brute_force_horizon_median"] = float(np.median(bf)) if bf.size else math.nan
    bfe = col["brute_force_vs_engine_horizon"][col["brute_force_vs_engine_horizon"] > -2]
    row["brute_force_vs_engine_horizon_median"] = float(np.median(bfe)) if bfe.size else math.nan
    row["deviation_at_half_median"] = float(np.median(col["deviation_at_half"]))
    for quantity in ("eps_second_half", "rate_second_half", "eps"):
        eng, ref = col[f"engine_{quantity}"], col[f"reference_{quantity}"]
        row[f"engine_{quantity}"], row[f"engine_{quantity}_err"] = mean_and_error(eng)
        row[f"reference_{quantity}"], row[f"reference_{quantity}_err"] = mean_and_error(ref)
        diff, diff_err = mean_and_error(eng - ref)
        row[f"{quantity}_difference"], row[f"{quantity}_difference_err"] = diff, diff_err
        spread = math.hypot(row[f"engine_{quantity}_err"], row[f"reference_{quantity}_err"])
        row[f"{quantity}_agree"] = bool(abs(row[f"engine_{quantity}"]
                                            - row[f"reference_{quantity}"]) <= 2 * spread)
    row["reference_cpu_s_per_run"] = float(col["reference_cpu_s"].mean())
    row["engine_cpu_s_per_run"] = float(col["engine_cpu_s"].mean())
    return row
