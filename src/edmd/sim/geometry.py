"""Boxes and initial states: the one place that knows the paper's lattice and its two readings.

Width (2 l_x + 1) a phi; the printed height 2 sqrt(3) (l_y - 1) a phi ("literal") is not a
tight packing at phi = 1, so the tight reading (2 + sqrt(3) (l_y - 1)) a phi ("tight") is
offered beside it (docs/model.md, "The box: two readings of its height"). Radius a = 1.
"""

from __future__ import annotations

import math

import numpy as np

from edmd.sim.spec import RunSpec, SpecError

SQRT3 = math.sqrt(3.0)


def box_size(spec: RunSpec) -> tuple[float, float]:
    """(width, height) of the box for a run description."""
    if spec.geometry == "random":
        side = math.sqrt(spec.n_disks * math.pi / spec.area_fraction)
        return side, side
    if spec.boundary == "periodic":
        # The tight lattice tiles the plane: period 2 l_x phi by sqrt(3) l_y phi.
        return 2 * spec.lx * spec.phi, SQRT3 * spec.ly * spec.phi
    width = (2 * spec.lx + 1) * spec.phi
    if spec.geometry == "tight":
        return width, (2 + SQRT3 * (spec.ly - 1)) * spec.phi
    return width, 2 * SQRT3 * (spec.ly - 1) * spec.phi


# One diameter with a hair of slack against round-off at contact: the smallest cell side
# for which a disk's possible partners are all in the 3x3 block of cells around its own.
MIN_CELL_SIDE = 2.0 * (1 + 1e-9)


def cell_grid(width: float, height: float,
              side: float = MIN_CELL_SIDE) -> tuple[int, int, float, float]:
    """(columns, rows, cell width, cell height) of a grid of cells at least `side` (and at
    least MIN_CELL_SIDE) wide over a box. The placement uses one-diameter cells; the engine
    sizes them to the density (engine_cell_side). At least 3 columns and rows where cells
    of one diameter allow it, as a periodic box needs."""
    side = max(side, MIN_CELL_SIDE)

    def count(length):
        fine = int(length / MIN_CELL_SIDE)
        return max(1, min(fine, max(3, int(length / side))))

    ncx, ncy = count(width), count(height)
    return ncx, ncy, width / ncx, height / ncy


# Cell side in a dilute gas: CELL_SIDE_FACTOR * area_fraction^(-2/3) radii, one diameter
# from area fraction 0.125 up. A homogeneous gas crosses about 1.4 / (area_fraction * side)
# cells per collision and a prediction tests about 2.9 area_fraction side^2 candidates; the
# cost of both is least near side ~ area_fraction^(-2/3). Measured (docs/performance.md,
# "Cells sized to the density"): a homogeneous gas runs fastest at factor ~0.8 (side 11-14
# at 0.02, 6-8 at 0.05), at N = 256 and 4096 alike; a dissipative gas in a large box
# clusters, and its collisions, in the clusters, want smaller cells (2-2.75 at 0.05, one
# diameter at 0.1). 0.5 keeps most of the first gain and little of the second loss.
CELL_SIDE_FACTOR = 0.5
# An elastic gas does not cluster: it stays homogeneous at every N, and with the strip
# scheme (cell crossings that search three cells, not nine) it ran fastest at factor ~1.0
# (docs/performance.md, "Cell crossings that search a strip"). Only below area fraction
# DILUTE_BELOW, so every denser state keeps its grid.
ELASTIC_CELL_SIDE_FACTOR = 1.0
# The size from which the event loop prefetches: kernels.PREFETCH_FROM_N (kept equal by a
# test; not imported, so that what uses this module does not depend on the kernels).
PIPELINED_FROM_N = 32768
# From that size an event costs its memory traffic more than its pair tests, and fewer,
# larger cells won: N = 65536 at 0.05 +13%, N = 10^6 +2% at factor 1.3 (docs/performance.md,
# "The strip's misses").
ELASTIC_CELL_SIDE_FACTOR_FAR = 1.3
DILUTE_BELOW = 0.125


def engine_cell_side(n: int, area_fraction: float, elastic: bool = False) -> float:
    """The engine's cell side for N disks at an area fraction. A homogeneous gas ran
    fastest at the same side at N = 256 and 4096 (what a large box changes is whether a
    dissipative gas clusters, which depends on e and on the run's age too; an `elastic`
    one never does); N enters only for an elastic gas large enough for the event loop's
    prefetching, where larger cells won. Larger cells mean fewer cell crossings per
    collision but more candidate pairs per prediction; trajectories do not depend on the
    choice beyond round-off."""
    if area_fraction <= 0.0:
        return MIN_CELL_SIDE
    if elastic and area_fraction < DILUTE_BELOW:
        factor = (ELASTIC_CELL_SIDE_FACTOR_FAR if n >= PIPELINED_FROM_N
                  else ELASTIC_CELL_SIDE_FACTOR)
        return max(MIN_CELL_SIDE, factor * area_fraction ** (-2.0 / 3.0))
    return max(MIN_CELL_SIDE, CELL_SIDE_FACTOR * area_fraction ** (-2.0 / 3.0))


