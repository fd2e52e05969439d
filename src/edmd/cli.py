"""The `edmd` console command: `edmd simulate ...` and `edmd info run.h5`."""

from __future__ import annotations

import argparse
import dataclasses
import errno
import json
import math
import os
import sys

from edmd.sim.spec import RunSpec, SpecError


class OneLineParser(argparse.ArgumentParser):
    """argparse prints usage plus an error; a bad value here gets one line and exit 2."""

    def error(self, message):
        if message.startswith("unrecognized arguments: "):
            message += _nearest_options(self, message.split(": ", 1)[1].split())
        self.exit(2, f"{self.prog}: error: {message}\n")


def _nearest_options(parser: argparse.ArgumentParser, words) -> str:
    """' (did you mean --collisions?)' for a mistyped option, from every subcommand."""
    import difflib

    options = set(parser._option_string_actions)
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                options.update(sub._option_string_actions)
    hints = []
    for word in words:
        if word.startswith("--"):
            near = difflib.get_close_matches(word.split("=")[0], sorted(options), n=1)
            if near:
                hints.append(f"{word.split('=')[0]}: did you mean {near[0]}?")
    return f" ({'; '.join(hints)})" if hints else ""


def _option(field: dataclasses.Field) -> str:
    return "--" + field.name.replace("_", "-")


HELP = {
    "geometry": "tight | literal (the paper's lattice, two readings of its box height; "
                "docs/model.md) | random (n_disks at area_fraction, square box)",
    "lx": "disks per lattice row (paper: l_x)",
    "ly": "lattice rows (paper: l_y)",
    "phi": "expansion rate of the lattice box (tight: > 1)",
    "n_disks": "number of disks for --geometry random",
    "area_fraction": "area fraction for --geometry random, in (0, 0.5]",
    "boundary": "walls (elastic, the paper's box) | periodic",
    "seed": "seed of the initial velocities (and random positions)",
    "tangential_restitution": "e, tangential restitution in [0, 1] (paper: 0.5)",
    "normal_restitution": "r, normal restitution in (0, 1] (paper: 1)",
    "tc_duration": "TC model against inelastic collapse: a disk that collided less than "
                   "this ago (units of a / v_rms) collides elastically (0: off)",
    "moment_of_inertia": "kappa = I / (m a^2) of rough disks that rotate (uniform disk: 0.5; "
                         "0: no rotation, the paper's rule)",
    "roughness": "beta in [-1, 1] of rough disks (-1 smooth, +1 perfectly rough; needs "
                 "--moment-of-inertia; replaces e; default -e, whose infinite-inertia limit "
                 "is the paper's rule)",
    "collisions": "run length in steps n_col",
    "count_walls": "count wall hits as time steps too (default: disk-disk collisions only)",
    "log_energy_stride": "record log E every this many steps (0: off)",
    "snapshot_every": "record positions and velocities every this many steps (0: off)",
    "snapshot_start": "first snapshot step",
    "trace_every": "record velocities of --trace-disks every this many steps (0: off)",
    "trace_start": "first trace step",
    "trace_disks": "indices of the disks to trace",
    "record_pressure": "record the collision virial and wall impulses",
    "record_pairs": "record the pair (i, j) of every disk-disk collision",
    "segment_collisions": "steps between velocity renormalisations (0: automatic)",
    "renormalise_log_drop": "renormalise early once log E fell by this much",
}


