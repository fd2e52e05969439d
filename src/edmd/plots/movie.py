"""A movie of one run, one frame per snapshot (`edmd movie RUN.h5 --out RUN.mp4`).

Each frame shows the disks to scale in the real box (the walls as its outline; a periodic
box dashed, with the images of disks that cross its edges), coloured by the scaled speed
|v~| = |v| exp(eps n_col / 2) in units of the initial rms speed, or for rough disks that
rotate by the scaled spin a w~ in the same unit. eps is the run's own dissipation rate over
the snapshots' n_col, its observation (edmd.analysis.dissipation), so the colours show the
fluctuations about the mean exponential decay the paper divides out (docs/model.md). With `lag` = K the arrows are
the coarse-grained displacement field of Fig. 6, the mean of x_i(n + dn) - x_i(n) per cell
over the next K snapshots (edmd.analysis.displacement.coarse_grained_field). A strip below
plots log E~ / E(0) (rough disks: its translational and rotational parts) against n_col,
with a cursor at the frame's n_col. The title gives the run's parameters from the file.

MP4 is encoded by the ffmpeg binary of imageio-ffmpeg, GIF by Pillow (matplotlib's
PillowWriter, which holds every frame in memory until the end). What all frames share is
drawn once, into a picture; a frame only moves and recolours the disks, arrows and cursor
over it and writes its one-line title.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from matplotlib.artist import Artist

SUFFIXES = (".mp4", ".gif")
# Cells of the displacement field along x, as Fig. 6 (config: displacement grid).
GRID = 6
# Colour scale: this quantile of all frames, so a few fast disks do not wash it out.
COLOUR_QUANTILE = 0.995
PROGRESS_EVERY_S = 5.0
NO_SNAPSHOTS = ("has no snapshots to make a movie of; record them with "
                "`edmd simulate --snapshot-every N` (RunSpec snapshot_every)")


class MovieError(ValueError):
    """A movie cannot be made: the message is one line, naming the parameter at fault."""


def write_movie(run_path, out, every: int = 1, fps: float = 20, dpi: float = 100,
                lag: int | None = None, progress=None) -> int:
    """Write the movie of the run file `run_path` to `out` (.mp4 or .gif); return the
    number of frames. Frames are the snapshots 0, every, 2 every, ...; `lag` (snapshots)
    adds the coarse-grained displacement field over the next `lag` snapshots; `progress`,
    a text stream (a log file, sys.stderr) or a callable, gets a line 'frame i of n' every
    few seconds. The file is written under a temporary name and renamed into place, so a
    failed write leaves no partial movie."""
    from edmd.sim.output_files import check_writable

    out = Path(out)
    _check_options(out, every, fps, dpi, lag)
    check_writable(out, "movie")  # before the frames, not after them
    if progress is not None and not callable(progress):
        stream = progress

        def progress(line):
            print(line, file=stream, flush=True)
    data = _load(run_path)
    frames = range(0, len(data["n_col"]), every)
    if lag is not None and lag >= len(data["n_col"]):
        raise MovieError(f"lag = {lag}: must be smaller than the {len(data['n_col'])} "
                         f"snapshots of {run_path}")
    movie = _Movie(data, frames, lag, dpi)
    writer = _writer(out.suffix.lower(), fps)
    from edmd.sim.runfile import durable_replace, removed_on_failure

    tmp = out.with_name(f"{out.stem}.part{out.suffix}")  # the writers go by the suffix
    last = time.monotonic()
    with removed_on_failure(tmp):
        with _fixed_layout(), writer.saving(movie.fig, str(tmp), dpi):
            for i, k in enumerate(frames):
                movie.show(k)
                writer.grab_frame()
                if progress is not None and time.monotonic() - last > PROGRESS_EVERY_S:
                    progress(f"frame {i + 1} of {len(frames)}")
                    last = time.monotonic()
        durable_replace(tmp, out)
    return len(frames)


def _check_options(out: Path, every, fps, dpi, lag) -> None:
    if out.suffix.lower() not in SUFFIXES:
        raise MovieError(f"out = {str(out)!r}: must end in .mp4 or .gif")
    if not (isinstance(every, int) and every >= 1):
        raise MovieError(f"every = {every!r}: must be a positive integer (snapshots)")
    if not (np.isfinite(fps) and fps > 0):
        raise MovieError(f"fps = {fps!r}: must be > 0 frames per second")
    if not (np.isfinite(dpi) and 10 <= dpi <= 1000):
        raise MovieError(f"dpi = {dpi!r}: must be in [10, 1000] pixels per inch")
    if lag is not None and not (isinstance(lag, int) and lag >= 1):
        raise MovieError(f"lag = {lag!r}: must be a positive integer (snapshots)")


def _writer(suffix: str, fps: float):
    import matplotlib
    from matplotlib import animation

    if suffix == ".gif":
        return animation.PillowWriter(fps=fps)
    try:  # only for MP4: GIF needs no encoder beyond Pillow
        import imageio_ffmpeg
    except ImportError:
        raise MovieError("an MP4 needs the package imageio-ffmpeg (environment-pip.txt: "
                         "pip install imageio-ffmpeg==0.8.2); or write a .gif") from None

    matplotlib.rcParams["animation.ffmpeg_path"] = imageio_ffmpeg.get_ffmpeg_exe()
    # One thread: the same bytes from the same frames, and the cores left to the runs;
    # bitexact and no metadata keep the encoder's version string out of the file.
    return animation.FFMpegWriter(fps=fps, codec="h264", extra_args=[
        "-pix_fmt", "yuv420p", "-threads", "1", "-fflags", "+bitexact",
        "-map_metadata", "-1"])


# ------------------------------------------------------------------------------ the data
WANTED = ("initial/velocities", "energy/log_E", "energy/log_E_rot", "snapshots/n_col",
          "snapshots/positions", "snapshots/velocities", "snapshots/log_velocity_unit",
          "snapshots/log_E", "snapshots/w")


def _load(run_path) -> dict:
    """What a movie needs of a run file, scaled: positions, the colour quantity per snapshot
    and the energy strip."""
    from edmd.analysis.dissipation import dissipation_rate
    from edmd.analysis.scaled import scaled_velocities
    from edmd.sim.runfile import open_run_file, read_datasets, stored_spec

    with open_run_file(run_path) as f:
        present = [name for name in WANTED if name in f]
        empty = "snapshots/n_col" not in f or f["snapshots/n_col"].size == 0
    if empty:
        raise MovieError(f"{run_path}: {NO_SNAPSHOTS}")
    attrs = ["spec", "box_width", "box_height", "n_disks", "area_fraction"]
    if "energy/log_E" in present:
        attrs.append("energy/stride")
    d = read_datasets(run_path, present, attrs)
    spec = stored_spec(d["spec"])
    n_col = np.asarray(d["snapshots/n_col"], dtype=np.int64)
    unit = d["snapshots/log_velocity_unit"]
    # The energy series: the run's log E record, else the snapshots' own.
    if "energy/log_E" in d:
        stride = int(d["energy/stride"])
        log_E = d["energy/log_E"]
        n_E = stride * np.arange(log_E.size, dtype=np.int64)
        # Over the snapshots' window (a pipeline run's observation, after its transient), as
        # the analyses measure eps: the fast decay of a melting lattice is left out.
        window = (n_E >= n_col[0]) & (n_E <= n_col[-1])
        eps = (dissipation_rate(log_E[window], stride=stride) if window.sum() > 1 else
               dissipation_rate(log_E, stride=stride) if log_E.size > 1 else 0.0)
        eps_from = "log E over the snapshots' n_col" if window.sum() > 1 else "log E of the run"
        log_E_rot = d.get("energy/log_E_rot")
    else:
        log_E, n_E = d["snapshots/log_E"], n_col
        span = n_col[-1] - n_col[0]
        eps = float(-(log_E[-1] - log_E[0]) / span) if span > 0 else 0.0
        eps_from = "log E of all snapshots"
        log_E_rot = None
        if "snapshots/w" in d:
            with np.errstate(divide="ignore"):
                log_E_rot = (np.log(0.5 * spec.moment_of_inertia
                                    * np.sum(d["snapshots/w"] ** 2, axis=1)) + 2 * unit)
    v0 = float(np.sqrt(np.mean(np.sum(d["initial/velocities"] ** 2, axis=1))))
    v0 = v0 if v0 > 0 else 1.0
    if "snapshots/w" in d:  # rough disks: colour by spin (a = 1: a w is a speed)
        colour = scaled_velocities(d["snapshots/w"], unit, n_col, eps) / v0
    else:
        v = scaled_velocities(d["snapshots/velocities"], unit, n_col, eps)
        colour = np.hypot(v[..., 0], v[..., 1]) / v0
    log_E0 = float(log_E[0]) if n_E[0] == 0 else float(np.log(0.5) + np.log(
        np.sum(d["initial/velocities"] ** 2)))
    strip = {"total": log_E - log_E0 + eps * n_E}
    if log_E_rot is not None:
        with np.errstate(divide="ignore", invalid="ignore"):
            share = np.exp(log_E_rot - log_E)
            strip = {"translational": log_E + np.log1p(-share) - log_E0 + eps * n_E,
                     "rotational": log_E_rot - log_E0 + eps * n_E}
    return dict(spec=spec, box_width=float(d["box_width"]), box_height=float(d["box_height"]),
                n_disks=int(d["n_disks"]), area_fraction=float(d["area_fraction"]),
                n_col=n_col, positions=d["snapshots/positions"], colour=colour,
                spin="snapshots/w" in d, v0=v0, eps=eps, eps_from=eps_from,
                n_E=n_E, strip=strip)


def _title(d: dict) -> str:
    """The run's parameters, from the file: geometry, boundary, phi, collision rule, N, seed."""
    s = d["spec"]
    start = (f"{s.geometry} lattice {s.lx} x {s.ly}, $\\phi$ = {s.phi:g}"
             if s.geometry != "random" else "random start")
    if s.rotating:
        rule = (f"rough disks: $\\alpha$ = {s.normal_restitution:g}, "
                f"$\\beta$ = {s.roughness_used:g}, $\\kappa$ = {s.moment_of_inertia:g}")
    else:
        rule = f"e = {s.tangential_restitution:g}" + (
            f", r = {s.normal_restitution:g}" if s.normal_restitution != 1 else "")
    boundary = "periodic box" if s.boundary == "periodic" else "walls"
    line = (f"{start}, {boundary}, area fraction {d['area_fraction']:.3f}, N = {d['n_disks']}"
            f"\n{rule}, seed {s.seed}")
    if s.tc_duration:
        line += f", TC model {s.tc_duration:g} a / v_rms"
    if s.count_walls:
        line += ", $n_{col}$ counts wall hits"
    return line


