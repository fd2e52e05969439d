"""A simulation owns its state arrays and drives the compiled event loop segment by segment.

Between segments (never per event) Python renormalises velocities, reports progress and may
write a checkpoint. Segment boundaries depend only on the run description and the
trajectory, so a run resumed from a checkpoint taken at a boundary is bit-identical.
"""

from __future__ import annotations

import math
import time

import numpy as np

from edmd.sim import kernels as K
from edmd.sim.geometry import (MIN_CELL_SIDE, area_fraction, cell_grid, engine_cell_side,
                                LIST_SHELL, neighbour_search)
from edmd.sim.spec import RunSpec, SpecError


CACHE_LINE = 64


def zeros_aligned(shape, dtype, align: int = 2 * CACHE_LINE) -> np.ndarray:
    """np.zeros whose data start on an `align`-byte boundary. numpy's large arrays start
    16 bytes past a cache-line boundary (measured here), so every 64-byte DISK record
    would straddle two cache lines and cost two memory loads instead of one."""
    dtype = np.dtype(dtype)
    count = int(np.prod(shape))
    raw = np.zeros(count * dtype.itemsize + align, np.uint8)
    start = -raw.ctypes.data % align
    return raw[start:start + count * dtype.itemsize].view(dtype).reshape(shape)


class SimulationError(RuntimeError):
    """The dynamics cannot go on (jammed, collapsing, or nothing ever happens)."""