ALIASES = {"tangential_restitution": ("--e",), "normal_restitution": ("--r",)}


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="edmd", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    sim = sub.add_parser("simulate", help="run one simulation, write one HDF5 file",
                         formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    sim.error = lambda message: sim.exit(2, f"edmd simulate: error: {message}\n")
    defaults = RunSpec()
    for f in dataclasses.fields(RunSpec):
        default = getattr(defaults, f.name)
        kwargs = {"default": default, "help": HELP.get(f.name, f.name)}
        if isinstance(default, bool):
            kwargs["action"] = argparse.BooleanOptionalAction
        elif isinstance(default, list):
            kwargs.update(type=int, nargs="*")
        else:
            kwargs["type"] = float if default is None else type(default)
        sim.add_argument(_option(f), *ALIASES.get(f.name, ()), dest=f.name, **kwargs)
    sim.add_argument("--out", required=True, help="output HDF5 file")
    sim.add_argument("--quiet", action="store_true", help="no progress output")
    sim.add_argument("--checkpoint", default=None,
                     help="checkpoint file (default: OUT.checkpoint); a rerun resumes from it")
    sim.add_argument("--checkpoint-every", type=float, default=60.0,
                     help="seconds between checkpoints")
    info = sub.add_parser("info", help="summarise a run file")
    info.add_argument("path")
    movie = sub.add_parser("movie", help="a movie (MP4 or GIF) of a run file's snapshots")
    movie.error = lambda message: movie.exit(2, f"edmd movie: error: {message}\n")
    movie.add_argument("path", help="run file with snapshots (edmd simulate --snapshot-every N)")
    movie.add_argument("--out", default=None, help="RUN.mp4 or RUN.gif (default: the run "
                       "file's name with .mp4)")
    movie.add_argument("--every", type=int, default=1,
                       help="use every this many snapshots (default: 1)")
    movie.add_argument("--fps", type=float, default=20.0,
                       help="frames per second (default: 20)")
    movie.add_argument("--dpi", type=float, default=100.0,
                       help="pixels per inch of a frame (default: 100)")
    movie.add_argument("--lag", type=int, default=None,
                       help="draw the coarse-grained displacement field over the next this "
                            "many snapshots (Fig. 6; default: none)")
    movie.add_argument("--quiet", action="store_true", help="no progress output")
    return parser


def _cli_message(err: SpecError) -> str:
    # Name the option as the user typed it: 'phi = 0.9: ...' -> '--phi = 0.9: ...'.
    text = str(err)
    for f in dataclasses.fields(RunSpec):
        if text.startswith(f.name + " ") or text.startswith(f.name + ":"):
            return _option(f) + text[len(f.name):]
    return text


def cmd_simulate(args) -> int:
    values = {f.name: getattr(args, f.name) for f in dataclasses.fields(RunSpec)}
    try:
        spec = RunSpec.from_dict(values)
    except SpecError as err:
        print(f"edmd simulate: error: {_cli_message(err)}", file=sys.stderr)
        return 2
    if not args.checkpoint_every > 0:
        print(f"edmd simulate: error: --checkpoint-every = {args.checkpoint_every:g}: must be "
              "> 0 seconds", file=sys.stderr)
        return 2
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    from edmd.sim.engine import SimulationError
    from edmd.sim.runfile import CheckpointError, WriteError
    from edmd.sim.output_files import OutputError, exit_on_sigterm
    from edmd.sim.runner import simulate

    exit_on_sigterm()
    checkpoint = args.checkpoint or f"{args.out}.checkpoint"
    try:
        run = simulate(spec, out=args.out, progress=not args.quiet, checkpoint=checkpoint,
                       checkpoint_every_s=args.checkpoint_every)
    except (SpecError, SimulationError, OutputError, CheckpointError) as err:
        print(f"edmd simulate: error: {_cli_message(err)}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"\nedmd simulate: interrupted; {_resume_hint(checkpoint)}", file=sys.stderr)
        return 130
    except WriteError as err:  # the run file could not be written; no part of it is left
        remedy = ("free space and run the same command again"
                  if err.errno in (errno.ENOSPC, errno.EDQUOT)
                  else "run the same command again once the disk can be written")
        print(f"edmd simulate: error: {err}; {remedy} ({_resume_hint(checkpoint, True)})",
              file=sys.stderr)
        return 1
    except OSError as err:  # e.g. a full disk while writing the result or a checkpoint
        where = f" {err.filename}" if err.filename else ""
        print(f"edmd simulate: error: cannot write{where}: {err.strerror or err}; "
              f"{_resume_hint(checkpoint)}", file=sys.stderr)
        return 1
    c = run.counters
    print(f"wrote {args.out}: {c['disk_collisions']} disk-disk collisions, "
          f"{c['wall_hits']} wall hits, {run.attrs['collisions_per_second']:,.0f} collisions/s")
    return 0


def _resume_hint(checkpoint, short=False) -> str:
    if os.path.exists(checkpoint):
        return f"{'it' if short else 'the same command'} resumes from the checkpoint {checkpoint}"
    if short:
        return "no checkpoint: it starts afresh"
    return "no result was written (no checkpoint yet: the same command starts afresh)"


def cmd_info(args) -> int:
    from edmd.sim.runfile import RunFileError, read_summary

    try:
        run = read_summary(args.path)  # no arrays loaded: any size of file
    except RunFileError as err:
        print(f"edmd info: error: {err}", file=sys.stderr)
        return 1
    s, a = run.spec, run.attrs
    lines = [f"{args.path}",
             f"  geometry {s.geometry}, boundary {s.boundary}, phi {s.phi}, N {run.n_disks}, "
             f"area fraction {a['area_fraction']:.4f}, "
             f"box {float(a['box_width']):.4g} x {float(a['box_height']):.4g}",
             f"  e {s.tangential_restitution}, r {s.normal_restitution}, seed {s.seed}, "
             f"steps {s.collisions} ({'disk-disk + wall' if s.count_walls else 'disk-disk'})",
             (f"  rough disks that rotate: moment of inertia {s.moment_of_inertia} m a^2, "
              f"roughness {s.roughness_used} (e unused)" if s.rotating
              else "  disks do not rotate (the paper's rule)"),
             "  counters " + json.dumps(run.counters),
             f"  wall time {a['wall_time_s']:.3f} s, {a['collisions_per_second']:,.0f} collisions/s, "
             f"edmd {a['edmd_version']}, commit {a.get('git_commit', 'unknown')}"]
    if run.log_E is not None:
        first, last, samples = run.log_E
        n = (samples - 1) * run.energy_stride
        eps = -(last - first) / n if n else float("nan")
        lines.append(f"  log E {first:.6g} -> {last:.6g}, eps = {eps:.6g} per step")
        if run.log_E_rot is not None:
            first_rot, last_rot, _ = run.log_E_rot
            lines.append(f"  log E_rot {first_rot:.6g} -> {last_rot:.6g} "
                         f"(rotational part; T_rot/T_tr at the end "
                         f"{2 / math.expm1(last - last_rot):.4g})")
    for name in ("snapshots", "traces"):
        block = getattr(run, name)
        if block is not None:
            first, last, samples = block
            lines.append(f"  {name}: {samples} at steps {first}..{last}")
    print("\n".join(lines))
    return 0


def cmd_movie(args) -> int:
    import subprocess

    from edmd.plots.movie import MovieError, write_movie
    from edmd.sim.output_files import OutputError
    from edmd.sim.runfile import RunFileError

    out = args.out or os.path.splitext(args.path)[0] + ".mp4"
    progress = None if args.quiet else (
        lambda line: print(f"edmd movie: {line}", file=sys.stderr, flush=True))
    try:
        frames = write_movie(args.path, out, every=args.every, fps=args.fps, dpi=args.dpi,
                             lag=args.lag, progress=progress)
    except MovieError as err:
        # Name the option as the user typed it: 'every = 0: ...' -> '--every = 0: ...'.
        text = str(err)
        for name in ("out", "every", "fps", "dpi", "lag"):
            if text.startswith(name + " = "):
                text = "--" + text
        print(f"edmd movie: error: {text}", file=sys.stderr)
        return 2
    except (RunFileError, OutputError) as err:  # their messages name the file
        print(f"edmd movie: error: {err}", file=sys.stderr)
        return 1
    except (OSError, subprocess.CalledProcessError) as err:
        print(f"edmd movie: error: cannot write {out}: {' '.join(str(err).split())[:300]}",
              file=sys.stderr)
        return 1
    print(f"wrote {out}: {frames} frames at {args.fps:g} frames/s")
    return 0


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        status = {"simulate": cmd_simulate, "info": cmd_info,
                  "movie": cmd_movie}[args.command](args)
        sys.stdout.flush()
    except BrokenPipeError:
        # `edmd info f | head`: the reader left; say nothing more (and let no flush at
        # exit raise again).
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except KeyboardInterrupt:
        print(f"\n{args.command}: interrupted", file=sys.stderr)
        return 130
    return status


if __name__ == "__main__":
    sys.exit(main())
