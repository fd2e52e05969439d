"""Numerical stress cases: each case runs correctly, checked against a law (no
overlap, energy bookkeeping, momentum), or stops with one clear sentence naming the cause.
Never a hang, never a NaN. The long cases (10^8 collisions, N = 10^6) are in the benchmark
target (`snakemake --cores 2 benchmarks`, rule bench_stress)."""

import math
import time

import numpy as np
import pytest

import edmd
from edmd.benchmarks.accuracy import min_pair_distance, wall_clearance
from edmd.sim.engine import SimulationError
from edmd.sim.spec import RunSpec, SpecError

CONTACT = 2.0 * (1.0 - 1e-9)


def one_sentence(message: str) -> bool:
    """One line, no traceback text, no second sentence after a full stop."""
    body = message.rstrip(".").replace("e.g. ", "").replace("i.e. ", "")
    return "\n" not in message and "Traceback" not in message and ". " not in body


def check_laws(run, e_conserved=False):
    """No overlap and no disk through a wall at the end and in every snapshot; log E finite
    everywhere and equal at the end to the log of the energy re-summed from the velocities."""
    w, h = run.box_width, run.box_height
    frames = [run.final_positions]
    if run.snapshots is not None:
        frames += list(run.snapshots.positions)
    for x in frames:
        assert min_pair_distance(x) >= CONTACT
        assert wall_clearance(x, w, h) >= 1.0 - 1e-9
    assert np.all(np.isfinite(run.log_E))
    v = run.final_velocities
    resummed = math.log(0.5 * np.sum(v * v)) + 2 * run.attrs["final_log_velocity_unit"]
    assert run.log_E[-1] == pytest.approx(resummed, abs=1e-9)
    if e_conserved:
        assert abs(run.log_E[-1] - run.log_E[0]) < 1e-11


def paper(**kw):
    base = dict(geometry="tight", phi=1.1, collisions=20000, snapshot_every=5000, seed=3)
    base.update(kw)
    return RunSpec(**base)


@pytest.mark.parametrize("e", [0.0, 1e-6, 1.0])
def test_tangential_restitution_extremes_run_with_bookkeeping(e):
    run = edmd.simulate(paper(tangential_restitution=e))
    assert run.counters["disk_collisions"] == 20000
    check_laws(run, e_conserved=(e == 1.0))
    eps = -(run.log_E[-1] - run.log_E[0]) / 20000
    assert (eps > 1e-5) if e < 1 else (abs(eps) < 1e-14)


def test_inelastic_collapse_is_caught_as_stalled():
    t0 = time.perf_counter()
    with pytest.raises(SimulationError) as err:
        edmd.simulate(paper(normal_restitution=0.3, collisions=10_000_000, snapshot_every=0,
                            log_energy_stride=1000))
    assert time.perf_counter() - t0 < 20
    message = str(err.value)
    assert "stalled" in message and "normal_restitution" in message
    assert "--tc-duration" in message  # the remedy, by the option that sets it
    assert one_sentence(message)


@pytest.mark.parametrize("tc", [1e-4, 1e-2])
def test_tc_model_prevents_the_collapse(tc):
    """The documented remedy: with the TC model (tc_duration > 0) the same r = 0.3 run that
    collapses above completes, without overlap, losing energy only through dissipation."""
    run = edmd.simulate(paper(normal_restitution=0.3, collisions=100_000, tc_duration=tc))
    assert run.counters["disk_collisions"] == 100_000
    check_laws(run)
    assert np.all(np.diff(run.log_E) <= 1e-12)
    assert run.log_E[-1] < run.log_E[0] - 5


def test_tight_phi_one_is_refused_naming_phi():
    with pytest.raises(SpecError) as err:
        edmd.simulate(paper(phi=1.0))
    assert str(err.value).startswith("phi = 1.0")
    assert "jammed" in str(err.value) and one_sentence(str(err.value))


@pytest.mark.parametrize("phi", [1 + 1e-9, 1 + 1e-6, 1.001, 1.01])
def test_very_dense_tight_packings_run(phi):
    run = edmd.simulate(paper(phi=phi, collisions=5000, snapshot_every=1000))
    assert run.counters["disk_collisions"] == 5000
    check_laws(run)


