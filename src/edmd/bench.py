"""Engine benchmarks: throughput against N and area fraction, the brute-force engine for a
ratio, and the event-queue designs against each other. Plain functions returning rows
(dicts), for the pipeline's `benchmarks` target and for interactive use.

Protocol (every function): the kernels are loaded/compiled by a small throw-away run first;
each measured simulation then runs a warm-up stretch (lattice melting, page faults) before
the timed stretch. Time is kernel time only (`Simulation.wall_time`, the compiled event loop)
and, beside it, the CPU time of the calling thread over the same stretch (the machine may be
shared, so the CPU-time rate is the steadier number). The boxes are the paper's: walls, the
tight lattice of lx = ly = sqrt(N) disks, phi solved for the requested area fraction.

Optimisation notes, round 2 (CPU-time rates, N = 256 tight phi = 1.1 walls e = 0.5, 2e6
timed collisions, old and new kernels run alternately on a loaded 2-core machine; every
kept change leaves record_pairs, log E, snapshots, traces and final positions bit-identical
at N = 256 and 4096, both area fractions, and a periodic box):
- kept: box/grid passed to predict as scalars, and one joint tree update for the two
  colliding disks (their paths are replayed up to where they meet, the rest once).
  N = 256: 2.04 -> 2.04-2.08 M/s (within noise); area fraction 0.39: 1.66 -> 1.69;
  N = 10^6: 0.37-0.38 -> 0.39-0.40 M/s (+4%).
- rejected: cell_of packing (cy << 32) | cx, to replace the division by ncx in predict
  with a shift and a mask: no measurable gain (2.04 vs 2.04 M/s, 3 pairs) and it would
  change the meaning of cell_of in existing checkpoints.
- rejected: 4-ary tournament tree (same (time, disk) order, bit-identical runs, 22 MB
  instead of 32 MB at N = 10^6, one 64-byte line per level): slower both with the numpy
  array's default 16-byte offset (N = 256: 2.10 vs 2.23 M/s; 10^6: 0.344 vs 0.385) and
  with the array aligned to 64 bytes (1.91 vs 1.99; 0.365 vs 0.379). The binary tree's
  levels have addresses known in advance (no dependent loads), so fewer levels buy little
  and the 3 matches per level cost more than the one of the binary tree.
- instruction counts: callgrind was not usable within the round: under valgrind numba's
  host-CPU detection differs, so the cached kernels are recompiled (a 20000-collision run
  took 11 minutes even with NUMBA_CPU_NAME pinned and pre-cached); no difference of two
  runs could be taken. Still 5x between N = 256 and 10^6 (target 3x): the remaining cost at
  10^6 is the cold state of each popped disk and its neighbours (stale pops: 0.40 per
  collision at 10^6 vs 0.26 at 256), not the queue.
"""

from __future__ import annotations

import csv
import hashlib
import math
import resource
import time

import numpy as np

from . import geometry
from .engine import Simulation
from .model import RunSpec

DEFAULT_N = (256, 4096, 65536, 1_000_000)
DEFAULT_AREA_FRACTIONS = (0.39, 0.72)
# Timed collisions per disk: ~0.1-1 s at small N, a few seconds at N = 10^6.
DEFAULT_COLLISIONS_PER_DISK = {256: 4000, 4096: 250, 65536: 16, 1_000_000: 2}


def lattice_phi(lx: int, ly: int, area_fraction: float) -> float:
    """phi of the tight lattice box (walls) with the given area fraction. The paper's
    phi = 1.1 at lx = ly = 16 is area fraction 0.7200."""
    spec = RunSpec(geometry="tight", lx=lx, ly=ly, phi=1.0)
    width, height = geometry.box_size(spec)
    return math.sqrt(lx * ly * math.pi / (area_fraction * width * height))


def lattice_spec(n: int, area_fraction: float, collisions: int, e: float = 0.5,
                 seed: int = 1) -> RunSpec:
    side = math.isqrt(n)
    if side * side != n:
        raise ValueError(f"N = {n}: the lattice benchmark needs a square number of disks")
    phi = lattice_phi(side, side, area_fraction)
    return RunSpec(geometry="tight", lx=side, ly=side, phi=phi, tangential_restitution=e,
                   collisions=collisions, log_energy_stride=0, seed=seed).validate()


def _per_disk(value, n):
    if isinstance(value, dict):
        return value[n] if n in value else value[min(value, key=lambda k: abs(k - n))]
    return value


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # Linux: KiB


def _warm_kernels(queue: str) -> None:
    """Load (or compile) the kernels outside any timed stretch."""
    spec = lattice_spec(16, 0.72, 200)
    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h, queue=queue)
    sim.start()
    sim.run_to(200)