class Simulation:
    def __init__(self, spec: RunSpec, positions, velocities, width: float, height: float,
                 queue: str = "tree", cell_side: float | None = None,
                 search: str | None = None, shell: float | None = None):
        self.spec = spec
        n = positions.shape[0]
        self.n = n
        self.width, self.height = float(width), float(height)
        periodic = spec.boundary == "periodic"
        # The neighbour search and the cells, chosen from N and the area fraction
        # (geometry.neighbour_search, engine_cell_side) unless given (tests, benchmarks);
        # the trajectory depends on them only in round-off.
        eta = area_fraction(n, width, height)
        elastic = (spec.tangential_restitution == 1.0 and spec.normal_restitution == 1.0
                   and not spec.rotating)
        if search is None:
            search = neighbour_search(n, eta, elastic)
        if search not in ("block", "strip", "lists"):
            raise ValueError(f"search = {search!r}: must be block, strip or lists")
        self.shell = 0.0
        if search == "lists":
            self.shell = float(LIST_SHELL if shell is None else shell)
            if cell_side is None:
                cell_side = 2.0 * (1.0 + 2.0 * K.LIST_MARGIN) + 2.0 * self.shell
        if cell_side is None:
            cell_side = engine_cell_side(n, eta, elastic)
        ncx, ncy, cw, ch = cell_grid(width, height, cell_side)
        if search == "lists" and min(cw, ch) < cell_side:
            search, self.shell = "block", 0.0  # a box too small for list cells
            ncx, ncy, cw, ch = cell_grid(width, height)
        if search == "strip" and min(cw, ch) <= MIN_CELL_SIDE:
            search = "block"  # one-diameter cells: a crossing strip would gain nothing
        self.neighbour_search = search
        # Plain numbers, not arrays: checkpoints hold the arrays (save_checkpoint).
        self.cell_side = max(float(cell_side), MIN_CELL_SIDE)  # the least side asked for
        self.cell_grid = (ncx, ncy, float(cw), float(ch))  # columns, rows, cell size
        if periodic and (ncx < 3 or ncy < 3):
            raise SpecError("boundary = 'periodic' needs a box at least 6 disk radii wide "
                            f"and high (got {width:.4g} x {height:.4g})")
        rule = K.Rule(spec.tangential_restitution, spec.normal_restitution, spec.tc_duration,
                      spec.moment_of_inertia, spec.roughness_used)
        self.box = np.array([width, height, cw, ch, *rule, self.shell])  # slots: kernels.py
        if queue not in K.QUEUES:
            raise ValueError(f"queue = {queue!r}: must be one of {', '.join(K.QUEUES)}")
        self.queue = queue  # event-queue design (kernels.py); both give identical runs
        self.grid = np.array([ncx, ncy, int(periodic), int(spec.count_walls),
                              K.QUEUES[queue]], np.int64)
        self.disks = zeros_aligned(n, K.DISK)  # one record (cache line) per disk
        self.disks["x"], self.disks["y"] = np.asarray(positions, np.float64).T
        self.disks["vx"], self.disks["vy"] = np.asarray(velocities, np.float64).T
        # Rough disks: a*w per disk in the velocity unit (a = 1), outside the DISK record;
        # length 0 selects the paper's non-rotating rule in the kernels.
        self.spin = np.zeros(n if spec.rotating else 0)
        # Time of each disk's last disk-disk collision (TC model only); -inf: never.
        self.last_collision = np.full(n, -np.inf)
        self.image = np.zeros((n, 2), np.int64)
        # Strip scheme: each disk's earliest collision found (kernels.predict_crossed).
        self.candidate = zeros_aligned(n if search == "strip" else 0, K.CANDIDATE)
        # List scheme: neighbour lists and shell centres (kernels, "neighbour lists").
        listed = search == "lists"
        self.lists = zeros_aligned((n if listed else 0, 1 + K.list_capacity(self.shell)),
                                   np.uint32)
        self.centre = np.zeros((n if listed else 0, 2))
        cap = K.centre_cell_capacity(cw, ch, self.shell) if listed else K.cell_capacity(cw, ch)
        self.cells = zeros_aligned((ncx * ncy, 1 + cap), np.int32)  # [count, members...]
        self.near = np.zeros(K.near_size(cap), np.uint32)  # scratch: a prediction's candidates
        self.event_times = zeros_aligned(K.event_time_rows(n), np.float64)
        self.leaf_base = K.leaf_base_for(n)
        self.tree = zeros_aligned(K.queue_rows(n, K.QUEUES[queue]), K.NODE)  # (time, disk) rows of the queue
        # Heap row of each disk; the tree never reads it.
        self.qslot = np.zeros(n if queue == "heap" else 0, np.int64)
        self.clock = np.zeros(K.CLOCK_SIZE)
        self.tally = np.zeros(K.TALLY_SIZE, np.int64)
        # Target energy after renormalisation: mean |v|^2 = 1 per disk.
        self.target_energy = 0.5 * n
        self.wall_time = 0.0
        self.queue_ready = False
        self.segment_end = 0
        self._allocate_observers()

    # ----------------------------------------------------------------- observers
    def _allocate_observers(self):
        s, n = self.spec, self.n
        total = s.collisions
        stride = s.log_energy_stride
        self.log_e = np.full(total // stride + 1 if stride else 0, np.nan)
        n_snap = (total - s.snapshot_start) // s.snapshot_every + 1 if s.snapshot_every else 0
        self.snap_n = (s.snapshot_start + s.snapshot_every * np.arange(n_snap)).astype(np.int64)
        self.snap_pos = np.zeros((n_snap, n, 2))
        self.snap_vel = np.zeros((n_snap, n, 2))
        self.snap_unit = np.zeros(n_snap)
        self.snap_log_e = np.zeros(n_snap)
        n_tr = (total - s.trace_start) // s.trace_every + 1 if s.trace_every else 0
        self.trace_n = (s.trace_start + s.trace_every * np.arange(n_tr)).astype(np.int64)
        self.trace_disks = np.array(s.trace_disks if n_tr else [], np.int64)
        self.trace_vel = np.zeros((n_tr, len(self.trace_disks), 2))
        self.trace_unit = np.zeros(n_tr)
        self.pairs = np.zeros((total if s.record_pairs else 0, 2), np.int64)
        self.log_e_rot = np.full(len(self.log_e) if s.rotating else 0, np.nan)
        self.snap_spin = np.zeros((n_snap, n if s.rotating else 0))
        self.obs = np.array([stride, s.snapshot_every, s.snapshot_start,
                             s.trace_every, s.trace_start], np.int64)

    def pack(self, fields):
        """The kernels' named tuple `fields` (kernels.State, ...) of this simulation's
        arrays of the same names."""
        return fields(*(getattr(self, name) for name in fields._fields))

    def _observe_now(self):
        K.observe(self.tally[K.T_STEP], self.clock[K.C_TIME], self.pack(K.State),
                  self.pack(K.Space), self.clock, self.pack(K.Record))

    # ----------------------------------------------------------------- driving
    def start(self):
        """Build the cell grid, normalise and record step 0."""
        if not np.any(self.vel):
            raise SimulationError("all velocities are zero: nothing would ever happen")
        full = K.grid_build(self.pack(K.State), self.pack(K.Space))
        if full >= 0:
            raise SimulationError(f"disk {full} does not fit into its cell: more than "
                                  f"{self.cells.shape[1] - 1} disk centres in one cell means "
                                  "the disks overlap")
        if self.neighbour_search == "lists" and K.lists_build(
                self.pack(K.State), self.pack(K.Space)) != K.DONE:
            raise SimulationError("more neighbours than a list holds: the disks overlap")
        K.renormalise(self.pack(K.State), self.pack(K.Space), self.clock, self.target_energy)
        self._observe_now()

    def renormalise(self):
        K.renormalise(self.pack(K.State), self.pack(K.Space), self.clock, self.target_energy)
        self.tally[K.T_RENORM] += 1
        self.queue_ready = False

    def _rebuild_queue(self):
        K.predict_all(self.pack(K.State), self.pack(K.Space), self.pack(K.Queue), 0.0)

    @property
    def step(self) -> int:
        return int(self.tally[K.T_STEP])

    def run_to(self, n_stop: int, stop_at_boundary: bool = False):
        """Advance to step n_stop (or to the next segment boundary if `stop_at_boundary`).
        Stopping inside a segment changes nothing (the kernel resumes where it left off);
        velocities are renormalised and the queue rebuilt only at segment ends, which
        depend on the description and the trajectory alone."""
        while self.step < n_stop:
            if not self.queue_ready:
                self._rebuild_queue()
                drop = self.spec.renormalise_log_drop
                self.clock[K.C_LOG_STOP_ENERGY] = self.clock[K.C_ENERGY] * math.exp(-drop)
                seg = self.spec.segment_length
                self.segment_end = (self.step // seg + 1) * seg
                self.queue_ready = True
            t0 = time.perf_counter()
            status = K.run_segment(
                min(n_stop, self.segment_end), self.pack(K.State), self.pack(K.Space),
                self.pack(K.Queue), self.pack(K.Ledger), self.pack(K.Record))
            self.wall_time += time.perf_counter() - t0
            if status == K.LOG_DROP or self.step >= self.segment_end:
                self.renormalise()
                if stop_at_boundary:
                    return
            elif status != K.DONE:
                self._fail(status)

    def _fail(self, status):
        i, j = int(self.tally[K.T_LAST_I]), int(self.tally[K.T_LAST_J])
        where = f"after {self.step} steps, last event: disk {i} with " + (
            f"disk {j}" if j >= 0 else f"wall {('left', 'right', 'bottom', 'top')[-1 - j]}")
        if status == K.STALLED:
            raise SimulationError(
                "stalled: time stopped advancing over many consecutive events (a jammed "
                "packing, e.g. phi = 1 with the tight geometry: raise phi; or inelastic "
                "collapse with normal_restitution < 1: switch on the TC model with "
                f"--tc-duration, e.g. 1e-4, or raise normal_restitution); {where}")
        if status == K.LIST_FULL:
            raise SimulationError(
                f"disk {i} has more neighbours than its list holds: the disks overlap; "
                f"after {self.step} steps")
        if status == K.CELL_FULL:
            raise SimulationError(
                f"disk {i} does not fit into the cell it moved into: more than "
                f"{self.cells.shape[1] - 1} disk centres in one cell means the disks overlap; "
                f"after {self.step} steps")
        if status == K.NO_EVENTS:
            raise SimulationError(f"no further event is possible: every disk is at rest or "
                                  f"moves into nothing; {where}")
        elastic = (self.spec.tangential_restitution == 1.0
                   and self.spec.normal_restitution == 1.0)
        why = ("a gas so dilute that disks hardly meet: lower phi or add disks (lx, ly, "
               "n_disks)" if elastic else
               "a dilute dissipative gas whose velocities aligned into streams: lower phi, "
               "raise tangential_restitution")
        raise SimulationError(
            "no disk-disk collision in over a million events: a single disk, disks that can "
            f"never meet, or {why}; or set count_walls to count wall hits as time; {where}")

    # ----------------------------------------------------------------- checkpoints
    @property
    def at_segment_boundary(self) -> bool:
        """True right after a renormalisation: the state is then fully described by the
        arrays (the event queue is rebuilt from them), so a checkpoint is exact."""
        return not self.queue_ready

    def save_checkpoint(self, path) -> None:
        """Write every state and observer array (edmd.sim.runfile: atomic, durable, checksummed)."""
        from edmd.sim.runfile import write_checkpoint

        if not self.at_segment_boundary:
            raise RuntimeError("checkpoints are taken at segment boundaries only")
        arrays = {k: v for k, v in vars(self).items() if isinstance(v, np.ndarray)}
        write_checkpoint(path, self.spec, arrays, {"wall_time": self.wall_time})

    def load_checkpoint(self, path) -> None:
        """Restore a checkpoint of this same run description. One of another run, of
        another engine version, or a damaged one raises edmd.sim.runfile.CheckpointError and
        changes nothing."""
        from edmd.sim.runfile import read_checkpoint

        arrays = {k: v for k, v in vars(self).items() if isinstance(v, np.ndarray)}
        values = read_checkpoint(path, self.spec, arrays)
        self.wall_time = float(values["wall_time"])
        self.queue_ready = False

    # ----------------------------------------------------------------- results
    def counters(self) -> dict:
        t = self.tally
        return {"disk_collisions": int(t[K.T_DISK]), "wall_hits": int(t[K.T_WALL]),
                "cell_crossings": int(t[K.T_CELL]), "renormalisations": int(t[K.T_RENORM]),
                "events": int(t[K.T_EVENTS]), "stale_predictions": int(t[K.T_STALE]),
                "list_rebuilds": int(t[K.T_REBUILD])}

    def pressure(self) -> dict:
        c = self.clock
        elapsed = c[K.C_ELAPSED] + c[K.C_TIME]
        return {"collision_virial": float(c[K.C_VIRIAL]),
                "wall_impulse": c[K.C_WALL_IMPULSE:K.C_WALL_IMPULSE + 4].copy(),
                "elapsed_time": float(elapsed),
                "log_velocity_unit": float(c[K.C_LOG_UNIT]),
                "log_elapsed_time": float(math.log(elapsed) - c[K.C_LOG_UNIT]) if elapsed > 0
                else -math.inf}

    def positions_now(self) -> np.ndarray:
        """Unwrapped positions at the current time (state unchanged)."""
        lag = (self.clock[K.C_TIME] - self.disks["t"])[:, None]
        return self.pos + self.vel * lag + self.image * np.array([self.width, self.height])

    @property
    def pos(self) -> np.ndarray:
        """Positions at each disk's local time, (N, 2) (a copy; the state is in `disks`)."""
        return np.stack([self.disks["x"], self.disks["y"]], axis=1)

    @property
    def vel(self) -> np.ndarray:
        """Velocities in the current unit, (N, 2) (a copy)."""
        return np.stack([self.disks["vx"], self.disks["vy"]], axis=1)

    def physical_velocities(self) -> np.ndarray:
        return self.vel * math.exp(self.clock[K.C_LOG_UNIT])

    def log_energy(self) -> float:
        return math.log(self.clock[K.C_ENERGY]) + 2 * self.clock[K.C_LOG_UNIT]

    def log_rotational_energy(self) -> float:
        """log of sum I w^2 / 2 (-inf while no disk spins, or without rotation)."""
        e_rot = self.clock[K.C_ENERGY_ROT]
        return math.log(e_rot) + 2 * self.clock[K.C_LOG_UNIT] if e_rot > 0 else -math.inf

    def physical_angular_velocities(self) -> np.ndarray:
        """w of each disk (a = 1: the stored a*w in the physical unit); empty without
        rotation."""
        return self.spin * math.exp(self.clock[K.C_LOG_UNIT])
