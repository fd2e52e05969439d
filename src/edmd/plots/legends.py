"""Legends off the data: a legend inside an axes may not cover a line, a marker, an error
bar, a band or a bar, whatever the data of this run look like.

Fixed legend places cannot suit every run (a config edit moves the curves): `save` calls
`clear_legends` on the laid-out figure, which moves a legend that covers data to a clear
place of its axes (`relocate_legend`) or, where there is none, widens the y range on the
legend's side. Only public matplotlib API: legends are moved with `Legend.set_loc` and
measured with `get_window_extent`.
"""

from __future__ import annotations

# Where a legend that covers data may go instead, inside its axes: the corners, then the
# middle of the top and bottom edges; tried on the legend's own side first.
LEGEND_PLACES = ("upper right", "upper left", "upper center",
                 "lower left", "lower right", "lower center")
# Every place a legend can be given by name ("best" picks one of them).
_NAMED_PLACES = ("upper right", "upper left", "lower left", "lower right", "center left",
                 "center right", "lower center", "upper center", "center")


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


def _place_of(legend, renderer):
    """The named place (one of _NAMED_PLACES) where `legend` now is, found by putting it
    at each and comparing its box; the legend is left there ("best" becomes the place it
    chose). None, with the legend put back where it was, if it is at none of them (a loc
    given as coordinates)."""
    import numpy as np

    box, anchor = legend.get_window_extent(renderer), legend.get_bbox_to_anchor()
    for place in _NAMED_PLACES:
        legend.set_loc(place)
        if np.allclose(legend.get_window_extent(renderer).bounds, box.bounds, atol=0.5):
            return place
    # A loc (x, y) puts the legend's lower left corner at that fraction of its anchor box.
    legend.set_loc(((box.x0 - anchor.x0) / anchor.width, (box.y0 - anchor.y0) / anchor.height))
    return None


def relocate_legend(ax, renderer) -> bool:
    """Move the legend of `ax`, which covers data, to the first of LEGEND_PLACES (its own
    half of the axes first) where it lies inside the axes and covers none; True if one
    was found, else the legend is left where it was. Legends anchored elsewhere than
    their axes (bbox_to_anchor), or placed by coordinates, are not moved."""
    legend = ax.get_legend()
    if legend.get_bbox_to_anchor().bounds != ax.bbox.bounds:
        return False
    placed = _place_of(legend, renderer)
    if placed is None:
        return False
    frame = ax.get_window_extent(renderer)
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


def clear_legends(fig, step: float = 0.06, max_steps: int = 60) -> bool:
    """Keep every legend inside an axes off the data: move a legend that covers data to a
    clear place in its axes (`relocate_legend`); where there is none, widen the y range
    on the legend's side (up for a legend in the upper half, down in the lower half) until
    it covers none.

    Call it on a laid-out figure (`save` does). Widening changes tick labels, and with them
    the layout: the layout then runs again and the check repeats, at most three rounds.
    Returns True if any axes was widened."""
    widened = False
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
            moved = widened = True
            for _ in range(max_steps):
                lo, hi = scale.transform(ax.get_ylim())
                widen = step * (hi - lo)
                lo, hi = (lo, hi + widen) if upper else (lo - widen, hi)
                ax.set_ylim(scale.inverted().transform([lo, hi]))
                if not legend_overlaps(ax, renderer):
                    break
        if not moved:
            break
        fig.draw_without_rendering()  # the layout of the new tick labels
    return widened