# ------------------------------------------------------------------------------ the figure
class _Movie:
    """The frames of a movie. Everything that stays (axes, ticks, colour bar, energy
    curves, titles) is drawn once, with constrained layout, into a picture; the frame
    figure `fig` holds that picture and, on axes at the same places, the artists that
    change, which `show(k)` sets to snapshot k. Text is most of the drawing time of a
    frame, and none of it is drawn again but the frame's title."""

    def __init__(self, d: dict, frames, lag, dpi):
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        from edmd.plots.style import use_style

        self.d, self.lag = d, lag
        self.periodic = d["spec"].boundary == "periodic"
        w, h = d["box_width"], d["box_height"]
        box_w, box_h = 5.0, 5.0 * h / w
        if box_h > 5.5:  # a tall box: keep the frame on a screen
            box_w, box_h = 5.5 * w / h, 5.5
        self.colours(d["colour"][list(frames)])
        self.fields = self.displacement_fields(frames) if lag is not None else None
        # Room for the strip, the axis labels and the lines of the description; even pixel
        # sizes, as H.264 needs (the encoder would otherwise resize the figure).
        size = [2 * round(inches * dpi / 2) / dpi for inches in (
            max(box_w + 1.5, 5.2), box_h + 2.0 + 0.16 * len(self.description()))]
        plt = use_style()  # before _fixed_layout: the style sets the rcParams it overrides
        with _fixed_layout():
            background, box, strip = self.static_picture(plt, size, dpi, frames[0])
            self.fig = fig = Figure(figsize=size, dpi=dpi, layout="none")
        FigureCanvasAgg(fig)
        fig.add_artist(_Picture(background))
        self.ax = ax = fig.add_axes(box[0])
        self.strip = fig.add_axes(strip[0])
        for axes, (_, xlim, ylim) in ((ax, box), (self.strip, strip)):
            axes.set_xlim(xlim)
            axes.set_ylim(ylim)
            axes.set_axis_off()
        self.add_changing_artists(w, h)
        self.show(frames[0])

    def colours(self, shown):
        """The colour map, its fixed range over the frames shown and its label."""
        from matplotlib.colors import Normalize

        if self.d["spin"]:
            top = float(np.quantile(np.abs(shown), COLOUR_QUANTILE)) or 1.0
            self.norm, self.cmap = Normalize(-top, top), "RdBu_r"
            self.extend = "both" if np.abs(shown).max() > top else "neither"
            self.label = r"scaled spin $a\tilde\omega\,/\,v_{rms}(0)$"
        else:
            top = float(np.quantile(shown, COLOUR_QUANTILE)) or 1.0
            self.norm, self.cmap = Normalize(0.0, top), "viridis"
            self.extend = "max" if shown.max() > top else "neither"
            self.label = r"scaled speed $|\tilde v|\,/\,v_{rms}(0)$"

    def static_picture(self, plt, size, dpi, first):
        """RGBA pixels of what every frame shares, and (position, xlim, ylim) of its box
        and strip axes. The frame title of snapshot `first` holds its room in the layout."""
        from matplotlib.cm import ScalarMappable
        from matplotlib.patches import Rectangle

        from edmd.plots.labels import collisions_axis

        d = self.d
        w, h = d["box_width"], d["box_height"]
        fig = plt.figure(figsize=size, dpi=dpi, layout="constrained")
        grid = fig.add_gridspec(2, 1, height_ratios=[size[1] - 2.0 - 0.16 * len(
            self.description()), 1.2])
        ax, strip = fig.add_subplot(grid[0]), fig.add_subplot(grid[1])
        ax.add_patch(Rectangle((0, 0), w, h, fill=False, zorder=3,
                               **({"ec": "0.4", "lw": 0.8, "ls": "--"} if self.periodic
                                  else {"ec": "k", "lw": 1.2})))
        margin = 0.02 * max(w, h) + 0.5
        ax.set_xlim(-margin, w + margin)
        ax.set_ylim(-margin, h + margin)
        # Against the colour bar: a box narrower than its slot leaves the room on the left.
        ax.set_aspect("equal", anchor="E")
        ax.set_xlabel("$x / a$")
        ax.set_ylabel("$y / a$")
        # With arrows, the bar leaves the bottom of its side to the arrows' key.
        arrows = self.fields is not None
        bar = fig.colorbar(ScalarMappable(norm=self.norm, cmap=self.cmap), ax=ax,
                           shrink=0.75 if arrows else 0.9, anchor=(0.0, 1.0 if arrows else 0.5),
                           pad=0.02, aspect=25, extend=self.extend)
        bar.set_label(self.label)

        n_E = d["n_E"]
        keep = slice(None, None, max(1, n_E.size // 4000))  # enough points for the strip
        names = {"total": r"$\log(\tilde E / E(0))$",
                 "translational": r"translational $\tilde E_{tr}$",
                 "rotational": r"rotational $\tilde E_{rot}$"}
        finite = []
        for k, (name, y) in enumerate(d["strip"].items()):
            strip.plot(n_E[keep], y[keep], color=f"C{k}", lw=0.8, label=names[name])
            finite.append(y[np.isfinite(y)])
        finite = np.concatenate(finite)
        if finite.size:
            lo, hi = finite.min(), finite.max()
            pad = 0.06 * (hi - lo) or 0.5
            strip.set_ylim(lo - pad, hi + pad)
        strip.set_xlim(min(0, n_E[0]), max(d["n_col"][-1], n_E[-1]) or 1)
        strip.set_xlabel(collisions_axis({"count_walls": d["spec"].count_walls}))
        if len(d["strip"]) > 1:
            strip.set_ylabel(r"$\log(\tilde E_{part} / E(0))$")
            strip.legend(loc="best", ncol=2)
        else:
            strip.set_ylabel(names["total"])
        fig.suptitle("\n".join(self.description()), fontsize=8.5)
        title = strip.set_title(self.frame_title(first), fontsize=8, loc="left")
        fig.canvas.draw()  # the layout, with room for the frame titles
        fig.set_layout_engine(None)
        title.set_visible(False)
        fig.canvas.draw()
        pixels = np.asarray(fig.canvas.buffer_rgba()).copy()
        places = [(a.get_position(), a.get_xlim(), a.get_ylim()) for a in (ax, strip)]
        plt.close(fig)
        return pixels, *places

    def description(self) -> list[str]:
        """The lines above the frame: the run, what the colours, the strip and the arrows
        show (figure-wide: a narrow box has no room for them)."""
        d = self.d
        lines = _title(d).split("\n")
        lines.append("colour: " + (
            r"spin $\tilde\omega = \omega\,e^{\epsilon n/2}$" if d["spin"] else
            r"speed $|\tilde v| = |v|\,e^{\epsilon n/2}$")
            + f", in units of the initial rms speed $v_{{rms}}(0)$ = {d['v0']:.4g}"
            + (" (a = 1)" if d["spin"] else ""))
        lines.append(f"$\\epsilon$ = {d['eps'] + 0.0:.3g} per unit of n_col ({d['eps_from']}); strip: "
                     r"$\tilde E = E\,e^{\epsilon n}$")
        if self.fields is not None:
            lines.append(f"arrows: mean displacement per cell ({self.cells[0]} x "
                         f"{self.cells[1]}) over the next {self.lag} snapshots "
                         f"({int(d['n_col'][self.lag] - d['n_col'][0])} collisions)")
        return lines

    def displacement_fields(self, frames) -> dict:
        """Snapshot k -> the coarse-grained field (ux, uy) [ny, nx] of k to k + lag."""
        from edmd.analysis.displacement import coarse_grained_field, displacement_field

        d, lag = self.d, self.lag
        p, w, h = d["positions"], d["box_width"], d["box_height"]
        # GRID cells along the longer side (Fig. 6: along x, the longer side of its boxes).
        self.cells = ((GRID, max(2, round(GRID * h / w))) if w >= h
                      else (max(2, round(GRID * w / h)), GRID))
        fields = {}
        for k in frames:
            if k + lag < len(d["n_col"]):
                _, _, ux, uy, _ = coarse_grained_field(
                    p[k], displacement_field(p[k], p[k + lag]), w, h, self.cells,
                    periodic=self.periodic)
                fields[k] = (ux, uy)
        return fields

    def add_changing_artists(self, w, h):
        from matplotlib.collections import EllipseCollection
        from matplotlib.patches import Rectangle

        ax = self.ax
        self.disks = EllipseCollection(2.0, 2.0, 0.0, units="xy", offsets=np.zeros((1, 2)),
                                       offset_transform=ax.transData, cmap=self.cmap,
                                       norm=self.norm, edgecolors="0.15", linewidths=0.3)
        self.disks.set_array(np.zeros(1))
        ax.add_collection(self.disks)
        if self.periodic:  # images of disks across an edge are cut at the box
            self.disks.set_clip_path(Rectangle((0, 0), w, h, transform=ax.transData))
        self.cursor = self.strip.axvline(0, color="0.3", lw=0.8)
        self.dots = [(self.strip.plot([], [], "o", color=f"C{k}", ms=3.5)[0], y)
                     for k, y in enumerate(self.d["strip"].values())]
        self.arrows = None
        if self.fields is not None:
            self.add_arrows(w, h)

    def add_arrows(self, w, h):
        """The quiver of the coarse-grained field at the cell centres, one scale for all
        frames (a key gives it): cell means are far shorter than single disks' steps."""
        nx, ny = self.cells
        lengths = np.concatenate([np.hypot(*f).ravel() for f in self.fields.values()]
                                 or [np.zeros(1)])
        lengths = lengths[np.isfinite(lengths)]
        typical = (float(np.quantile(lengths, 0.95)) if lengths.size else 0.0) or 1.0
        scale = typical / (0.7 * w / nx)  # the typical cell mean as 0.7 of a cell
        gx, gy = np.meshgrid((np.arange(nx) + 0.5) * w / nx, (np.arange(ny) + 0.5) * h / ny)
        none = np.ma.masked_all(gx.shape)
        self.arrows = self.ax.quiver(gx, gy, none, none, angles="xy", scale_units="xy",
                                     scale=scale, color="k", edgecolor="w", linewidth=0.6,
                                     units="inches", width=0.025, zorder=4)  # any box
        digit = 10.0 ** np.floor(np.log10(typical))
        key = float(f"{digit * np.floor(typical / digit):.1g}")  # round, <= the typical arrow
        # Right of the box's bottom corner, under the colour bar.
        self.ax.quiverkey(self.arrows, 1.04, 0.06, key, f"{key:g} a", labelpos="N",
                          coordinates="axes", fontproperties={"size": 7.5})

    def frame_title(self, k: int) -> str:
        # Plain text: mathtext in a string that changes every frame is parsed every frame.
        d = self.d
        title = f"n_col = {int(d['n_col'][k])}  (snapshot {k + 1} of {len(d['n_col'])})"
        if self.fields is not None and k not in self.fields:
            title += f"; no arrows in the last {self.lag}"
        return title

    def show(self, k: int):
        d = self.d
        p, c = d["positions"][k], d["colour"][k]
        if self.periodic:
            p, c = _with_images(p, c, d["box_width"], d["box_height"])
        self.disks.set_offsets(p)
        self.disks.set_array(c)
        n = int(d["n_col"][k])
        self.cursor.set_xdata([n, n])
        for dot, y in self.dots:
            dot.set_data([n], [np.interp(n, d["n_E"], y)])
        if self.arrows is not None:
            ux, uy = self.fields.get(k, (np.ma.masked_all(self.arrows.U.shape),) * 2)
            self.arrows.set_UVC(np.ma.masked_invalid(ux), np.ma.masked_invalid(uy))
        self.strip.set_title(self.frame_title(k), fontsize=8, loc="left")


class _Picture(Artist):
    """RGBA pixels [rows from the top, columns, 4] of the figure's size, put under
    everything as they are: figimage would resample and mask them for every frame."""

    zorder = -1  # below the axes

    def __init__(self, rgba):
        super().__init__()
        self.rgba = np.ascontiguousarray(rgba[::-1])  # the renderer's rows go up

    def draw(self, renderer):
        gc = renderer.new_gc()
        renderer.draw_image(gc, 0, 0, self.rgba)
        gc.restore()


def _fixed_layout():
    """Where frames are saved: savefig puts back "no layout engine" by the rcParams, and
    the project style's would bring back constrained layout, redone for every frame; its
    tight bounding box would crop a frame to its axes (the picture under them has no
    extent of its own)."""
    import matplotlib as mpl

    return mpl.rc_context({"figure.autolayout": False, "figure.constrained_layout.use": False,
                           "savefig.bbox": None})


def _with_images(p, c, w, h):
    """Positions wrapped into a periodic box, with the images of disks within a radius of
    an edge, so a disk crossing it is drawn on both sides."""
    p = np.mod(p, [w, h])
    parts, colours = [p], [c]
    for sx in (-w, 0.0, w):
        for sy in (-h, 0.0, h):
            if sx or sy:
                q = p + [sx, sy]
                near = ((q[:, 0] > -1) & (q[:, 0] < w + 1) & (q[:, 1] > -1) & (q[:, 1] < h + 1))
                parts.append(q[near])
                colours.append(c[near])
    return np.concatenate(parts), np.concatenate(colours)


def _save_frames(run_path, paths, snapshots, lag=None, dpi=100):
    """PNGs of the frames of the given snapshot indices (to look at single frames)."""
    data = _load(run_path)
    frames = range(len(data["n_col"]))
    movie = _Movie(data, frames, lag, dpi)
    with _fixed_layout():
        for path, k in zip(paths, snapshots):
            movie.show(k % len(frames))
            movie.fig.savefig(path, dpi=dpi)
