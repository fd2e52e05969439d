"""Axis limits the figures share."""

from __future__ import annotations


def lowest_positive(*arrays) -> float:
    """The smallest positive value of the arrays: where a log axis that shows them starts."""
    import numpy as np

    return float(min(a[a > 0].min() for a in map(np.asarray, arrays)))
