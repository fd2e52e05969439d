"""edmd.benchmarks.accuracy: the extended-precision reference engine, the trajectory comparison, the
Lyapunov fit, the collision rate, the estimator-cost bookkeeping and the stress checker."""

import math

import numpy as np
import pytest

from edmd.benchmarks import accuracy as A
from edmd.sim import geometry
from edmd.sim.spec import RunSpec
from edmd.sim.reference import brute_force, reference_run


def small_spec(**kw):
    base = dict(geometry="tight", lx=8, ly=8, phi=1.1, collisions=600, seed=5)
    base.update(kw)
    return RunSpec(**base)


def test_reference_matches_the_plain_brute_force_engine():
    spec = small_spec()
    init = geometry.initial_state(spec)
    ref = reference_run(*init, 0.5, 1.0, 300, np.float64, record_every=300)
    pairs, x, _ = brute_force(init[0], init[1], init[2], init[3], 0.5, 1.0, 300)
    assert np.array_equal(np.sort(ref["pairs"], axis=1), np.sort(pairs, axis=1))
    assert np.abs(ref["x"][-1] - x).max() < 1e-9


def test_engine_agrees_with_longdouble_reference_before_the_horizon():
    spec = small_spec()
    init = geometry.initial_state(spec)
    ref = reference_run(*init, 0.5, 1.0, 600, np.longdouble, record_every=50)
    eng = A.engine_trajectory(spec, init, record_every=50)
    assert np.array_equal(eng["n"], ref["n"])
    dev = A.deviation(eng["x"], ref["x"])
    assert dev[0] == 0.0 and dev.max() < 1e-9
    assert A.horizon(eng["n"], dev) == -1
    assert np.abs(eng["log_E"] - ref["log_E"].astype(float)).max() < 1e-10
    # The engine's own time bookkeeping against the reference's collision times.
    t_eng, log_e = A.engine_collision_times(spec, init)
    assert np.allclose(t_eng, ref["t_col"].astype(float), rtol=1e-9)
    assert A.collision_rate(t_eng, log_e, 64) == pytest.approx(
        A.collision_rate(ref["t_col"], ref["log_E"], 64), rel=1e-9)


def test_horizon_and_lyapunov_fit_on_a_known_exponential():
    n = np.arange(0, 10000, 10)
    dev = np.minimum(1e-14 * np.exp(0.003 * n), 3.0)
    lam, err, used = A.lyapunov_fit(n, dev)
    assert lam == pytest.approx(0.003, rel=1e-9) and used > 100
    assert A.horizon(n, dev, 1e-6) == int(n[np.argmax(dev > 1e-6)])
    assert A.horizon(n, dev, 10.0) == -1
    assert math.isnan(A.lyapunov_fit(n[:2], dev[:2])[0])


def test_collision_rate_of_a_uniform_sequence():
    # Collisions every 0.5 time units at T = E/N = 4: nu* = (2 n / N) / (n * 0.5 * 2).
    n_disks, n = 10, 100
    t = 0.5 * np.arange(1, n + 1)
    log_e = np.full(n + 1, math.log(4.0 * n_disks))
    assert A.collision_rate(t, log_e, n_disks) == pytest.approx(2 * n / n_disks / (n * 1.0))
    assert A.collision_rate(t, log_e, n_disks, start=50) == pytest.approx(2 / n_disks)


def test_estimator_costs_error_of_a_mean_scales_like_one_over_sqrt_k():
    rng = np.random.default_rng(0)
    f = np.linspace(0, 0.05, 513)
    samples = {}
    for seed in range(40):
        power = np.where(f > 0, f, 1.0) ** -2.0 * rng.exponential(1.0, f.size)
        samples[seed] = [dict(length=100, cpu_s=0.01, eps=rng.normal(1e-3, 1e-4), f=f,
                              power=power, segments=1, points=1024, snapshots=4,
                              kurtosis=rng.normal(2.0, 0.5))]
    rows = A.estimator_costs(samples, [1, 4, 16], np.random.default_rng(1), subsets=400)
    err = {r["runs"]: r["eps_err"] for r in rows}
    assert err[1] == pytest.approx(1e-4, rel=0.3)
    assert err[4] == pytest.approx(err[1] / 2, rel=0.3)
    assert err[16] == pytest.approx(err[1] / 4, rel=0.35)
    assert rows[0]["cpu_s"] == pytest.approx(0.01) and rows[2]["cpu_s"] == pytest.approx(0.16)
    assert all(r["slope"] == pytest.approx(-2, abs=0.2) for r in rows)
    with pytest.raises(ValueError):
        A.estimator_costs(samples, [30], np.random.default_rng(1))


