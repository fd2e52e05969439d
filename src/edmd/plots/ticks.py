"""Minor ticks of log axes: none where an axis spans many decades.

Matplotlib puts eight minor ticks in every decade of a log axis up to ten decades. Across
more than MINOR_TICK_DECADES decades that comb carries no reading a major tick does not
and only crowds the axis.
`save` applies this to every log axis; the locator decides at each draw, so a y range
widened to clear a legend is judged by its final span.
"""

import math

import numpy as np
from matplotlib.ticker import LogLocator

MINOR_TICK_DECADES = 5


class SparseMinorLogLocator(LogLocator):
    """LogLocator of the minor ticks (subs "auto"), with no ticks across more than
    MINOR_TICK_DECADES decades."""

    def __init__(self, base=10.0):
        super().__init__(base=base, subs="auto")

    def tick_values(self, vmin, vmax):
        if vmin > 0 and vmax > 0 and abs(math.log10(vmax / vmin)) > MINOR_TICK_DECADES:
            return np.array([])
        return super().tick_values(vmin, vmax)


def sparse_log_minor_ticks(fig):
    """Give every log axis of `fig` whose minor ticks are matplotlib's default the sparse
    locator (an axis with minor ticks of its own choosing is left alone)."""
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            locator = axis.get_minor_locator()
            if axis.get_scale() == "log" and type(locator) is LogLocator:
                axis.set_minor_locator(SparseMinorLogLocator(base=axis.get_transform().base))