def test_literal_phi_one_disks_touching_walls_and_rows_run():
    spec = RunSpec(geometry="literal", phi=1.0, collisions=20000, snapshot_every=5000)
    start = edmd.sim.geometry.initial_state(spec)[0]
    assert start[:, 0].min() == 1.0  # the first disk of each even row touches the wall
    run = edmd.simulate(spec)
    check_laws(run)


def test_initial_overlap_names_the_pair():
    spec = RunSpec(collisions=10)
    pos = np.array([[3.0, 3.0], [6.0, 3.0], [7.5, 3.2], [3.0, 7.0]])
    vel = np.array([[0.1, 0.2], [-0.3, 0.1], [0.2, -0.1], [0.0, 0.3]])
    with pytest.raises(SpecError) as err:
        edmd.simulate(spec, initial=(pos, vel, 12.0, 12.0))
    message = str(err.value)
    assert "disks 1 and 2 overlap" in message and one_sentence(message)


def corner_state():
    """One disk aimed exactly at the top-right corner: both walls at the same instant."""
    pos = np.array([[5.0, 5.0]])
    vel = np.array([[0.5, 0.5]])
    return pos, vel, 10.0, 10.0


def test_disk_aimed_at_a_corner_runs_with_count_walls():
    spec = RunSpec(collisions=1000, count_walls=True, log_energy_stride=1)
    run = edmd.simulate(spec, initial=corner_state())
    assert run.counters["wall_hits"] == 1000
    assert np.all(np.abs(run.log_E - run.log_E[0]) < 1e-12)
    x, v = run.final_positions[0], run.final_velocities[0] * np.exp(
        run.attrs["final_log_velocity_unit"])
    # A corner hit reverses both components: the disk stays on the diagonal.
    assert x[0] == pytest.approx(x[1], abs=1e-9)
    assert np.abs(v) == pytest.approx([0.5, 0.5], rel=1e-12)
    assert wall_clearance(run.final_positions, 10.0, 10.0) >= 1 - 1e-9


def test_single_disk_without_count_walls_is_a_clear_error():
    spec = RunSpec(collisions=10)
    with pytest.raises(SimulationError) as err:
        edmd.simulate(spec, initial=corner_state())
    message = str(err.value)
    assert "single disk" in message and "count_walls" in message and one_sentence(message)


def test_symmetric_head_on_triple():
    """Outer disks approach the resting middle one symmetrically: two contacts at the same
    instant. Head-on (g_t = 0), so even with e = 0.5 energy is conserved; no overlap."""
    pos = np.array([[3.0, 5.0], [6.0, 5.0], [9.0, 5.0]])
    vel = np.array([[1.0, 0.0], [0.0, 0.0], [-1.0, 0.0]])
    spec = RunSpec(collisions=300, tangential_restitution=0.5, snapshot_every=3)
    run = edmd.simulate(spec, initial=(pos, vel, 12.0, 10.0))
    check_laws(run, e_conserved=True)
    assert np.all(run.snapshots.positions[..., 1] == 5.0)  # nothing leaves the line
    p = run.final_velocities.sum(axis=0)
    assert p[1] == 0.0


def test_all_velocities_zero_is_a_clear_error():
    spec = paper(collisions=100)
    pos, _, w, h = edmd.sim.geometry.initial_state(spec)
    with pytest.raises(SimulationError) as err:
        edmd.simulate(spec, initial=(pos, np.zeros_like(pos), w, h))
    message = str(err.value)
    assert "velocities are zero" in message and one_sentence(message)


@pytest.mark.parametrize("e", [1.0, 0.5])
def test_two_disks(e):
    pos = np.array([[3.0, 3.2], [8.0, 7.1]])
    vel = np.array([[0.31, 0.17], [-0.23, 0.41]])
    spec = RunSpec(collisions=2000, tangential_restitution=e, snapshot_every=100)
    run = edmd.simulate(spec, initial=(pos, vel, 11.0, 10.3))
    assert run.counters["disk_collisions"] == 2000
    check_laws(run, e_conserved=(e == 1.0))