def test_estimator_samples_are_finite_and_use_the_paper_sampling():
    out = A.estimator_samples(small_spec(), 640, [1280, 10240])
    assert [o["length"] for o in out] == [1280, 10240]
    assert out[1]["points"] == 1024 and out[1]["segments"] == 1
    assert out[0]["points"] == 128 and out[0]["snapshots"] == 5
    for o in out:
        assert o["eps"] > 0 and np.isfinite(o["kurtosis"]) and o["cpu_s"] > 0
        assert np.isfinite(A.spectral_slope(o["f"], o["power"]))


def test_stress_run_checks_and_writes_counters(tmp_path):
    spec = small_spec(collisions=40000, log_energy_stride=100, segment_collisions=5000)
    rows, summary = A.stress_run(spec, chunks=8, out=tmp_path / "run.h5")
    assert len(rows) == 8 and summary["collisions"] == 40000
    assert summary["min_pair_distance"] >= 2 * (1 - 1e-9)
    assert summary["min_wall_clearance"] >= 1 - 1e-9
    assert summary["max_abs_log_E_difference"] < 1e-9 and summary["log_E_finite"]
    assert summary["renormalisations"] >= 7 and summary["peak_rss_mb"] > 10
    # The rate times the event loop only, not the checks at the stops.
    assert 0 < summary["run_cpu_s"] < summary["cpu_s"]
    assert summary["collisions_per_cpu_s"] == pytest.approx(40000 / summary["run_cpu_s"])
    from edmd.sim.runfile import read_run

    assert read_run(tmp_path / "run.h5").counters["renormalisations"] == summary[
        "renormalisations"]


def test_plain_turns_numpy_scalars_into_python():
    row = A.plain({"a": np.float64(1.5), "b": np.int64(3), "c": "x"})
    assert type(row["a"]) is float and type(row["b"]) is int and row["c"] == "x"


def test_accuracy_of_one_seed_agrees_with_the_references_before_the_horizon():
    """N = 16, 400 collisions: the engine follows the long-double re-run (deviation ~1e-15
    at first), its eps equals the reference's, and the float64 brute force agrees too."""
    spec = small_spec(lx=4, ly=4, collisions=400)
    row, records = A.accuracy_of_seed(spec, 50, 1e-6, 1e-12, 1e-10, 1e-4,
                                      brute_force_collisions=200)
    assert [r["n_col"] for r in records][:3] == [0, 50, 100] and records[-1]["n_col"] == 400
    assert records[1]["engine_vs_reference"] < 1e-10
    assert records[1]["brute_force_vs_reference"] < 1e-10
    assert np.isnan(records[-1]["brute_force_vs_reference"])  # beyond the brute force's run
    # 400 collisions stay inside the 1e-6 horizon; the deviation grows (chaos) from 1e-15.
    assert row["horizon"] == -1 and row["brute_force_horizon"] == -1
    assert row["engine_eps"] == pytest.approx(row["reference_eps"], rel=1e-8)
    assert row["max_log_E_difference_first_1000"] < 1e-7
    assert records[-1]["engine_vs_reference"] > 100 * records[2]["engine_vs_reference"]
    assert row["seed"] == 5


def test_the_accuracy_summary_of_seeds_that_agree_says_so():
    info = dict(reading="tight", geometry="tight", phi=1.1, e=0.5, n_disks=16.0,
                collisions=400.0, threshold=1e-6, perturbation=1e-12,
                reference_dtype="float128", reference_eps_machine=1e-19)
    runs = [{**info, **A.accuracy_of_seed(small_spec(lx=4, ly=4, collisions=400, seed=s), 50,
                                          1e-6, 1e-12, 1e-10, 1e-4)[0]} for s in (5, 6)]
    row = A.accuracy_summary(runs)
    assert row["seeds"] == 2 and row["horizon_max"] == -1
    assert row["eps_agree"] and row["eps_difference"] == pytest.approx(0, abs=1e-9)
    assert row["lyapunov"] > 0 and row["horizon_from_lyapunov"] > 400
    assert math.isnan(row["brute_force_horizon_median"])  # no seed ran the brute force
