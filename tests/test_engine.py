"""The engine against laws and known numbers (docs/model.md, "Checks with known answers")."""

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from edmd.sim import geometry
from edmd import simulate
from edmd.sim.spec import RunSpec
from edmd.sim.reference import brute_force

PAPER = dict(geometry="tight", phi=1.1, tangential_restitution=0.5)


def min_pair_distance(positions, width=None, height=None):
    boxsize = None if width is None else (width, height)
    tree = cKDTree(positions % boxsize if boxsize else positions, boxsize=boxsize)
    d, _ = tree.query(positions % boxsize if boxsize else positions, k=2)
    return d[:, 1].min()


def test_matches_brute_force_engine():
    """Same sequence of colliding pairs for 500 collisions, positions within 1e-9."""
    spec = RunSpec(**PAPER, collisions=500, record_pairs=True, snapshot_every=500,
                   seed=3)
    run = simulate(spec)
    pos0, vel0, w, h = geometry.initial_state(spec)
    pairs, x, v = brute_force(pos0, vel0, w, h, 0.5, 1.0, 500)
    np.testing.assert_array_equal(run.pairs, pairs)
    np.testing.assert_allclose(run.snapshots.positions[-1], x, rtol=0, atol=1e-9)
    v_engine = run.snapshots.physical_velocities()[-1]
    np.testing.assert_allclose(v_engine, v, rtol=0, atol=1e-9)


# ------------------------------------------------------------------ conservation laws
def test_elastic_energy_and_momentum():
    """e = r = 1: energy drift below 1e-12 over 1e5 collisions; in a periodic box momentum
    is conserved; with walls it changes by exactly the recorded wall impulses."""
    spec = RunSpec(**{**PAPER, "tangential_restitution": 1.0}, collisions=100_000,
                   record_pressure=True)
    run = simulate(spec)
    unit = math.exp(run.attrs["final_log_velocity_unit"])
    v = run.final_velocities * unit
    e0 = 0.5 * (run.initial_velocities ** 2).sum()
    e1 = 0.5 * (v ** 2).sum()
    assert abs(e1 / e0 - 1) < 1e-12
    assert np.ptp(run.log_E) < 1e-12
    # Momentum change = impulses of the walls (left pushes +x, right -x, ...).
    imp = run.pressure["wall_impulse"] * math.exp(run.pressure["log_velocity_unit"])
    dp = v.sum(axis=0) - run.initial_velocities.sum(axis=0)
    expected = np.array([imp[0] - imp[1], imp[2] - imp[3]])
    np.testing.assert_allclose(dp, expected, atol=1e-9 * imp.sum())

    periodic = simulate(RunSpec(**PAPER, boundary="periodic", collisions=50_000))
    pv = periodic.final_velocities * math.exp(periodic.attrs["final_log_velocity_unit"])
    assert np.abs(pv.sum(axis=0)).max() < 1e-12  # started at rest, stays at rest
    assert periodic.counters["wall_hits"] == 0


def test_renormalisation_changes_nothing():
    """Forcing a renormalisation every 37 collisions keeps the event sequence and log E."""
    base = dict(**PAPER, collisions=3000, record_pairs=True)
    a = simulate(RunSpec(**base))
    b = simulate(RunSpec(**base, segment_collisions=37))
    assert b.counters["renormalisations"] >= 3000 // 37
    np.testing.assert_array_equal(a.pairs, b.pairs)
    np.testing.assert_allclose(a.log_E, b.log_E, rtol=0, atol=1e-9)


def test_long_run_keeps_log_energy_and_no_overlap():
    """1e6 collisions at the paper's parameters: no overlap in any snapshot, log E finite
    and monotone, velocities renormalised many times without underflow."""
    spec = RunSpec(**PAPER, collisions=1_000_000, snapshot_every=20_000)
    run = simulate(spec)
    w, h = run.box_width, run.box_height
    for p in run.snapshots.positions:
        assert min_pair_distance(p) >= 2 * (1 - 1e-9)
        assert p[:, 0].min() >= 1 - 1e-9 and p[:, 0].max() <= w - 1 + 1e-9
        assert p[:, 1].min() >= 1 - 1e-9 and p[:, 1].max() <= h - 1 + 1e-9
    assert np.all(np.isfinite(run.log_E))
    assert np.all(np.diff(run.log_E) <= 1e-12)  # only tangential loss, never a gain
    assert run.log_E[-1] < -100  # E fell far below what a double can hold unscaled... in log
    assert run.counters["renormalisations"] >= 5


