"""Figures of the reproduction: one function per figure, one shared style file.

Every function takes plain arrays and dicts (what the analysis wrote) and returns a
matplotlib Figure; `save` writes it as PDF and PNG with deterministic metadata. Every
figure states the geometry reading, phi, e, N and the number of seeds (`describe`).
Importing this package does not import matplotlib; `use_style()` does.
"""

from __future__ import annotations

from pathlib import Path

STYLE = Path(__file__).with_name("edmd.mplstyle")

# Deterministic files: no creation date in the PDF, no software string in the PNG.
PDF_METADATA = {"CreationDate": None, "Producer": None, "Creator": None}
PNG_METADATA = {"Software": None}
# zlib level 3: the figures' PNGs come out smaller than at PIL's default 6, in 3/5 of the time.
PNG_OPTIONS = {"compress_level": 3}


def use_style():
    """Select the non-interactive backend and the shared style; return pyplot."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from edmd.plots.mathtext_cache import share_parsed_math
    from edmd.plots.text_layout_cache import share_text_layouts

    plt.style.use(STYLE)
    share_parsed_math()
    share_text_layouts()
    return plt


def save(fig, paths):
    """Write `fig` to every path (.pdf or .png), reproducibly byte for byte.

    First every legend inside an axes is cleared of the data (`clear_legends`), whatever
    the data of this run look like, and log axes spanning many decades lose their minor
    ticks (`ticks`).

    The figure is laid out and its tight bounding box found once for all files: with
    bbox_inches="tight" every savefig would run the constrained layout and draw twice,
    which cost more than the drawing itself. While it saves, each axis computes its ticks
    once per state (`tick_memo`)."""
    import matplotlib as mpl

    from edmd.plots.tick_memo import ticks_computed_once
    from edmd.plots.ticks import sparse_log_minor_ticks

    paths = [paths] if isinstance(paths, (str, Path)) else paths
    sparse_log_minor_ticks(fig)
    with ticks_computed_once():
        engine = fig.get_layout_engine()
        bbox = _layout(fig, engine)
        widened = clear_legends(fig, engine)
        if widened is not None:
            bbox = widened
        # Saving without any layout engine: with one (even the "none" placeholder) savefig
        # draws the figure once more; the style's constrained_layout.use would bring one back.
        with mpl.rc_context({"figure.constrained_layout.use": False,
                             "figure.autolayout": False}):
            fig.set_layout_engine(None)
            try:
                for path in map(str, paths):
                    if path.endswith(".pdf"):
                        fig.savefig(path, bbox_inches=bbox, metadata=PDF_METADATA)
                    elif path.endswith(".png"):
                        fig.savefig(path, bbox_inches=bbox, metadata=PNG_METADATA,
                                    pil_kwargs=PNG_OPTIONS)
                    else:
                        raise ValueError(f"{path}: figures are written as .pdf or .png")
            finally:
                fig.set_layout_engine(engine)


def legend_overlaps(ax, renderer) -> bool:
    """True if the legend of `ax` (inside the axes) covers any of its data: a line, a
    marker, an error bar, a filled band or a bar. Shading that spans the whole axes height
    (axvspan, axvline) is a background, not data a legend could avoid, and is ignored."""
    import numpy as np
    from matplotlib.collections import PathCollection
    from matplotlib.path import Path as MPath

    legend = ax.get_legend()
    if legend is None:
        return False
    frame = ax.get_window_extent(renderer)
    box = legend.get_window_extent(renderer)
    if not frame.contains(*box.p0) or not frame.contains(*box.p1):
        return False  # placed outside the axes: nothing of the data to cover
    # Half a line of clearance, so no curve grazes the text.
    box = box.padded(0.5 * legend.prop.get_size_in_points() * renderer.points_to_pixels(1.0))

    def full_height(artist):
        extent = artist.get_window_extent(renderer)
        return extent.height >= frame.height - 1

    def crosses(xy, points_only=False, filled=False):
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        finite = np.isfinite(xy).all(axis=1)
        if points_only:
            return bool(np.any(finite & (xy[:, 0] >= box.x0) & (xy[:, 0] <= box.x1)
                               & (xy[:, 1] >= box.y0) & (xy[:, 1] <= box.y1)))
        # Split at gaps (NaN, or log of a non-positive value) and test each piece.
        breaks = np.flatnonzero(~finite)
        for piece in np.split(xy, breaks):
            piece = piece[np.isfinite(piece).all(axis=1)]
            if len(piece) == 1 and crosses(piece, points_only=True):
                return True
            if len(piece) > 1 and MPath(piece).intersects_bbox(box, filled=filled):
                return True
        return False

    for line in ax.get_lines():
        if not line.get_visible() or full_height(line):
            continue
        xy = line.get_transform().transform(np.column_stack(line.get_data()).astype(float))
        if line.get_linestyle() in ("None", "", " "):
            if crosses(xy, points_only=True):
                return True
        elif crosses(xy):
            return True
    for artist in list(ax.collections) + list(ax.patches):
        if not artist.get_visible() or full_height(artist):
            continue
        if isinstance(artist, PathCollection):  # scatter: the markers' centres
            offsets = artist.get_offset_transform().transform(artist.get_offsets())
            if crosses(offsets, points_only=True):
                return True
            continue
        paths = artist.get_paths() if hasattr(artist, "get_paths") else [artist.get_path()]
        filled = artist.get_fill() if hasattr(artist, "get_fill") else True
        for path in paths:
            if crosses(artist.get_transform().transform(path.vertices), filled=filled):
                return True
    return False


# Where a legend that covers data may go instead, inside its axes: the corners, then the
# middle of the top and bottom edges; tried on the legend's own side first.
LEGEND_PLACES = ("upper right", "upper left", "upper center",
                 "lower left", "lower right", "lower center")


def relocate_legend(ax, renderer) -> bool:
    """Move the legend of `ax`, which covers data, to the first of LEGEND_PLACES (its own
    half of the axes first) where it lies inside the axes and covers none; True if one
    was found, else the legend is left where it was. Legends anchored elsewhere than
    their axes (bbox_to_anchor) are not moved."""
    from matplotlib.legend import Legend

    legend = ax.get_legend()
    frame = ax.get_window_extent(renderer)
    names = {code: name for name, code in Legend.codes.items()}
    placed = names.get(getattr(legend, "_loc", None))  # None: a loc given as coordinates
    if placed is None or legend.get_bbox_to_anchor().bounds != ax.bbox.bounds:
        return False
    side = placed.split()[0]
    for place in sorted(LEGEND_PLACES, key=lambda p: p.split()[0] != side):
        if place == placed:
            continue
        legend.set_loc(place)
        box = legend.get_window_extent(renderer)
        inside = frame.contains(*box.p0) and frame.contains(*box.p1)
        if inside and not legend_overlaps(ax, renderer):
            return True
    legend.set_loc(placed)
    return False


def clear_legends(fig, engine=None, step: float = 0.06, max_steps: int = 60) -> bool:
    """Keep every legend inside an axes off the data: move a legend that covers data to a
    clear place in its axes (`relocate_legend`); where there is none, widen the y range
    on the legend's side (up for a legend in the upper half, down in the lower half) until
    it covers none.

    Fixed legend positions cannot suit every run (a config edit moves the curves); this
    keeps "no legend over data" true for each. Call it on a laid-out figure (`save` does).
    A move leaves the layout as it is; widening changes tick labels, and with them the
    layout: the layout then runs again (`_layout`) and the check repeats, at most three
    rounds. Returns the tight box of the final layout if any axes was widened, else None
    (figures whose legends stayed inside their axes keep their layout)."""
    bbox = None
    for _ in range(3):
        renderer = fig.canvas.get_renderer()
        moved = False
        for ax in fig.axes:
            legend = ax.get_legend()
            if legend is None:
                continue
            if not legend_overlaps(ax, renderer) or relocate_legend(ax, renderer):
                continue
            frame = ax.get_window_extent(renderer)
            upper = legend.get_window_extent(renderer).y0 > frame.y0 + 0.5 * frame.height
            scale = ax.yaxis.get_transform()
            moved = True
            for _ in range(max_steps):
                lo, hi = scale.transform(ax.get_ylim())
                widen = step * (hi - lo)
                lo, hi = (lo, hi + widen) if upper else (lo - widen, hi)
                ax.set_ylim(scale.inverted().transform([lo, hi]))
                if not legend_overlaps(ax, renderer):
                    break
        if not moved:
            break
        bbox = _layout(fig, engine)
    return bbox


def _layout(fig, engine):
    """Run the layout engine once; return what savefig(bbox_inches="tight") would crop to.

    One pass: a second changed no figure but Figs. 1, 6, 7 and S2 by a few pixels (in
    Fig. 7 it pushed the legend onto an axis label), and cost a sixth of the drawing."""
    import matplotlib as mpl

    if engine is not None:
        engine.execute(fig)
    return fig.get_tightbbox().padded(mpl.rcParams["savefig.pad_inches"])


def _restitution(info: dict) -> str:
    """'e = 0.5', with ', r = 0.9' when the normal restitution is not 1."""
    r = info.get("r", 1.0)
    return f"e = {info['e']:g}" + (f", r = {r:g}" if r != 1.0 else "")


def describe(info: dict, seeds: bool = True, multiline: bool = True) -> str:
    """'tight reading, phi = 1.1, e = 0.5, N = 256, 10 seeds' (mathtext; r when r != 1); by
    default on two lines (reading, then parameters), which fits above a narrow panel."""
    text = (f"{info['geometry']} reading" + ("\n" if multiline else ", ")
            + f"$\\phi$ = {info['phi']:g}, {_restitution(info)}, N = {info['n_disks']}")
    if seeds:
        text += f", {info['seeds']} seed" + ("s" if info["seeds"] != 1 else "")
    return text


def describe_pair(paper: dict, control: dict) -> str:
    """Caption of a panel comparing a scene with its elastic control (two lines). A parameter
    the two share is stated once, one they do not share as 'paper vs control'."""

    def both(key, form="{:g}"):
        a, b = form.format(paper[key]), form.format(control[key])
        return a if a == b else f"{a} vs {b}"

    r = both("r") if paper.get("r", 1.0) != 1.0 or control.get("r", 1.0) != 1.0 else None
    geometry = both("geometry", "{}")
    return (f"{geometry} reading\n$\\phi$ = {both('phi')}, "
            f"e = {paper['e']:g} vs {control['e']:g}" + (f", r = {r}" if r else "")
            + f", N = {both('n_disks', '{}')}, {paper['seeds']} + {control['seeds']} seeds")


def figure_text(fig) -> str:
    """The figure's title, then one line per panel: its title and legend entries, joined by
    ' | ' (what a reader is told about the run; the workflow writes it to the figure log)."""

    def flat(texts):
        return " | ".join(t.get_text().replace("\n", " ") for t in texts if t.get_text())

    lines = [flat([fig._suptitle])] if fig._suptitle is not None else []
    for ax in fig.axes:
        legend = ax.get_legend()
        lines.append(flat([ax.title] + (list(legend.get_texts()) if legend else [])))
    lines += [flat(legend.get_texts()) for legend in fig.legends]
    return "\n".join(line for line in lines if line)


def lowest_positive(*arrays) -> float:
    """The smallest positive value of the arrays: where a log axis that shows them starts."""
    import numpy as np

    return float(min(a[a > 0].min() for a in map(np.asarray, arrays)))


def panel_label(ax, letter: str):
    """(a), (b), ... just outside the top-left corner, clear of the data, and raised by a
    tick label's size so a tick label at the top of the axis (Fig. 3's 2.5, or a 10^k with
    its superscript) stays clear of it.
    Regular weight: a bold label was the only bold text, and its font an extra one in
    every PDF."""
    import matplotlib as mpl
    from matplotlib.font_manager import FontProperties

    raise_pt = FontProperties(size=mpl.rcParams["ytick.labelsize"]).get_size_in_points()
    ax.annotate(f"({letter})", xy=(0, 1), xycoords="axes fraction",
                xytext=(-2, 1 + raise_pt), textcoords="offset points", va="bottom", ha="right")
