"""The event queues against the definition of their order: the root is always the earliest
(event time, disk index), ties to the lower disk, after any sequence of updates."""

import math

import numpy as np
import pytest

from edmd.sim import kernels as K
from edmd.sim.engine import Simulation, zeros_aligned
from edmd.sim.spec import RunSpec
from edmd.sim import geometry


def lexicographic_min(etime, n):
    t = etime[:n]
    best = np.flatnonzero(t == t.min())[0]  # lowest index among the earliest
    return t[best], best


@pytest.mark.parametrize("n", [1, 2, 7, 8, 9, 64, 100, 1000])
@pytest.mark.parametrize("queue", ["tree", "heap"])
def test_root_is_the_earliest_event_with_ties_to_the_lower_disk(n, queue):
    rng = np.random.default_rng(n)
    etime = zeros_aligned(K.event_time_rows(n), np.float64)
    # Few distinct times, so ties (within a leaf group and across groups) are common.
    etime[:n] = rng.integers(0, 5, n).astype(float)
    leaf_base = K.leaf_base_for(n)
    code = K.QUEUES[queue]
    q = np.zeros(K.queue_rows(n, code), K.NODE)
    qslot = np.zeros(n, np.int64)
    K.queue_build(q, qslot, leaf_base, code, etime, n)
    assert np.all(np.isinf(etime[n:]))  # padding of the last leaf group never wins
    for step in range(400):
        assert (q[1]["time"], q[1]["disk"]) == lexicographic_min(etime, n), step
        i, j = rng.integers(0, n, 2)
        etime[i] = rng.integers(0, 5) if step % 7 else np.inf  # inf: a disk with no event
        if queue == "tree" and i != j:  # the pair update (same leaf group or not)
            etime[j] = rng.integers(0, 5)
            K.tree_update_pair(q, leaf_base, etime, i, j)
        else:
            K.queue_update(q, qslot, leaf_base, code, etime, i)


def test_disk_records_start_on_cache_lines():
    """numpy puts large arrays 16 bytes past a page boundary; one 64-byte record per cache
    line (the layout's point) needs the state arrays aligned."""
    spec = RunSpec(geometry="random", n_disks=5000, area_fraction=0.3, collisions=10)
    sim = Simulation(spec, *geometry.initial_state(spec))
    assert K.DISK.itemsize == 64
    for name in ("disks", "event_times", "cells", "tree"):
        assert getattr(sim, name).ctypes.data % 64 == 0, name


def test_large_n_pipelined_path_pops_the_same_events_as_the_heap():
    """From N = PREFETCH_FROM_N on, the tree path also reads the likely next event's
    records ahead (kernels.likely_next_two); that must change nothing but timing."""
    side = math.isqrt(K.PREFETCH_FROM_N) + 1
    spec = RunSpec(geometry="tight", lx=side, ly=side, phi=1.1, collisions=20000,
                   record_pairs=True)
    pos, vel, w, h = geometry.initial_state(spec)
    assert pos.shape[0] >= K.PREFETCH_FROM_N
    pairs = []
    for queue in ("tree", "heap"):
        sim = Simulation(spec, pos, vel, w, h, queue=queue)
        sim.start()
        sim.run_to(spec.collisions)
        pairs.append(sim.pairs.copy())
    np.testing.assert_array_equal(pairs[0], pairs[1])
