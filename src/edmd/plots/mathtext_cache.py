"""One cache of parsed math strings for all renderers of a process.

Every log tick label ($10^{-3}$) and most titles are math strings, and parsing one costs
about 10 ms. matplotlib caches parses per parser, and every renderer has its own parser:
the layout pass, the PNG and the PDF of each figure each parsed every string again. A
parse depends only on the parser's output type, the string, the dpi, the font and the
hinting, so one cache keyed on those returns what a parse would. The cache is private to
matplotlib: if its shape changes, `share_parsed_math` does nothing.
"""

from __future__ import annotations

import inspect

MATH_CACHE = 4096  # parses kept; the nine figures make about 230
_ARGS = ["self", "s", "dpi", "prop", "antialiased", "load_glyph_flags"]


def share_parsed_math() -> bool:
    """Replace matplotlib's per-parser cache by one shared cache; True if it is in place."""
    from matplotlib import mathtext

    cls = mathtext.MathTextParser
    current = getattr(cls, "_parse_cached", None)
    if getattr(current, "shared_cache", None) is not None:
        return True
    parse = getattr(current, "__wrapped__", None)
    if (parse is None or list(inspect.signature(parse).parameters) != _ARGS
            or not isinstance(getattr(cls("path"), "_output_type", None), str)):
        return False
    parses = {}

    def parse_cached(self, s, dpi, prop, antialiased, load_glyph_flags):
        key = (self._output_type, s, dpi, prop, antialiased, load_glyph_flags)
        if key not in parses:
            if len(parses) >= MATH_CACHE:
                parses.clear()
            parses[key] = parse(self, s, dpi, prop, antialiased, load_glyph_flags)
        return parses[key]

    parse_cached.shared_cache = parses
    parse_cached.replaced = current  # matplotlib's own, for the test that both agree
    cls._parse_cached = parse_cached
    return True
