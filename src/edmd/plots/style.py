"""The one matplotlib style of every figure (edmd.mplstyle) and the backend they draw with."""

from __future__ import annotations

from pathlib import Path

STYLE = Path(__file__).with_name("edmd.mplstyle")


def use_style():
    """Select the non-interactive backend and the shared style; return pyplot."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.style.use(STYLE)
    return plt
