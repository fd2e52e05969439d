"""One run, end to end: description -> initial state -> simulation -> Run (and its file)."""

from __future__ import annotations

import math
import os
import sys
import time

import numpy as np

from edmd.sim import geometry
from edmd.sim.engine import Simulation
from edmd.sim.runfile import Run, Snapshots, Traces, WriteError, git_commit, write_run
from edmd.sim.spec import RunSpec
from edmd.sim.output_files import claimed


class Progress:
    """Progress on a terminal (one rewritten line) or as periodic log lines otherwise."""

    def __init__(self, total: int, label: str = "", stream=None, every_s: float = 2.0):
        self.total, self.label = total, label
        self.stream = stream or sys.stderr
        self.tty = getattr(self.stream, "isatty", lambda: False)()
        self.every_s = every_s if not self.tty else 0.25
        self.t0 = time.perf_counter()
        self.last = self.t0  # short runs print nothing
        self.printed = False

    def __call__(self, done: int, final: bool = False):
        now = time.perf_counter()
        if now - self.last < self.every_s and not (final and self.printed):
            return
        self.last, self.printed = now, True
        elapsed = now - self.t0
        rate = done / elapsed if elapsed > 0 else 0.0
        left = (self.total - done) / rate if rate > 0 else math.inf
        line = (f"{self.label}{done}/{self.total} collisions ({100 * done / self.total:.0f}%), "
                f"{rate:,.0f}/s, {left:.0f} s left")
        if self.tty:
            self.stream.write("\r" + line + ("\n" if final else ""))
        else:
            self.stream.write(line + "\n")
        self.stream.flush()

    def note(self, text: str):
        """One line between the progress lines (on a terminal, below the current one)."""
        self.stream.write(("\n" if self.tty and self.printed else "") + text + "\n")
        self.stream.flush()


def _note(progress, text: str) -> None:
    """A message of the run: on the progress stream, or on stderr without one."""
    if isinstance(progress, Progress):
        progress.note(text)
    else:
        print(text, file=sys.stderr, flush=True)


def simulate(spec: RunSpec, out=None, progress=None, initial=None, checkpoint=None,
             checkpoint_every_s: float = 60.0) -> Run:
    """Run the simulation described by `spec` (validated here) and return its `Run`.

    `initial` = (positions, velocities, width, height) replaces the geometry's start.
    `progress` is a callable(done, final=False) or True for the default reporter.
    `checkpoint` is a file path: if it holds a checkpoint of this same run, the run resumes
    from it (bit-identical to an uninterrupted run); while running, the state is saved
    there at most every `checkpoint_every_s` seconds; it is deleted when the run is done.
    A checkpoint that cannot be written (a full disk) is reported once on the progress
    stream (stderr), and the run goes on, keeping the previous checkpoint. A run file that
    cannot be written raises edmd.sim.runfile.WriteError (no partial file is left).
    A checkpoint of another run or a damaged one raises edmd.sim.runfile.CheckpointError and is left
    in place. The output and checkpoint locations are checked and locked before the first
    collision (edmd.sim.output_files); a problem raises edmd.sim.output_files.OutputError.
    """
    spec.validate()
    with claimed(out, checkpoint):
        return _run(spec, out, progress, initial, checkpoint, checkpoint_every_s)


def _run(spec: RunSpec, out, progress, initial, checkpoint, checkpoint_every_s) -> Run:
    if initial is None:
        positions, velocities, width, height = geometry.initial_state(spec)
    else:
        positions, velocities, width, height = initial
        positions = np.asarray(positions, np.float64)
        velocities = np.asarray(velocities, np.float64)
    geometry.check_no_overlap(positions, width, height, spec.boundary == "periodic")
    sim = Simulation(spec, positions, velocities, width, height)
    sim.start()
    resumed = checkpoint is not None and os.path.exists(checkpoint)
    if resumed:
        sim.load_checkpoint(checkpoint)
        if progress:
            print(f"resumed from {checkpoint} at step {sim.step}", file=sys.stderr)
    if progress is True:
        progress = Progress(spec.collisions)
    # Progress stops do not perturb the run (see Simulation.run_to).
    chunk = max(1000, spec.collisions // 100)
    last_save = time.perf_counter()
    saved_at = sim.step if resumed else None  # the step of the checkpoint on disk
    failing = False  # the last checkpoint write failed (reported once until one succeeds)
    while sim.step < spec.collisions:
        sim.run_to(min(spec.collisions, (sim.step // chunk + 1) * chunk),
                   stop_at_boundary=checkpoint is not None)
        if progress:
            progress(sim.step, final=sim.step >= spec.collisions)
        if (checkpoint is not None and sim.at_segment_boundary
                and time.perf_counter() - last_save >= checkpoint_every_s
                and sim.step < spec.collisions):
            try:
                sim.save_checkpoint(checkpoint)
                saved_at, failing = sim.step, False
            except WriteError as err:
                if not failing:
                    kept = ("with no checkpoint yet" if saved_at is None else
                            f"keeping the previous checkpoint (step {saved_at})")
                    _note(progress, f"edmd: {err}; the run goes on, {kept}")
                failing = True
            last_save = time.perf_counter()
    run = collect(sim, positions, velocities, width, height)
    if out is not None:
        write_run(out, run)
    if checkpoint is not None and os.path.exists(checkpoint):
        os.remove(checkpoint)
    return run


def collect(sim: Simulation, positions, velocities, width, height) -> Run:
    spec = sim.spec
    rate = sim.counters()["disk_collisions"] / sim.wall_time if sim.wall_time > 0 else 0.0
    run = Run(spec=spec, attrs={"wall_time_s": sim.wall_time, "collisions_per_second": rate,
                                "git_commit": git_commit(), "complete": True,
                                # How the engine searched for partners (chosen per state).
                                "neighbour_search": sim.neighbour_search,
                                "cell_side": float(min(sim.cell_grid[2:])),
                                "list_shell": sim.shell},
              box_width=width, box_height=height, initial_positions=positions,
              initial_velocities=velocities, counters=sim.counters(),
              final_positions=sim.positions_now(), final_velocities=sim.vel.copy())
    run.attrs["final_log_velocity_unit"] = float(sim.clock[3])
    if spec.log_energy_stride:
        run.log_E, run.energy_stride = sim.log_e, spec.log_energy_stride
        if spec.rotating:
            run.log_E_rot = sim.log_e_rot
    if spec.rotating:
        run.final_w = sim.spin.copy()  # in the unit of final_velocities
    if spec.snapshot_every:
        run.snapshots = Snapshots(sim.snap_n, sim.snap_pos, sim.snap_vel, sim.snap_unit,
                                  sim.snap_log_e, sim.snap_spin if spec.rotating else None)
    if spec.trace_every:
        run.traces = Traces(sim.trace_n, sim.trace_disks, sim.trace_vel, sim.trace_unit)
    if spec.record_pairs:
        run.pairs = sim.pairs
    if spec.record_pressure:
        run.pressure = sim.pressure()
    return run