@pytest.mark.parametrize("search", ["block", "lists"])
def test_periodic_dense_run_keeps_no_overlap_across_the_seam(search):
    """Disks in the outermost cells of a periodic box test their neighbours' images across
    the seam (a separate code path): 2e5 elastic collisions at area fraction 0.72, no pair
    closer than 2a(1 - 1e-9) under the minimum image in any snapshot. (Elastic: with e < 1
    the periodic lattice organises into sliding rows that stop colliding.)"""
    phi = math.sqrt(math.pi / (2 * math.sqrt(3) * 0.72))
    spec = RunSpec(geometry="tight", phi=phi, boundary="periodic", tangential_restitution=1.0,
                   collisions=200_000, snapshot_every=10_000)
    from edmd.sim.engine import Simulation

    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h, search=search)  # lists: this state's choice
    assert sim.neighbour_search == search
    sim.start()
    sim.run_to(spec.collisions)
    for p in sim.snap_pos:
        assert min_pair_distance(p, w, h) >= 2 * (1 - 1e-9)


def test_overlapping_disks_that_overfill_a_cell_are_a_clear_error():
    """Five centres in one cell cannot be hard disks (cell_capacity): refused by name."""
    from edmd.sim.engine import Simulation, SimulationError

    spec = RunSpec(geometry="random", n_disks=5, area_fraction=0.05, collisions=10)
    pos = np.full((5, 2), 5.0) + 0.01 * np.arange(5)[:, None]
    vel = np.ones((5, 2))
    sim = Simulation(spec, pos, vel, 20.0, 20.0, cell_side=geometry.MIN_CELL_SIDE)
    with pytest.raises(SimulationError, match="does not fit into its cell"):
        sim.start()


def test_dilute_dissipation_rate():
    """Molecular chaos (dilute periodic gas, area fraction 0.02, N = 256): mean loss per
    collision (1 - e^2) T / 2, so eps = (1 - e^2) / (2N) (docs/model.md) within 3%.

    Measured over the first 40,000 collisions of two seeds: much later a dilute periodic
    gas with tangential dissipation organises into aligned streams (velocity correlations
    that break molecular chaos, and collisions become rare)."""
    n, e, skip = 256, 0.5, 2000
    rates = []
    for seed in (7, 8):
        spec = RunSpec(geometry="random", n_disks=n, area_fraction=0.02, boundary="periodic",
                       tangential_restitution=e, collisions=40_000, seed=seed)
        log_e = simulate(spec).log_E
        rates.append(-(log_e[-1] - log_e[skip]) / (len(log_e) - 1 - skip))
    assert abs(np.mean(rates) / ((1 - e * e) / (2 * n)) - 1) < 0.03


@pytest.mark.parametrize("eta, z_known", [(0.3, 2.063), (0.5, 4.105)])
def test_hard_disk_equation_of_state(eta, z_known):
    """Periodic elastic box: collision-virial Z = 1 + sigma sum|g_n| / (2 N T t) within 1%
    of the published hard-disk equation of state."""
    n = 256
    if eta == 0.3:
        spec = RunSpec(geometry="random", n_disks=n, area_fraction=eta, boundary="periodic",
                       tangential_restitution=1.0, collisions=100_000, seed=2)
    else:
        phi = math.sqrt(math.pi / (2 * math.sqrt(3) * eta))  # tight periodic lattice at eta
        spec = RunSpec(geometry="tight", phi=phi, boundary="periodic",
                       tangential_restitution=1.0, collisions=100_000, seed=2)
    melt = simulate(spec)  # equilibrate (the lattice melts at 0.5)
    unit = math.exp(melt.attrs["final_log_velocity_unit"])
    start = (melt.final_positions % [melt.box_width, melt.box_height],
             melt.final_velocities * unit, melt.box_width, melt.box_height)
    measure = dataclass_replace(spec, collisions=1_000_000, record_pressure=True)
    run = simulate(measure, initial=start)
    p = run.pressure
    v = run.final_velocities
    temperature = 0.5 * (v ** 2).sum() / n  # same unit as the virial and time
    z = 1 + p["collision_virial"] / (2 * n * temperature * p["elapsed_time"])
    assert abs(z / z_known - 1) < 0.01, z


