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


def use_style():
    """Select the non-interactive backend and the shared style; return pyplot."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.style.use(STYLE)
    return plt


def save(fig, paths):
    """Write `fig` to every path (.pdf or .png), reproducibly byte for byte."""
    for path in [paths] if isinstance(paths, (str, Path)) else paths:
        path = str(path)
        if path.endswith(".pdf"):
            fig.savefig(path, metadata=PDF_METADATA)
        elif path.endswith(".png"):
            fig.savefig(path, metadata=PNG_METADATA)
        else:
            raise ValueError(f"{path}: figures are written as .pdf or .png")


def describe(info: dict, seeds: bool = True, multiline: bool = True) -> str:
    """'tight reading, phi = 1.1, e = 0.5, N = 256, 10 seeds' (mathtext); by default on two
    lines (reading, then parameters), which fits above a narrow panel."""
    text = (f"{info['geometry']} reading" + ("\n" if multiline else ", ")
            + f"$\\phi$ = {info['phi']:g}, e = {info['e']:g}, N = {info['n_disks']}")
    if seeds:
        text += f", {info['seeds']} seed" + ("s" if info["seeds"] != 1 else "")
    return text


def describe_pair(paper: dict, control: dict) -> str:
    """Caption of a panel comparing a scene with its elastic control (two lines)."""
    return (f"{paper['geometry']} reading\n$\\phi$ = {paper['phi']:g}, "
            f"e = {paper['e']:g} vs {control['e']:g}, N = {paper['n_disks']}, "
            f"{paper['seeds']} + {control['seeds']} seeds")


def panel_label(ax, letter: str):
    """(a), (b), ... just outside the top-left corner, clear of the data."""
    ax.text(-0.01, 1.01, f"({letter})", transform=ax.transAxes, va="bottom", ha="right",
            fontweight="bold")
