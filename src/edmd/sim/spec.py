"""The run description: every parameter of one simulation, validated in one place.

A `RunSpec` is plain data. `validate()` raises `SpecError` whose message names the key, the
value given and what is allowed, so the CLI and the pipeline can print it as one line.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import math
from dataclasses import dataclass, field

GEOMETRIES = ("tight", "literal", "random")
BOUNDARIES = ("walls", "periodic")


class SpecError(ValueError):
    """A run parameter is out of its allowed range."""


# Upper bounds. Time: the engine does at best ~1e7 collisions per second on one core, so
# 1e12 steps is more than a day; a dilute box costs ~phi^2 cell crossings per collision.
# Memory: the disks, the cell grid and every recorded array live in memory until the run
# file is written (resources_needed below, checked against this machine's memory).
MAX_COLLISIONS = 10**12
MAX_PHI = 100.0
MAX_DISKS = 10**8
MAX_SEED = 2**63 - 1  # stored as a signed 64-bit HDF5 attribute
BYTES_PER_DISK = 256  # disk records, event times and queue, images, initial and final state
BYTES_PER_CELL = 36  # count and up to 8 members (int32) per cell of at least 2a x 2a


def memory_limit() -> int:
    """Bytes of physical memory of this machine (the bound for one run)."""
    import os

    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return 16 * 2**30


@dataclass
class RunSpec:
    # Box and initial state (docs/model.md, "The box" and "The initial state").
    geometry: str = "tight"  # tight | literal (the paper's lattice) | random (n_disks, area_fraction)
    lx: int = 16  # disks per row (paper: l_x)
    ly: int = 16  # rows (paper: l_y)
    phi: float = 1.1  # expansion rate of the lattice box
    n_disks: int = 256  # only for geometry = random
    area_fraction: float = 0.3  # only for geometry = random (square box)
    boundary: str = "walls"  # walls | periodic
    seed: int = 1
    # Collision rule (docs/model.md, "Particles and collisions").
    tangential_restitution: float = 0.5  # e
    normal_restitution: float = 1.0  # r
    # TC model against inelastic collapse (r < 1 only): a disk that collided less than
    # tc_duration ago (in units of a / v_rms) collides elastically. 0 = off.
    tc_duration: float = 0.0
    # Rough disks that rotate (docs/model.md, "Rough disks that rotate"): I = kappa m a^2
    # (uniform disk: 1/2), 0 = no rotation (the paper's rule). The roughness beta in [-1, 1] (-1 smooth,
    # +1 perfectly rough) replaces e; absent, beta = -e, the rule whose infinite-inertia
    # limit is the paper's.
    moment_of_inertia: float = 0.0
    roughness: float | None = None
    # Time: n_col counts disk-disk collisions, and wall hits too when count_walls.
    collisions: int = 12800
    count_walls: bool = False
    # Observers: record only what a scene needs. 0 means "do not record".
    log_energy_stride: int = 1  # /energy/log_E every this many steps (0: off)
    snapshot_every: int = 0
    snapshot_start: int = 0
    trace_every: int = 0
    trace_start: int = 0
    trace_disks: list[int] = field(default_factory=list)
    record_pressure: bool = False
    record_pairs: bool = False  # the (i, j) of every disk-disk collision, in order
    # Numerics. The segment length fixes where velocities are renormalised and checkpoints
    # may be written; it changes round-off only, never the physics.
    segment_collisions: int = 0  # 0: automatic (max(65536, 32 N))
    renormalise_log_drop: float = 40.0  # renormalise early once log E fell by this much

    # ------------------------------------------------------------------ derived
    @property
    def disk_count(self) -> int:
        return self.n_disks if self.geometry == "random" else self.lx * self.ly

    @property
    def rotating(self) -> bool:
        return self.moment_of_inertia > 0

    @property
    def roughness_used(self) -> float:
        """beta of the rough rule (given, or -e); nan without rotation."""
        if not self.rotating:
            return math.nan
        return -self.tangential_restitution if self.roughness is None else self.roughness

    @property
    def segment_length(self) -> int:
        return self.segment_collisions or max(65536, 32 * self.disk_count)

    def to_json(self) -> str:
        return json.dumps(dataclasses.asdict(self), sort_keys=True)

    def resources_needed(self) -> dict:
        """Bytes of memory a run of this description holds, by what holds them."""
        from edmd.sim.geometry import box_size

        n, total = self.disk_count, self.collisions
        width, height = box_size(self)
        need = {"disks (N)": BYTES_PER_DISK * n,
                "cell grid (box area)": BYTES_PER_CELL * (width * height / 4 + 1)}
        if self.log_energy_stride:
            need["energy log (collisions / log_energy_stride)"] = 8 * (
                total // self.log_energy_stride + 1)
        if self.snapshot_every:
            count = (total - self.snapshot_start) // self.snapshot_every + 1
            need["snapshots (N x collisions / snapshot_every)"] = count * (32 * n + 16)
        if self.trace_every:
            count = (total - self.trace_start) // self.trace_every + 1
            need["traces (trace_disks x collisions / trace_every)"] = count * (
                16 * len(self.trace_disks) + 8)
        if self.record_pairs:
            need["collision pairs (record_pairs)"] = 16 * total
        return need

    def check_resources(self, limit: int | None = None) -> None:
        """SpecError when the run would not fit into memory, naming what takes it."""
        limit = memory_limit() if limit is None else limit
        need = self.resources_needed()
        total = sum(need.values())
        if total > limit:
            biggest = max(need, key=need.get)
            raise SpecError(f"this run needs about {total / 2**30:.3g} GB of memory, mostly "
                            f"for the {biggest}: {need[biggest] / 2**30:.3g} GB, more than the "
                            f"{limit / 2**30:.3g} GB of this machine; shorten the run or "
                            "record less")

    def command_line(self, out) -> str:
        """The `edmd simulate` command that writes this run to `out` (non-default options)."""
        import shlex

        words = ["edmd", "simulate"]
        for f in dataclasses.fields(self):
            value, default = getattr(self, f.name), getattr(RunSpec(), f.name)
            option = "--" + f.name.replace("_", "-")
            if value == default:
                continue
            if isinstance(value, bool):
                words.append(option if value else "--no-" + option[2:])
            elif isinstance(value, list):
                words += [option, *map(str, value)]
            else:
                words += [option, str(value)]
        return shlex.join(words + ["--out", str(out)])

    @classmethod
    def from_dict(cls, values: dict) -> "RunSpec":
        names = [f.name for f in dataclasses.fields(cls)]
        for key in values:
            if key not in names:
                near = difflib.get_close_matches(key, names, n=1)
                hint = f" (did you mean '{near[0]}'?)" if near else ""
                raise SpecError(f"unknown run parameter '{key}'{hint}")
        spec = cls(**values)
        spec.validate()
        return spec

    # --------------------------------------------------------------- validation
    def validate(self) -> "RunSpec":
        def fail(key, allowed):
            raise SpecError(f"{key} = {getattr(self, key)!r}: must be {allowed}")

        if self.geometry not in GEOMETRIES:
            fail("geometry", " or ".join(GEOMETRIES))
        if self.boundary not in BOUNDARIES:
            fail("boundary", " or ".join(BOUNDARIES))
        for key in ("tangential_restitution", "normal_restitution"):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and 0.0 <= value <= 1.0):
                fail(key, "a number in [0, 1]")
        if not (isinstance(self.tc_duration, (int, float)) and 0.0 <= self.tc_duration < 1e3):
            fail("tc_duration", "a number in [0, 1000) (units of a / v_rms; 0 = off)")
        if not (isinstance(self.moment_of_inertia, (int, float))
                and 0.0 <= self.moment_of_inertia <= 1e15):
            fail("moment_of_inertia", "a number in [0, 1e15] (I / (m a^2); 0 = disks do not "
                 "rotate, 1/2 = uniform disk)")
        if self.roughness is not None:
            if not self.rotating:
                fail("roughness", "unset unless moment_of_inertia > 0 (non-rotating disks "
                     "use tangential_restitution)")
            if not (isinstance(self.roughness, (int, float)) and -1.0 <= self.roughness <= 1.0):
                fail("roughness", "a number in [-1, 1] (-1 smooth, +1 perfectly rough)")
        if self.normal_restitution == 0.0:
            fail("normal_restitution", "in (0, 1]: r = 0 leaves touching disks stuck forever")
        for key in ("collisions", "lx", "ly", "n_disks"):
            if not (isinstance(getattr(self, key), int) and getattr(self, key) >= 1):
                fail(key, "a positive integer")
        if self.collisions > MAX_COLLISIONS:
            fail("collisions", f"<= {MAX_COLLISIONS:.0e} (more is over a day of one core)")
        if self.disk_count > MAX_DISKS:
            key = "n_disks" if self.geometry == "random" else "lx"
            fail(key, f"such that the number of disks is <= {MAX_DISKS:.0e} "
                 f"(got {self.disk_count:.3g})")
        for key in ("log_energy_stride", "snapshot_every", "snapshot_start", "trace_every",
                    "trace_start", "segment_collisions"):
            if not (isinstance(getattr(self, key), int) and getattr(self, key) >= 0):
                fail(key, "a non-negative integer (0 = off)")
        if not isinstance(self.seed, int) or not 0 <= self.seed <= MAX_SEED:
            fail("seed", "an integer in [0, 2^63 - 1]")
        if not (isinstance(self.phi, (int, float)) and math.isfinite(self.phi)):
            fail("phi", "a finite number")
        if self.phi > MAX_PHI:
            fail("phi", f"<= {MAX_PHI:g} (a box that dilute costs ~phi^2 cell crossings per "
                 "collision)")
        if self.geometry == "tight" and not self.phi > 1.0:
            fail("phi", "> 1 for the tight geometry (phi = 1 is a jammed packing: disks touch)")
        if self.geometry == "literal":
            if self.ly < 2:
                fail("ly", ">= 2 for the literal geometry (its height is 2 sqrt(3) (ly - 1) phi)")
            # The literal height 2 sqrt(3) (ly - 1) phi must hold ly rows of diameter 2, and
            # below phi = 1 disks overlap along a row.
            need = max(1.0, self.ly / (math.sqrt(3) * (self.ly - 1)))
            if self.phi < need:
                fail("phi", f">= {need:.4g} for the literal geometry with ly = {self.ly} (the "
                     "literal height 2 sqrt(3) (ly - 1) phi must hold ly rows of diameter 2)")
        if self.geometry == "random":
            if not (0.0 < self.area_fraction <= 0.5):
                fail("area_fraction", "in (0, 0.5] for random starts (denser: use a lattice)")
            if self.n_disks < 1:
                fail("n_disks", "a positive integer")
        if self.boundary == "periodic" and self.geometry != "random":
            if self.geometry == "literal":
                fail("boundary", "walls for the literal geometry (its rows do not tile periodically)")
            if self.ly % 2:
                fail("ly", "even for a periodic tight lattice (rows alternate)")
        if self.snapshot_start >= self.collisions and self.snapshot_every:
            fail("snapshot_start", f"smaller than collisions = {self.collisions}")
        if self.trace_every:
            if self.trace_start >= self.collisions:
                fail("trace_start", f"smaller than collisions = {self.collisions}")
            if not self.trace_disks:
                fail("trace_disks", "a non-empty list of disk indices when trace_every > 0")
        for i in self.trace_disks:
            if not (isinstance(i, int) and 0 <= i < self.disk_count):
                raise SpecError(f"trace_disks contains {i!r}: must be disk indices in [0, {self.disk_count - 1}]")
        if not (self.renormalise_log_drop > 0 and self.renormalise_log_drop <= 200):
            fail("renormalise_log_drop", "in (0, 200]")
        self.check_resources()
        return self