def dataclass_replace(spec, **changes):
    import dataclasses

    return dataclasses.replace(spec, **changes)


# ------------------------------------------------------------------ determinism, files
def test_same_seed_same_file(tmp_path):
    import h5py

    spec = RunSpec(**PAPER, collisions=5000, snapshot_every=1000, trace_every=10,
                   trace_disks=[0, 100], record_pressure=True)
    simulate(spec, out=tmp_path / "a.h5")
    simulate(spec, out=tmp_path / "b.h5")
    with h5py.File(tmp_path / "a.h5") as fa, h5py.File(tmp_path / "b.h5") as fb:
        names = []
        fa.visit(lambda name: names.append(name) if isinstance(fa[name], h5py.Dataset) else None)
        assert "energy/log_E" in names and "snapshots/positions" in names
        for name in names:
            np.testing.assert_array_equal(fa[name][()], fb[name][()], err_msg=name)
        for key in ("spec", "seed", "phi", "geometry"):
            assert fa.attrs[key] == fb.attrs[key]


def test_run_file_layout(tmp_path):
    """The documented layout, readable with plain h5py; log_E[0] is the initial state."""
    import h5py

    spec = RunSpec(**PAPER, collisions=1000, snapshot_every=256)
    run = simulate(spec, out=tmp_path / "run.h5")
    with h5py.File(tmp_path / "run.h5") as f:
        log_e = f["energy/log_E"][()]
        assert log_e.dtype == np.float64 and log_e.shape == (1001,)
        v0 = f["initial/velocities"][()]
        assert log_e[0] == pytest.approx(math.log(0.5 * (v0 ** 2).sum()), abs=1e-13)
        assert f["snapshots/positions"].shape == (4, 256, 2)
        assert list(f["snapshots/n_col"][()]) == [0, 256, 512, 768]
        assert f.attrs["geometry"] == "tight"
        assert f.attrs["area_fraction"] == pytest.approx(0.720, abs=1e-3)
        assert f.attrs["complete"]
        # Snapshot log E agrees with the energy series and with its own velocities.
        snap_v = f["snapshots/velocities"][2] * math.exp(f["snapshots/log_velocity_unit"][2])
        assert math.log(0.5 * (snap_v ** 2).sum()) == pytest.approx(log_e[512], abs=1e-12)
    assert run.counters["disk_collisions"] == 1000


def test_checkpoint_of_another_layout_is_not_restored(tmp_path):
    """A checkpoint restores this run exactly, but one written by an engine with other
    arrays (an older layout) is refused, never half-restored, and left in place."""
    from edmd.sim.engine import Simulation
    from edmd.sim.runfile import CheckpointError, write_checkpoint

    spec = RunSpec(**PAPER, collisions=2000, segment_collisions=1000)
    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h)
    sim.start()
    sim.run_to(2000, stop_at_boundary=True)
    assert sim.step == 1000
    sim.save_checkpoint(tmp_path / "now.h5")
    restored = Simulation(spec, pos, vel, w, h)
    restored.load_checkpoint(tmp_path / "now.h5")
    sim.run_to(2000)
    restored.run_to(2000)
    np.testing.assert_array_equal(restored.positions_now(), sim.positions_now())
    fresh = Simulation(spec, pos, vel, w, h)
    old = {k: v for k, v in vars(fresh).items() if isinstance(v, np.ndarray) and k != "disks"}
    old["pos"] = pos  # the per-quantity arrays of the previous engine
    write_checkpoint(tmp_path / "old.h5", spec, old, {"wall_time": 0.0})
    before = fresh.disks.copy()
    with pytest.raises(CheckpointError, match="another engine version.*left in place"):
        fresh.load_checkpoint(tmp_path / "old.h5")
    np.testing.assert_array_equal(fresh.disks, before)
    assert (tmp_path / "old.h5").exists()


