"""Ticks computed once per state of an axis while a figure is saved.

matplotlib computes an axis's ticks (locator, formatter, tick positions and labels) each
time anything asks for them: every spine's extent, every tight box of the layout passes,
the siblings' label positions and each draw, about 28 times per axis per saved figure and
a quarter of saving it. The ticks are a function of the axis's view and data limits, the
size of its axes in pixels, the figure's dpi, its locators, formatters and scale, and its
tick parameters. Within `ticks_computed_once`, an axis whose state equals the one it last
computed ticks for returns those ticks, which still carry that state's positions and
labels; any change computes them afresh. Outside the block matplotlib is as it was.
"""

from __future__ import annotations

from contextlib import contextmanager


def _state(axis):
    """What an axis's ticks depend on (the axis's own objects by identity)."""
    return (tuple(axis.get_view_interval()), tuple(axis.get_data_interval()),
            axis.get_minpos(), axis.axes.bbox.bounds, axis.get_figure(root=True).dpi,
            axis.get_scale(), axis.get_major_locator(), axis.get_minor_locator(),
            axis.get_major_formatter(), axis.get_minor_formatter(),
            repr(sorted(axis._major_tick_kw.items())),
            repr(sorted(axis._minor_tick_kw.items())))


@contextmanager
def ticks_computed_once():
    """Within the block, Axis._update_ticks returns the last ticks of an unchanged axis."""
    from matplotlib.axis import Axis

    compute = Axis._update_ticks
    last = {}  # axis -> (state, ticks to draw)

    def update_ticks(self):
        try:
            state = _state(self)
        except AttributeError:  # an axis of another kind: computed every time, as before
            return compute(self)
        found = last.get(self)
        if found is not None and found[0] == state:
            return list(found[1])
        ticks = compute(self)
        last[self] = (state, list(ticks))
        return ticks

    Axis._update_ticks = update_ticks
    try:
        yield
    finally:
        Axis._update_ticks = compute