# Neighbour lists pay in a dense elastic state (a disk rattles in its cage and rarely
# leaves its shell) below the size from which the cell scheme's prefetching wins
# (kernels.PREFETCH_FROM_N, which the list scheme does not have).
LISTS_FROM = 0.6
LISTS_BELOW_N = PIPELINED_FROM_N
# The shell radius: how far a disk moves before its list is rebuilt. 0.8 ran fastest of
# 0.3-0.95 at area fractions 0.6-0.72, N = 256 and 4096 (fewer rebuilds against more
# neighbours); the list radius is then 2a + 1.6.
LIST_SHELL = 0.8


def neighbour_search(n: int, area_fraction: float, elastic: bool = False) -> str:
    """How the engine searches a disk's possible partners, from N, the area fraction and
    whether collisions conserve energy (measured: docs/performance.md, "The neighbour
    search chosen per state"):
    - "lists": per-disk neighbour lists with a shell (kernels, "neighbour lists"), in a
      dense elastic state (area fraction >= LISTS_FROM) of fewer than LISTS_BELOW_N disks;
      a dissipative one streams and shears, leaving its shells too often;
    - "strip" below DILUTE_BELOW, where cells are wider than one diameter and most events
      are cell crossings: the 3x3 block of cells around the disk's cell, except after a
      crossing, when only the three cells it brings into the block are searched
      (kernels.predict_crossed);
    - "block", the 3x3 block at every prediction, elsewhere.
    All give the same collisions (tests/test_engine.py against the brute-force engines);
    the trajectories differ in round-off only."""
    if elastic and area_fraction >= LISTS_FROM and n < LISTS_BELOW_N:
        return "lists"
    return "strip" if 0.0 < area_fraction < DILUTE_BELOW else "block"


def lattice_positions(lx: int, ly: int, phi: float, geometry: str, height: float) -> np.ndarray:
    """Triangular lattice stretched by phi: disk i of row j at x = phi (1 + 2i + s_j)."""
    i = np.arange(lx)
    rows = []
    for j in range(ly):
        x = phi * (1 + 2 * i + (j % 2))
        if geometry == "tight":
            y = phi * (1 + SQRT3 * j)
        else:
            # The printed height would put the first and last rows on the walls: spread
            # the rows evenly instead (docs/model.md, "The initial state").
            y = (j + 0.5) * height / ly
        rows.append(np.column_stack([x, np.full(lx, y)]))
    return np.concatenate(rows).astype(np.float64)


def random_positions(n: int, width: float, height: float, rng, walls: bool,
                     max_attempts: int = 2000, block: int = 65536) -> np.ndarray:
    """Random sequential addition of non-overlapping disks (up to about area fraction 0.5).

    Memory O(N): positions and a cell grid, with the random points drawn in blocks. The
    generator then stands where one draw of the whole supply (max_attempts / 4 points per
    disk) would have left it, so the velocities drawn next do not depend on the block size.
    """
    from edmd.sim.placement import placement_grid, random_sequential_addition

    lo = 1.0 if walls else 0.0
    positions = np.zeros((n, 2))
    grid = cell_grid(width, height)
    head, nxt = placement_grid(n, grid)
    supply = n * max_attempts // 4 + 1024
    placed = drawn = 0
    while placed < n and drawn < supply:
        uniforms = rng.random((min(block, supply - drawn), 2))
        placed = random_sequential_addition(positions, width, height, grid, lo, walls,
                                            uniforms, head, nxt, placed)
        drawn += len(uniforms)
    rng.bit_generator.advance(2 * (supply - drawn))
    if placed < n:
        raise SpecError(f"area_fraction: could place only {placed} of {n} disks at random "
                        "without overlap; lower area_fraction (<= 0.45 is safe)")
    return positions


def initial_state(spec: RunSpec) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Positions, velocities (uniform in [-0.5, 0.5] from the seed), box width and height."""
    width, height = box_size(spec)
    rng = np.random.default_rng(spec.seed)
    if spec.geometry == "random":
        positions = random_positions(spec.n_disks, width, height, rng,
                                     walls=spec.boundary == "walls")
    else:
        positions = lattice_positions(spec.lx, spec.ly, spec.phi, spec.geometry, height)
        if spec.boundary == "periodic":
            positions[:, 0] %= width
    velocities = rng.uniform(-0.5, 0.5, size=positions.shape)
    if spec.boundary == "periodic":
        # Total momentum is conserved in a periodic box: start at rest so T is peculiar.
        velocities -= velocities.mean(axis=0)
    return positions, velocities, width, height


def area_fraction(n: int, width: float, height: float) -> float:
    return n * math.pi / (width * height)


def check_no_overlap(positions: np.ndarray, width: float, height: float, periodic: bool,
                     tolerance: float = 1e-9) -> None:
    """Raise a SpecError naming the first overlapping pair (or a disk outside the box)."""
    from edmd.sim.placement import first_overlap

    i, j = first_overlap(positions, width, height, cell_grid(width, height), periodic,
                         2.0 * (1.0 - tolerance))
    if i >= 0 and j >= 0:
        d = np.hypot(*(positions[i] - positions[j]))
        raise SpecError(f"initial state: disks {i} and {j} overlap (distance {d:.6g} < 2)")
    if i >= 0:
        raise SpecError(f"initial state: disk {i} at {tuple(positions[i])} is not inside the box "
                        f"[1, {width - 1:g}] x [1, {height - 1:g}]")