def test_cell_capacity_holds_the_densest_cells():
    """Cells narrower than 2.8a hold at most 4 centres (pigeonhole) and get 4 slots; four
    disks in the corners of one such cell fit and collide normally."""
    from edmd.sim import kernels as K
    from edmd.sim.engine import Simulation

    assert K.cell_capacity(2.07, 2.03) == 4 and K.cell_capacity(2.9, 2.1) == 6
    spec = RunSpec(geometry="random", n_disks=4, area_fraction=0.05, collisions=200,
                   count_walls=True)
    # Box 20 x 20: 9 x 9 cells 2.22 wide; four centres 2.05 apart in the corners of the
    # cell [6.67, 8.89)^2.
    pos = np.array([[6.7, 6.7], [8.75, 6.7], [6.7, 8.75], [8.75, 8.75]])
    vel = np.array([[1.0, 0.3], [-0.2, 1.0], [0.5, -1.0], [-1.0, -0.4]])
    sim = Simulation(spec, pos, vel, 20.0, 20.0, cell_side=geometry.MIN_CELL_SIDE)
    sim.start()
    assert sim.cells.shape[1] - 1 == 4 and sim.cells[:, 0].max() == 4
    sim.run_to(200)
    assert sim.counters()["disk_collisions"] > 0


# ------------------------------------------------------------------ cells sized to the density
def test_cell_side_follows_the_area_fraction():
    """One-diameter cells from area fraction 0.125 up (the paper's dense state keeps its
    grid), larger ones the more dilute the gas; a box keeps at least 3 cells a side."""
    from edmd.sim.engine import Simulation

    sides = [geometry.engine_cell_side(256, eta) for eta in (0.01, 0.02, 0.05, 0.1, 0.2)]
    assert sides == sorted(sides, reverse=True) and 6 < sides[1] < 8
    for eta in (0.13, 0.2, 0.3, 0.45, 0.72):
        assert geometry.engine_cell_side(256, eta) == geometry.MIN_CELL_SIDE
    spec = RunSpec(**PAPER, collisions=10)
    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h)
    assert sim.cell_grid == geometry.cell_grid(w, h) and sim.cell_grid[:2] == (18, 15)
    from edmd.sim import kernels as K

    # An elastic gas: cells of side phi_A^(-2/3) (strip scheme), 1.3 times that from the
    # size at which the event loop prefetches.
    assert geometry.PIPELINED_FROM_N == K.PREFETCH_FROM_N
    small, large = (geometry.engine_cell_side(n, 0.05, elastic=True)
                    for n in (K.PREFETCH_FROM_N - 1, K.PREFETCH_FROM_N))
    assert small == pytest.approx(0.05 ** (-2 / 3)) and large == pytest.approx(1.3 * small)
    dilute = RunSpec(geometry="random", n_disks=4, area_fraction=0.001, boundary="periodic")
    assert geometry.cell_grid(*geometry.box_size(dilute), 1e6)[:2] == (3, 3)


def collision_sequence(spec, cell_side=None, search=None, shell=None):
    """Pairs and physical times of the first spec.collisions collisions."""
    from edmd.sim.engine import Simulation

    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h, cell_side=cell_side, search=search, shell=shell)
    sim.start()
    times = []
    for k in range(1, spec.collisions + 1):
        sim.run_to(k)
        times.append(math.exp(sim.pressure()["log_elapsed_time"]))
    return sim.pairs, np.array(times), sim


@pytest.mark.parametrize("boundary", ["walls", "periodic"])
@pytest.mark.parametrize("eta", [0.02, 0.05])
def test_density_sized_cells_give_the_same_collisions(boundary, eta):
    """Cells several diameters wide in a dilute gas: the same colliding pairs at the same
    times (1e-9 relative) as one-diameter cells. Only round-off differs, and a hard-disk gas
    amplifies it (here ~1e-9 after 1.3-2.3 collisions per disk, as between either grid and
    a long-double run), so the runs are short."""
    spec = RunSpec(geometry="random", n_disks=256, area_fraction=eta, boundary=boundary,
                   collisions=200, record_pairs=True, seed=5)
    pairs, times, sim = collision_sequence(spec)
    assert sim.cell_grid[2] > 3.5  # cells well over one diameter are in use
    one_pairs, one_times, _ = collision_sequence(spec, geometry.MIN_CELL_SIDE)
    np.testing.assert_array_equal(pairs, one_pairs)
    np.testing.assert_allclose(times, one_times, rtol=1e-9, atol=0)


