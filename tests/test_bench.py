"""The benchmark functions at tiny sizes: rows have the documented keys and sane values;
the two event-queue designs give bit-identical runs."""

import math

import numpy as np
import pytest

from edmd.benchmarks import throughput as bench
from edmd.sim import geometry
from edmd import simulate
from edmd.sim.engine import Simulation
from edmd.sim.spec import RunSpec
from edmd.sim.reference import brute_force
from edmd.pipeline.files import read_table, write_csv

THROUGHPUT_KEYS = {"N", "area_fraction", "phi", "queue", "collisions", "kernel_seconds",
                   "cpu_seconds", "collisions_per_second", "collisions_per_cpu_second",
                   "events_per_collision", "stale_per_collision", "array_mb", "peak_rss_mb"}


def test_lattice_phi_matches_the_paper():
    assert bench.lattice_phi(16, 16, 0.72) == pytest.approx(1.1, rel=1e-3)
    spec = bench.lattice_spec(256, 0.39, 10)
    w, h = geometry.box_size(spec)
    assert math.isclose(geometry.area_fraction(256, w, h), 0.39, rel_tol=1e-12)


def test_engine_throughput_rows(tmp_path):
    rows = bench.engine_throughput(n_values=(64, 256), area_fractions=(0.39, 0.72),
                                   collisions_per_disk=20, warmup_per_disk=2)
    assert len(rows) == 4
    for row in rows:
        assert THROUGHPUT_KEYS <= set(row)
        assert row["collisions"] >= 20 * row["N"]
        assert row["collisions_per_second"] > 0 and row["collisions_per_cpu_second"] > 0
        assert row["events_per_collision"] >= 1 and 0 <= row["stale_per_collision"] < 5
        assert row["array_mb"] > 0 and row["peak_rss_mb"] > row["array_mb"]
        assert row["repeats"] == 2  # best of two runs
    assert {(r["N"], round(r["area_fraction"], 2)) for r in rows} == {
        (64, 0.39), (64, 0.72), (256, 0.39), (256, 0.72)}
    write_csv(tmp_path / "engine.csv", rows)
    assert len(read_table(tmp_path / "engine.csv")) == len(rows)


def test_same_state_rows_share_one_state_and_one_ratio():
    rows = bench.same_state_comparison(n_small=16, n_large=64, small_runs=3, large_repeats=2)
    small, large = rows
    assert (small["N"], small["repeats"], large["N"], large["repeats"]) == (16, 3, 64, 2)
    # Same collisions per disk from the lattice start, so the same state at both sizes.
    assert small["collisions"] / (3 * 16) == large["collisions"] / 64 == 2
    ratio = small["collisions_per_second"] / large["collisions_per_second"]
    assert small["slowdown_large_vs_small"] == large["slowdown_large_vs_small"] == ratio


def test_brute_force_throughput_row():
    row = bench.brute_force_throughput(brute_force, n=64, collisions=30,
                                       engine_collisions_per_disk=50)
    assert row["engine"] == "brute_force" and row["collisions"] == 30
    assert row["collisions_per_second"] > 0 and row["speedup"] > 1


def test_queue_comparison_rows_and_identical_runs():
    rows = bench.queue_comparison(n_values=(64,), collisions_per_disk=20, repeats=1)
    assert [r["queue"] for r in rows] == ["tree", "heap"]
    assert rows[0]["final_positions_sha1"] == rows[1]["final_positions_sha1"]
    assert rows[0]["relative_to_tree"] == 1.0 and rows[1]["relative_to_tree"] > 0


def test_heap_and_tree_pop_the_same_events():
    """Both queues order events by (time, disk index): identical pair sequences, also
    across renormalisations and with periodic boundaries."""
    for spec in (RunSpec(geometry="tight", phi=1.1, collisions=3000, record_pairs=True,
                         segment_collisions=700),
                 RunSpec(geometry="random", n_disks=100, area_fraction=0.3,
                         boundary="periodic", collisions=3000, record_pairs=True)):
        runs = []
        for queue in ("tree", "heap"):
            pos, vel, w, h = geometry.initial_state(spec)
            sim = Simulation(spec, pos, vel, w, h, queue=queue)
            sim.start()
            sim.run_to(spec.collisions)
            runs.append((sim.pairs.copy(), sim.positions_now()))
        np.testing.assert_array_equal(runs[0][0], runs[1][0])
        np.testing.assert_array_equal(runs[0][1], runs[1][1])
    # The default engine path (simulate) uses the tree.
    assert simulate(RunSpec(geometry="tight", phi=1.1, collisions=10)).counters[
        "disk_collisions"] == 10


def test_hexatic_order_tells_a_crystal_from_a_fluid():
    """|psi_6| is 1 on a perfect triangular lattice (periodic, and away from the walls of
    the tight box) and of order N^(-1/2) for disks placed at random."""
    from edmd.benchmarks.ab_worker import hexatic_order, state_spec

    spec = state_spec(256, 0.72, False, 10)
    pos, _, w, h = geometry.initial_state(spec)
    assert hexatic_order(pos, w, h, periodic=True) == pytest.approx(1.0, abs=1e-9)
    rng = np.random.default_rng(3)
    fluid = rng.uniform(0.0, 1.0, (4096, 2)) * [w * 4, h * 4]
    assert hexatic_order(fluid, w * 4, h * 4, periodic=True) < 5 / math.sqrt(4096)


def test_old_new_comparison_of_one_code_with_itself():
    """Both workers run the same code: same final positions, rates for both, the state's
    |psi_6| and a Markdown row per state."""
    import os

    import edmd

    src = os.path.dirname(os.path.dirname(os.path.abspath(edmd.__file__)))
    rows = bench.old_new_comparison(src, src, n_values=(256,), area_fractions=(0.72,),
                                    rounds=1, melt={256: 5}, timed={256: 5}, walled=False,
                                    log=lambda line: None)
    (row,) = rows
    assert row["same_final_positions"] and row["new_neighbour_search"] == "lists"
    assert row["old_best"] > 0 and row["new_best"] > 0
    assert 0.5 < row["psi6"] <= 1.0  # 10 collisions per disk leave the lattice a crystal
    assert "| 256 | 0.72 | periodic, elastic | lists" in bench.old_new_markdown(rows)