def measure(n: int, area_fraction: float, collisions_per_disk: float,
            warmup_per_disk: float = 0.5, queue: str = "tree", e: float = 0.5,
            seed: int = 1) -> dict:
    """One timed simulation: warm up, then time `collisions_per_disk * n` collisions."""
    warm = max(1, int(round(warmup_per_disk * n)))
    timed = max(1, int(round(collisions_per_disk * n)))
    spec = lattice_spec(n, area_fraction, warm + timed, e=e, seed=seed)
    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h, queue=queue)
    array_mb = sum(a.nbytes for a in vars(sim).values() if isinstance(a, np.ndarray)) / 2**20
    sim.start()
    sim.run_to(warm)
    before = sim.counters()
    wall0, cpu0 = sim.wall_time, time.thread_time()
    sim.run_to(warm + timed)
    cpu = time.thread_time() - cpu0
    kernel = sim.wall_time - wall0
    after = sim.counters()
    d = {k: after[k] - before[k] for k in after}
    col = d["disk_collisions"]
    digest = hashlib.sha1(np.ascontiguousarray(sim.positions_now()).tobytes()).hexdigest()[:12]
    return {
        "N": n, "area_fraction": round(geometry.area_fraction(n, w, h), 6),
        "phi": spec.phi, "queue": queue, "collisions": col,
        "kernel_seconds": kernel, "cpu_seconds": cpu,
        "collisions_per_second": col / kernel if kernel > 0 else math.nan,
        "collisions_per_cpu_second": col / cpu if cpu > 0 else math.nan,
        "events_per_collision": d["events"] / col,
        "stale_per_collision": d["stale_predictions"] / col,
        "cell_crossings_per_collision": d["cell_crossings"] / col,
        "wall_hits_per_collision": d["wall_hits"] / col,
        "array_mb": array_mb, "peak_rss_mb": _peak_rss_mb(),
        "warmup_collisions": warm, "final_positions_sha1": digest,
    }


def engine_throughput(n_values=DEFAULT_N, area_fractions=DEFAULT_AREA_FRACTIONS,
                      collisions_per_disk=DEFAULT_COLLISIONS_PER_DISK,
                      warmup_per_disk=0.5, queue: str = "tree", e: float = 0.5,
                      seed: int = 1) -> list[dict]:
    """Collisions per second for each N and area fraction (walls, tight lattice, e = 0.5).

    `collisions_per_disk` is a number or a dict {N: number} (nearest N is used).
    `peak_rss_mb` is the process's peak resident memory so far (monotone over the rows:
    run the largest N last); `array_mb` is the exact size of the simulation's arrays."""
    _warm_kernels(queue)
    rows = []
    for n in n_values:
        for eta in area_fractions:
            rows.append(measure(n, eta, _per_disk(collisions_per_disk, n),
                                warmup_per_disk=warmup_per_disk, queue=queue, e=e, seed=seed))
    return rows


def brute_force_throughput(reference_callable, n: int = 256, collisions: int = 300,
                           area_fraction: float = 0.72, e: float = 0.5, seed: int = 1,
                           engine_collisions_per_disk: float = 2000) -> dict:
    """Time `reference_callable(positions, velocities, width, height, e, r, n_collisions)`
    (the tests' brute-force engine) from the same start as the fast engine, and the fast
    engine on that start, for the speed ratio."""
    spec = lattice_spec(n, area_fraction, collisions, e=e, seed=seed)
    pos, vel, w, h = geometry.initial_state(spec)
    cpu0, t0 = time.thread_time(), time.perf_counter()
    reference_callable(pos.copy(), vel.copy(), w, h, e, 1.0, collisions)
    seconds, cpu = time.perf_counter() - t0, time.thread_time() - cpu0
    fast = measure(n, area_fraction, engine_collisions_per_disk, warmup_per_disk=0.0, e=e,
                   seed=seed) if engine_collisions_per_disk else None
    row = {"N": n, "area_fraction": round(geometry.area_fraction(n, w, h), 6),
           "phi": spec.phi, "engine": "brute_force", "collisions": collisions,
           "seconds": seconds, "cpu_seconds": cpu,
           "collisions_per_second": collisions / seconds,
           "collisions_per_cpu_second": collisions / cpu if cpu > 0 else math.nan}
    if fast is not None:
        row["fast_collisions_per_second"] = fast["collisions_per_second"]
        row["speedup"] = fast["collisions_per_second"] / row["collisions_per_second"]
    return row


def queue_comparison(n_values=(256, 65536, 1_000_000), area_fractions=(0.72,),
                     queues=("tree", "heap"), collisions_per_disk=DEFAULT_COLLISIONS_PER_DISK,
                     warmup_per_disk=0.5, repeats: int = 2, e: float = 0.5,
                     seed: int = 1) -> list[dict]:
    """The event-queue designs on identical runs (they pop the same event sequence, so the
    trajectories agree bit for bit: compare `final_positions_sha1`). Runs are interleaved
    `repeats` times and each row keeps the repeat with the best CPU-time rate."""
    for q in queues:
        _warm_kernels(q)
    rows = []
    for n in n_values:
        for eta in area_fractions:
            best = {}
            for _ in range(repeats):
                for q in queues:
                    row = measure(n, eta, _per_disk(collisions_per_disk, n),
                                  warmup_per_disk=warmup_per_disk, queue=q, e=e, seed=seed)
                    if q not in best or (row["collisions_per_cpu_second"]
                                         > best[q]["collisions_per_cpu_second"]):
                        best[q] = row
            reference = best[queues[0]]["collisions_per_cpu_second"]
            for q in queues:
                best[q]["relative_to_" + queues[0]] = (best[q]["collisions_per_cpu_second"]
                                                       / reference)
                best[q]["repeats"] = repeats
                rows.append(best[q])
    return rows


def write_rows(rows: list[dict], path) -> None:
    """Write rows as CSV (columns: the union of the keys, in first-seen order)."""
    fields = []
    for row in rows:
        fields += [k for k in row if k not in fields]
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