def periodic_brute_force(positions, velocities, width, height, e, n_collisions):
    """All pairs under their nine nearest images tested at every event, every disk moved
    every event; the periodic twin of edmd.sim.reference.brute_force (r = 1)."""
    x, v = positions.copy(), velocities.copy()
    box = np.array([width, height])
    iu, ju = np.triu_indices(len(x), 1)
    shifts = np.array([(a, b) for a in (-1, 0, 1) for b in (-1, 0, 1)]) * box
    pairs = []
    while len(pairs) < n_collisions:
        dr = x[iu] - x[ju]
        dr = dr - box * np.round(dr / box)
        dr = dr[None] + shifts[:, None]  # (9, pairs, 2)
        dv = v[iu] - v[ju]
        b = np.einsum("sij,ij->si", dr, dv)
        c = np.einsum("sij,sij->si", dr, dr) - 4.0
        a = np.einsum("ij,ij->i", dv, dv)
        disc = b * b - a * c
        with np.errstate(invalid="ignore", divide="ignore"):
            tp = np.where((b < 0) & (disc > 0), c / (-b + np.sqrt(np.maximum(disc, 0))), np.inf)
        k = int(np.argmin(tp.min(axis=0)))
        x = (x + v * tp[:, k].min()) % box
        i, j = iu[k], ju[k]
        d = x[j] - x[i]
        d -= box * np.round(d / box)
        n = d / np.linalg.norm(d)
        g = v[i] - v[j]
        gn = (g @ n) * n
        dvel = gn + 0.5 * (1 - e) * (g - gn)
        v[i] -= dvel
        v[j] += dvel
        pairs.append((min(i, j), max(i, j)))
    return np.array(pairs), x, v


def assert_brute_force_agrees(spec, pairs, sim):
    """The engine's colliding pairs equal the brute-force engine's (walls or periodic) from
    the same start, final positions and velocities within 1e-9."""
    pos0, vel0, w, h = geometry.initial_state(spec)
    e = spec.tangential_restitution
    if spec.boundary == "walls":
        ref_pairs, x, v = brute_force(pos0, vel0, w, h, e, 1.0, spec.collisions)
        ref_pairs = np.sort(ref_pairs, axis=1)
    else:
        ref_pairs, x, v = periodic_brute_force(pos0, vel0, w, h, e, spec.collisions)
    np.testing.assert_array_equal(pairs, ref_pairs)
    gap = sim.positions_now() - x
    if spec.boundary == "periodic":
        gap -= np.array([w, h]) * np.round(gap / [w, h])
    np.testing.assert_allclose(gap, 0.0, rtol=0, atol=1e-9)
    np.testing.assert_allclose(sim.physical_velocities(), v, rtol=0, atol=1e-9)


@pytest.mark.parametrize("boundary", ["walls", "periodic"])
def test_dilute_gas_matches_brute_force(boundary):
    """A dilute gas in the engine's large cells against the brute-force engines: the same
    pairs, final positions and velocities within 1e-9."""
    spec = RunSpec(geometry="random", n_disks=128, area_fraction=0.03, boundary=boundary,
                   tangential_restitution=0.5, collisions=100, record_pairs=True, seed=4)
    pairs, times, sim = collision_sequence(spec)
    assert sim.cell_grid[2] > 5
    assert_brute_force_agrees(spec, pairs, sim)


def test_a_dense_cluster_fits_into_large_cells():
    """A cooling gas clusters: a hexagonal cluster of touching disks inside a dilute box
    fits into the large cells (cell_capacity) and its disks collide normally."""
    from edmd.sim import kernels as K
    from edmd.sim.engine import Simulation

    rows = [(2.0 * (1 + 1e-6) * (i + 0.5 * (j % 2)), math.sqrt(3) * (1 + 1e-6) * j)
            for j in range(8) for i in range(8)]
    pos = np.array(rows) + 100.0
    width = height = 250.0
    spec = RunSpec(geometry="random", n_disks=len(pos), area_fraction=0.003, collisions=500)
    vel = np.random.default_rng(1).uniform(-0.5, 0.5, pos.shape)
    sim = Simulation(spec, pos, vel, width, height)
    cw, ch = sim.cell_grid[2:]
    assert cw > 20 and sim.cells.shape[1] - 1 == K.cell_capacity(cw, ch)
    sim.start()
    assert sim.cells[:, 0].max() > 20  # most of the cluster in one cell
    sim.run_to(500)
    assert sim.counters()["disk_collisions"] == 500


