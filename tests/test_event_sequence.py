"""The event loop's event sequence, pinned. Short runs that take every kind of event
(disk-disk collisions, wall hits, cell crossings inside the box and across a periodic
seam, stale predictions, renormalisations) with the TC model, pair recording and the
observers, on the plain and the pipelined large-N path: their final states hash to the
values pinned with either queue design. A change to the order of events or to the
arithmetic of a rule changes the hash; a change to prefetching or to how the state is
passed cannot. Pinned before the loop was restructured into helpers, and again when the
pair test became fused multiply-adds (kernels.pair_time): the colliding pairs before and
after that were the same for the first 14-36 collisions per disk of the small runs and all
20000 of the large ones, until the dynamics amplified the round-off that parted them."""

import hashlib
import math

import numpy as np
import pytest

from edmd.sim import geometry
from edmd.sim import kernels as K
from edmd.sim.engine import Simulation
from edmd.sim.spec import RunSpec

LARGE_SIDE = math.isqrt(K.PREFETCH_FROM_N) + 1  # the smallest lattice on the pipelined path

CASES = {
    "walls": (RunSpec(geometry="tight", phi=1.1, collisions=20000, record_pairs=True,
                      segment_collisions=7000), "28831e542410"),
    "periodic": (RunSpec(geometry="random", n_disks=100, area_fraction=0.3,
                         boundary="periodic", collisions=20000, record_pairs=True),
                 "b92677bc3fad"),
    "tc_model": (RunSpec(geometry="tight", phi=1.1, normal_restitution=0.8,
                         tc_duration=0.1, collisions=20000, record_pairs=True),
                 "a31b0a9cffb8"),
    "observers": (RunSpec(geometry="tight", phi=1.1, collisions=5000, count_walls=True,
                          snapshot_every=500, trace_every=10, trace_disks=[0, 100],
                          segment_collisions=2000), "1de1d954fd08"),
    "pipelined": (RunSpec(geometry="tight", lx=LARGE_SIDE, ly=LARGE_SIDE, phi=1.1,
                          collisions=20000, record_pairs=True), "f54d0939af46"),
    # A dilute elastic gas on the pipelined path: the strip scheme's crossings and their
    # prefetches (first pinned with the code before the strip's cells and candidates were
    # prefetched, in the cells it had then: CELL_SIDE).
    "pipelined_strip": (RunSpec(geometry="random", n_disks=LARGE_SIDE ** 2,
                                area_fraction=0.05, boundary="periodic",
                                tangential_restitution=1.0, normal_restitution=1.0,
                                collisions=20000, record_pairs=True), "9bdd4343f57e"),
}


# Cells as when the hash was pinned (the default side has changed since).
CELL_SIDE = {"pipelined_strip": 0.05 ** (-2.0 / 3.0)}


def final_state_sha1(spec, queue, cell_side=None):
    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h, queue=queue, cell_side=cell_side)
    sim.start()
    sim.run_to(spec.collisions)
    digest = hashlib.sha1()
    # The tally's slots up to T_STALE, those it had when the hashes were pinned (the list
    # rebuilds' slot came later; the cell schemes leave it 0).
    assert sim.tally[K.T_STALE + 1:].sum() == 0
    for a in (sim.positions_now(), sim.physical_velocities(), sim.pairs,
              sim.tally[:K.T_STALE + 1],
              sim.snap_pos, sim.trace_vel, sim.clock[K.C_VIRIAL:K.C_WALL_IMPULSE + 4]):
        digest.update(np.ascontiguousarray(a).tobytes())
    return digest.hexdigest()[:12]


@pytest.mark.parametrize("queue", ["tree", "heap"])
@pytest.mark.parametrize("case", CASES)
def test_event_sequence_is_pinned(case, queue):
    spec, pinned = CASES[case]
    assert final_state_sha1(spec, queue, CELL_SIDE.get(case)) == pinned
