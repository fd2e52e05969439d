"""Writing a figure: PDF and PNG, reproducible byte for byte."""

from __future__ import annotations

from pathlib import Path

# Deterministic files: no creation date in the PDF, no software string in the PNG.
PDF_METADATA = {"CreationDate": None, "Producer": None, "Creator": None}
PNG_METADATA = {"Software": None}
# zlib level 3: the figures' PNGs come out smaller than at PIL's default 6, in 3/5 of the time.
PNG_OPTIONS = {"compress_level": 3}


def save(fig, paths):
    """Write `fig` to every path (.pdf or .png), reproducibly byte for byte.

    Log axes spanning many decades lose their minor ticks (`ticks`). The figure is laid
    out (its constrained layout) and every legend inside an axes cleared of the data
    (`legends.clear_legends`), whatever the data of this run look like; then savefig writes
    each file, cropped to the figure's tight box (savefig.bbox in edmd.mplstyle)."""
    from edmd.plots.legends import clear_legends
    from edmd.plots.ticks import sparse_log_minor_ticks

    paths = [paths] if isinstance(paths, (str, Path)) else list(paths)
    for path in map(str, paths):
        if not path.endswith((".pdf", ".png")):
            raise ValueError(f"{path}: figures are written as .pdf or .png")
    sparse_log_minor_ticks(fig)
    fig.draw_without_rendering()  # the layout, where the legends are checked
    clear_legends(fig)
    for path in map(str, paths):
        if path.endswith(".pdf"):
            fig.savefig(path, metadata=PDF_METADATA)
        else:
            fig.savefig(path, metadata=PNG_METADATA, pil_kwargs=PNG_OPTIONS)
