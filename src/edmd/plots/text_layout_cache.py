"""One cache of laid-out text for all renderers of a process.

matplotlib lays out a text (its lines, their sizes, the rotated box) again every time it
measures or draws it: each constrained-layout pass, the tight box, the PDF and the PNG, for
every tick label, title and legend entry. That was a fifth of drawing the figures. The
layout is a function of what the text says and how (string, font, alignment, rotation,
line spacing), of the figure's dpi and of the kind of renderer that measures it, and of
the style's fonts; not of where the text sits. One cache keyed on those returns what a new
layout would. Texts that wrap (their layout depends on their position) are laid out as
before. The method is private to matplotlib: if its shape changes, `share_text_layouts`
does nothing.
"""

from __future__ import annotations

import inspect

LAYOUT_CACHE = 4096  # layouts kept; the seven figures of a figure job make about 450
# Style keys the size of a text depends on besides its own properties.
_STYLE_KEYS = ("font.family", "font.sans-serif", "font.serif", "font.monospace",
               "mathtext.fontset", "mathtext.default", "text.hinting", "text.hinting_factor",
               "text.parse_math", "text.usetex")
# The private state of a Text that its layout reads (checked before the cache goes in).
_TEXT_STATE = ("_fontproperties", "_linespacing", "_horizontalalignment",
               "_verticalalignment", "_parse_math", "_get_multialignment")


def _renderer_kind(renderer):
    """The class that measures text (the PDF backend wraps its renderer in another)."""
    inner = getattr(renderer, "_renderer", None)
    return type(renderer), type(inner) if inner is not None else None


def share_text_layouts() -> bool:
    """Cache Text._get_layout across texts and renderers; True if the cache is in place."""
    import matplotlib as mpl
    from matplotlib.text import Text

    current = Text._get_layout
    if getattr(current, "shared_cache", None) is not None:
        return True
    probe = Text()
    if (list(inspect.signature(current).parameters) != ["self", "renderer"]
            or not all(hasattr(probe, name) for name in _TEXT_STATE)):
        return False
    style_keys = [key for key in _STYLE_KEYS if key in mpl.rcParams]
    layouts = {}

    def _get_layout(self, renderer):
        if self.get_wrap():
            return current(self, renderer)
        style = tuple(str(mpl.rcParams[key]) for key in style_keys)
        key = (_renderer_kind(renderer), getattr(renderer, "dpi", None),
               self.get_figure(root=True).dpi, self.get_text(), self.get_usetex(),
               self._linespacing, self._get_multialignment(), self.get_rotation(),
               self.get_rotation_mode(), self._horizontalalignment,
               self._verticalalignment, self._parse_math, style)
        found = layouts.get((key, self._fontproperties))
        if found is None:
            if len(layouts) >= LAYOUT_CACHE:
                layouts.clear()
            bbox, lines, corner = current(self, renderer)
            # Stored under a copy: FontProperties is mutable and hashes by its state.
            found = layouts[key, self._fontproperties.copy()] = (bbox.frozen(), tuple(lines),
                                                                 corner)
        bbox, lines, corner = found
        return bbox.frozen(), list(lines), corner

    _get_layout.shared_cache = layouts
    _get_layout.replaced = current  # matplotlib's own, for the test that both agree
    Text._get_layout = _get_layout
    return True