SCHEMES = [("block", None), ("strip", None), ("lists", 0.3), ("lists", 0.8)]


@pytest.mark.parametrize("search,shell", SCHEMES)
@pytest.mark.parametrize("boundary", ["walls", "periodic"])
@pytest.mark.parametrize("eta", [0.03, 0.72])
def test_every_neighbour_search_matches_brute_force(search, shell, boundary, eta):
    """Each neighbour search (geometry.neighbour_search; forced here whatever the state
    would choose) against the brute-force engines, dense and dilute, walls and periodic,
    inelastic (e = 0.5): the same colliding pairs, final positions and velocities within
    1e-9."""
    if eta > 0.5:  # the lattice: random placement cannot reach 0.72
        n_side = 12
        phi = (math.sqrt(math.pi / (2 * math.sqrt(3) * eta)) if boundary == "periodic"
               else 1.1)
        spec = RunSpec(geometry="tight", lx=n_side, ly=n_side, phi=phi, boundary=boundary,
                       tangential_restitution=0.5, collisions=400, record_pairs=True, seed=3)
    else:
        spec = RunSpec(geometry="random", n_disks=128, area_fraction=eta, boundary=boundary,
                       tangential_restitution=0.5, collisions=100, record_pairs=True, seed=4)
    pairs, times, sim = collision_sequence(spec, search=search, shell=shell)
    assert sim.neighbour_search == search or (search == "strip" and eta > 0.5)
    assert_brute_force_agrees(spec, pairs, sim)
    if search == "lists":  # no cell crossings; lists rebuilt (the thin shell at least)
        assert sim.counters()["cell_crossings"] == 0
        assert sim.counters()["list_rebuilds"] > 0 or shell > 0.5


@pytest.mark.parametrize("search,eta", [("strip", 0.05), ("lists", 0.72)])
@pytest.mark.parametrize("boundary", ["walls", "periodic"])
def test_pair_prediction_equals_two_predictions(search, eta, boundary):
    """After a collision the event loop predicts both disks in one pass
    (kernels.predict_strip_pair, predict_listed_pair): for pairs sharing a cell (the
    strip's one gathered block), in different cells and on the periodic seam, in a mixed
    state, it leaves the disks' records, event times and strip candidates bit for bit as
    two predictions do."""
    from edmd.sim import kernels as K
    from edmd.sim.engine import Simulation

    if search == "lists":
        phi = (math.sqrt(math.pi / (2 * math.sqrt(3) * eta)) if boundary == "periodic"
               else 1.1)
        spec = RunSpec(geometry="tight", lx=16, ly=16, phi=phi, boundary=boundary,
                       tangential_restitution=1.0, collisions=3000, seed=5)
    else:
        spec = RunSpec(geometry="random", n_disks=400, area_fraction=eta, boundary=boundary,
                       tangential_restitution=1.0, collisions=3000, seed=5)
    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h, search=search)
    assert sim.neighbour_search == search
    sim.start()
    sim.run_to(spec.collisions)
    t = sim.clock[K.C_TIME]
    for i in range(sim.n):  # every disk at the present time, as the loop's two are
        K.advance(sim.disks, i, t)
    geo = K.geometry_of(sim.pack(K.Space))
    d = sim.disks
    if search == "lists":
        pairs = [(i, int(sim.lists[i, 1] & K.LIST_INDEX_MASK)) for i in range(0, sim.n, 3)]
    else:
        cell = d["cy"].astype(int) * geo.ncx + d["cx"]
        pairs = [(i, j) for i in range(sim.n) for j in range(i + 1, sim.n)
                 if abs(d["cx"][i] - d["cx"][j]) <= 1 and abs(d["cy"][i] - d["cy"][j]) <= 1]
        shared = sum(cell[i] == cell[j] for i, j in pairs)
        assert shared >= 10 and len(pairs) - shared >= 10
    found = 0  # predicted collisions (not only exits)
    for i, j in pairs:
        copies = []
        for joint in (False, True):
            disks, etime = d.copy(), sim.event_times.copy()
            cand = sim.candidate.copy()
            if search == "lists" and joint:
                K.predict_listed_pair(i, j, t, disks, etime, geo, sim.lists, sim.centre)
            elif search == "lists":
                for k in (i, j):
                    K.predict_listed(k, t, disks, etime, geo, sim.lists, sim.centre)
            elif joint:
                K.predict_strip_pair(i, j, t, disks, etime, sim.cells, sim.near, geo, cand)
            else:
                for k in (i, j):
                    K.predict(k, t, disks, etime, sim.cells, sim.near, geo, cand)
            copies.append((disks.tobytes(), etime.tobytes(), cand.tobytes()))
        assert copies[0] == copies[1], (i, j)
        found += (disks["kind"][[i, j]] == K.COLLISION).sum()
    assert found >= 10


