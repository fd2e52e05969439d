"""Figures of the reproduction: one function per figure, one shared style file.

Every figure function takes plain arrays and dicts (what the analysis wrote) and returns a
matplotlib Figure; `save` writes it as PDF and PNG with deterministic metadata. Every
figure states the geometry reading, phi, e, N and the number of seeds (`describe`).
Importing this package does not import matplotlib; `use_style()` does.

Shared by the figures:
    style    use_style, STYLE (edmd.mplstyle)
    labels   describe, describe_pair, panel_label, figure_text
    limits   lowest_positive
    legends  clear_legends, relocate_legend, legend_overlaps, LEGEND_PLACES
    ticks    sparse_log_minor_ticks (no minor-tick comb across many decades)
    output   save, PDF_METADATA, PNG_METADATA, PNG_OPTIONS

The figures: box (Fig. 1), energy (Figs. 2, 3), spectrum (Fig. 4), pdf (Fig. 5),
displacement (Fig. 6), billiard (Fig. 7), lorentzian (Fig. S1), rotation (Fig. S2),
sweeps (the sweep maps) and benchmarks (the benchmark figures).
"""

from edmd.plots.labels import describe, describe_pair, figure_text, panel_label
from edmd.plots.legends import LEGEND_PLACES, clear_legends, legend_overlaps, relocate_legend
from edmd.plots.limits import lowest_positive
from edmd.plots.output import PDF_METADATA, PNG_METADATA, PNG_OPTIONS, save
from edmd.plots.style import STYLE, use_style

__all__ = ["LEGEND_PLACES", "PDF_METADATA", "PNG_METADATA", "PNG_OPTIONS", "STYLE",
           "clear_legends", "describe", "describe_pair", "figure_text", "legend_overlaps",
           "lowest_positive", "panel_label", "relocate_legend", "save", "use_style"]