def test_fma_rounds_once():
    """kernels.fma (the lists' pair test) rounds a * b + c once: (1 + 2^-30)(1 - 2^-30) - 1
    is -2^-60 exactly, where the product rounded first gives 0."""
    from numba import njit

    from edmd.sim import kernels as K

    a, b = 1.0 + 2.0 ** -30, 1.0 - 2.0 ** -30
    assert njit(lambda a, b, c: K.fma(a, b, c))(a, b, -1.0) == -(2.0 ** -60)
    assert a * b - 1.0 == 0.0


@pytest.mark.parametrize("search", ["block", "lists"])
def test_dense_equation_of_state_with_each_neighbour_search(search):
    """Area fraction 0.68 (periodic elastic, N = 256, melted from the lattice): each search
    gives the collision-virial Z of the block search within 1% (its statistical spread
    over 1e6 collisions is ~0.3%), and both lie within 6% below Henderson's fluid
    Z = (1 + eta^2/8) / (1 - eta)^2 = 10.33, which overestimates near freezing."""
    from edmd.sim.engine import Simulation

    def z_of(search, melt=100_000, run=1_000_000):
        eta = 0.68
        phi = math.sqrt(math.pi / (2 * math.sqrt(3) * eta))
        spec = RunSpec(geometry="tight", phi=phi, boundary="periodic",
                       tangential_restitution=1.0, collisions=melt, seed=2)
        pos, vel, w, h = geometry.initial_state(spec)
        sim = Simulation(spec, pos, vel, w, h, search=search)
        sim.start()
        sim.run_to(melt)
        start = (sim.positions_now() % [w, h], sim.physical_velocities())
        sim = Simulation(dataclass_replace(spec, collisions=run), *start, w, h, search=search)
        assert sim.neighbour_search == search
        sim.start()
        sim.run_to(run)
        p, v = sim.pressure(), sim.vel
        temperature = 0.5 * (v ** 2).sum() / len(v)
        return 1 + p["collision_virial"] / (2 * len(v) * temperature * p["elapsed_time"])

    z = z_of(search)
    assert abs(z / z_of("block") - 1) < 0.01
    henderson = (1 + 0.68 ** 2 / 8) / (1 - 0.68) ** 2
    assert 0.94 < z / henderson < 1.0, z


@pytest.mark.parametrize("eta", [0.03, 0.72])
def test_checkpoint_restores_every_neighbour_search(tmp_path, eta):
    """Elastic periodic states whose search keeps state beside the disks (the strip's
    candidates at 0.03, the lists and shell centres at 0.72): resumed from a checkpoint at
    a segment boundary, the run ends bit for bit where the uninterrupted one does."""
    from edmd.sim.engine import Simulation

    if eta > 0.5:
        phi = math.sqrt(math.pi / (2 * math.sqrt(3) * eta))
        spec = RunSpec(geometry="tight", phi=phi, boundary="periodic",
                       tangential_restitution=1.0, collisions=20000, segment_collisions=7000)
    else:
        spec = RunSpec(geometry="random", n_disks=128, area_fraction=eta, boundary="periodic",
                       tangential_restitution=1.0, collisions=4000, segment_collisions=1500)
    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h)
    assert sim.neighbour_search == ("lists" if eta > 0.5 else "strip")
    sim.start()
    sim.run_to(spec.collisions, stop_at_boundary=True)
    sim.save_checkpoint(tmp_path / "now.h5")
    restored = Simulation(spec, pos, vel, w, h)
    restored.load_checkpoint(tmp_path / "now.h5")
    sim.run_to(spec.collisions)
    restored.run_to(spec.collisions)
    np.testing.assert_array_equal(restored.positions_now(), sim.positions_now())
    np.testing.assert_array_equal(restored.tally, sim.tally)
