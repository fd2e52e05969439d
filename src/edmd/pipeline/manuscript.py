"""Every number the manuscript quotes, as LaTeX, generated from results/ (none typed by hand).

`manuscript_files` turns the analysis and claims tables and the scenes' parameters into three
files for paper/ms.tex (the paper_numbers rule writes them):
- numbers.tex: `\\val{table}{row}{column}` looks a number up (an undefined one stops the
  build), `\\valpm{table}{row}{column}` gives "value +- error" when the table has a
  `column_err`, `\\verdict{reading}{claim}` the computed verdict of a claim;
- claims_table.tex: the claims table (results/tables/claims.csv) as a longtable;
- verdicts.tex: the claims grouped by verdict, for "what is and is not reproduced".

Tables: the analysis tables (rows by scene), `claims` (rows `<reading>-<claim id>`),
`scene` (what every caption states), `spec` (the run parameters of each scene), `geometry`
(box and area fraction per scene, and per reading at phi = 1), `analysis`, `thresholds`,
`figures` (config), `summary` (verdict counts), and `text`: phrases that depend on the
parameters (rows `paper`, `control`: e, r, phi, N, ... stated once when both readings share
them; a row per reading: `phase`, where its area fraction lies among the hard-disk phases).
"""

from __future__ import annotations

import math
import re

VERDICTS = ("reproduced", "not reproduced", "inconclusive")
# Claim ids, from the claim text when claims.csv has no `id` column (first match wins).
CLAIM_IDS = (
    ("lorentz", "lorentzian"),
    ("null", "null"),
    ("spectrum", "spectrum"),
    ("pdf", "pdf"),
    ("eddy", "eddy"),
    ("exponential", "exponential"),
    ("dissipation rate", "rate"),
)
DIGITS = {"r_squared_min": 4, "r_squared_mean": 4, "value": 4}


# ----------------------------------------------------------------------------- formatting
def number(text):
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        return float(text)
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def _sci(mantissa, exponent):
    return f"{mantissa}\\times 10^{{{exponent}}}"


def fmt(value, digits=3):
    """A float as LaTeX math: integers plainly, else `digits` significant figures."""
    if not math.isfinite(value):
        return "\\text{n/a}"
    if value == int(value) and abs(value) < 1e6:
        return str(int(value))
    text = f"{value:.{digits}e}" if 0 < abs(value) < 1e-2 else f"{value:.{digits}g}"
    if "e" in text:
        text = f"{value:.{digits - 1}e}"
        mantissa, exponent = text.split("e")
        return _sci(mantissa, int(exponent))
    return text


def fmt_pm(value, error):
    """value +- error, the error to two significant figures, the value to the same place."""
    if not (math.isfinite(value) and math.isfinite(error)) or error <= 0:
        return fmt(value)
    exponent = math.floor(math.log10(abs(value))) if value != 0 else 0
    scientific = exponent < -2 or exponent >= 4
    scale = 10.0**exponent if scientific else 1.0
    v, e = value / scale, error / scale
    places = min(max(0, 1 - math.floor(math.log10(e))), 8)
    text = f"{v:.{places}f} \\pm {e:.{places}f}"
    return f"({text})\\times 10^{{{exponent}}}" if scientific else text


def escape(text):
    out = []
    for ch in str(text):
        out.append(
            {
                "\\": "\\textbackslash{}",
                "&": "\\&",
                "%": "\\%",
                "$": "\\$",
                "#": "\\#",
                "_": "\\_",
                "{": "\\{",
                "}": "\\}",
                "~": "\\textasciitilde{}",
                "^": "\\textasciicircum{}",
            }.get(ch, ch)
        )
    return "".join(out)


# Phrases of the claims table written as mathematics (applied before escaping the rest).
PROSE_MATH = [
    (r"1/f\^2", r"$1/f^2$"),
    (r" ~ ", r" $\propto$ "),
    (r"E~", r"$\tilde E$"),
    (r"v~_x", r"$\tilde v_x$"),
    (r"n_col", r"$n_\mathrm{col}$"),
    (r"dn = \d+ x \d+", lambda m: "$\\delta n = {}\\times {}$".format(*m.split()[2::2])),
    (r"R\^2", r"$R^2$"),
    (r"\(1-e\^2\)/\(2N\)", r"$(1-e^2)/(2N)$"),
    (r"\beps\b", r"$\varepsilon$"),
    (r"\btau\b", r"$\tau$"),
    (r"±", r"$\pm$"),
    (r">=", r"$\ge$"),
    (r"<=", r"$\le$"),
    (r">", r"$>$"),
    (r"<", r"$<$"),
    (r"(?<![\w.])-(?=\d)", r"$-$"),
    (r"(\d)e([+-]\d+)", lambda m: _exponent(m)),  # 3.6e-05 -> 3.6 x 10^-5
]
_PROSE = re.compile("|".join(f"(?P<g{k}>{p})" for k, (p, _) in enumerate(PROSE_MATH)))


def _exponent(m):
    digits, exponent = re.fullmatch(r"(\d)e([+-]\d+)", m).groups()
    return f"{digits}$\\times 10^{{{int(exponent)}}}$"


def prose(text):
    """Plain text from a table cell as LaTeX: known symbols typeset, the rest escaped."""
    out, last = [], 0
    for m in _PROSE.finditer(text):
        out.append(escape(text[last : m.start()]))
        latex = PROSE_MATH[int(m.lastgroup[1:])][1]
        out.append(latex(m.group(0)) if callable(latex) else latex)
        last = m.end()
    out.append(escape(text[last:]))
    return "".join(out)


# ----------------------------------------------------------------------------- tables
def claim_id(row):
    if row.get("id"):
        return row["id"]
    text = row["claim"].lower()
    for key, name in CLAIM_IDS:
        if key in text:
            return name
    return re.sub(r"[^a-z]+", "-", text).strip("-")[:24]


class Numbers:
    def __init__(self):
        self.entries = {}

    def put(self, table, row, column, latex):
        self.entries[f"{table}:{row}:{column}"] = latex

    def put_value(self, table, row, column, value, digits=None):
        x = number(value)
        if x is None:
            self.put(table, row, column, escape(value))
        else:
            self.put(table, row, column, f"\\ensuremath{{{fmt(x, digits or DIGITS.get(column, 3))}}}")

    def put_row(self, table, row, values):
        for column, value in values.items():
            if isinstance(value, dict):
                self.put_row(table, row, {f"{column}.{k}": v for k, v in value.items()})
                continue
            if isinstance(value, (list, tuple)):
                value = ", ".join(str(v) for v in value)
            self.put_value(table, row, column, value)
            err = values.get(f"{column}_err")
            if err is not None and number(value) is not None and number(err) is not None:
                self.put(table, row, f"{column} pm",
                         f"\\ensuremath{{{fmt_pm(number(value), number(err))}}}")

    def tex(self):
        lines = [
            "% Generated by the paper_numbers rule from results/tables and the config; do not edit.",
            "\\makeatletter",
            "\\newcommand{\\val}[3]{\\ifcsname rn@#1@#2@#3\\endcsname"
            "\\csname rn@#1@#2@#3\\endcsname\\else"
            "\\errmessage{paper_numbers: no number #1:#2:#3 in numbers.tex}\\fi}",
            "\\newcommand{\\valpm}[3]{\\val{#1}{#2}{#3 pm}}",
            "\\newcommand{\\verdict}[2]{\\textbf{\\val{claims}{#1-#2}{verdict}}}",
        ]
        for key in sorted(self.entries):
            table, row, column = key.split(":", 2)
            lines.append(
                f"\\expandafter\\def\\csname rn@{table}@{row}@{column}\\endcsname"
                f"{{{self.entries[key]}}}"
            )
        lines.append("\\makeatother")
        return "\n".join(lines) + "\n"


def geometry_rows(specs):
    """Box and area fraction of each scene, and of each reading at phi = 1."""
    from edmd.sim.geometry import area_fraction, box_size
    from edmd.sim.spec import RunSpec

    rows = {}
    for scene, spec in specs.items():
        for label, phi in ((scene, spec["phi"]), (f"{spec['geometry']}-phi1", 1.0)):
            # Not validated: phi = 1 is the jammed packing a run may not start from.
            s = RunSpec(**{**spec, "phi": phi, "seed": 1})
            width, height = box_size(s)
            rows[label] = dict(width=width, height=height, phi=phi, n_disks=s.disk_count,
                               area_fraction=area_fraction(s.disk_count, width, height))
    return rows


# Hard-disk phases by area fraction (Bernard and Krauth 2011): liquid below 0.700, liquid and
# hexatic in coexistence up to 0.716, hexatic up to 0.720, solid above.
def phase_note(area_fraction):
    """Where an area fraction lies among the hard-disk phases, as a phrase for the text."""
    if abs(area_fraction - 0.72) <= 0.01:
        return "near the hard-disk hexatic/solid boundary"
    if area_fraction < 0.700:
        return "where hard disks are liquid"
    if area_fraction < 0.716:
        return "where hard disks are liquid and hexatic in coexistence"
    return "where hard disks are solid"


# Parameters the text states for both readings at once: (key of the scene info or run spec,
# its symbol in the text; None: a plain count).
BOTH = (("e", "e"), ("r", "r"), ("phi", "\\phi"), ("n_disks", "N"), ("seeds", None),
        ("transient", None), ("collisions", None), ("snapshot_every", None))


def both_readings(values):
    """{reading: value} as text: the value once if every reading has it, else each with its
    reading, e.g. '$\\phi=1.3$ (tight), $\\phi=1.1$ (literal)'."""
    return {key: _both({reading: v[key] for reading, v in values.items()}, symbol)
            for key, symbol in BOTH}


def _both(by_reading, symbol):
    def one(value):
        x = fmt(float(value))
        return f"${symbol}={x}$" if symbol else f"\\ensuremath{{{x}}}"

    if len(set(by_reading.values())) == 1:
        return one(next(iter(by_reading.values())))
    return ", ".join(f"{one(v)} ({escape(reading)})" for reading, v in by_reading.items())


def prose_rows(p, geometry):
    """Phrases of the text that hold only for some parameters, chosen from the run's."""
    rows = {}
    for role in ("paper", "control"):
        values = {reading: {**p.specs[pair[role]], **p.scenes[pair[role]]}
                  for reading, pair in p.readings.items()}
        rows[role] = both_readings(values)
    paper_r = {float(p.scenes[pair["paper"]]["r"]) for pair in p.readings.values()}
    rows["paper"]["r_note"] = ("elastic, as in the original" if paper_r == {1.0}
                               else "the original has $r=1$")
    for reading, pair in p.readings.items():
        rows[reading] = dict(phase=phase_note(geometry[pair["paper"]]["area_fraction"]))
    rows["spectrum"] = dict(window=escape(str(p.analysis["spectrum"]["window"]).capitalize()))
    return rows


def claims_table(rows):
    lines = [
        "% Generated by the paper_numbers rule from results/tables/claims.csv; do not edit.",
        "\\begin{footnotesize}\\setlength{\\tabcolsep}{3pt}",
        "\\begin{longtable}{@{}p{0.19\\textwidth}p{0.065\\textwidth}p{0.39\\textwidth}"
        "p{0.17\\textwidth}>{\\raggedright\\arraybackslash}p{0.125\\textwidth}@{}}",
        "\\caption{\\claimscaption}\\label{tab:claims}\\\\",
        "\\toprule claim & reading & measured & criterion & verdict\\\\ \\midrule\\endfirsthead",
        "\\toprule claim & reading & measured & criterion & verdict\\\\ \\midrule\\endhead",
        "\\bottomrule\\endfoot",
    ]
    previous = None
    for row in rows:
        if previous is not None and row["claim"] != previous:
            lines.append("\\addlinespace")
        claim = prose(row["claim"]) if row["claim"] != previous else ""
        lines.append(
            f"{claim} & {escape(row['reading'])} & {prose(row['measured'])} & "
            f"{prose(row['reference'])} & \\textbf{{{escape(row['verdict'])}}}\\\\"
        )
        previous = row["claim"]
    lines += ["\\end{longtable}", "\\end{footnotesize}"]
    return "\n".join(lines) + "\n"


def verdict_list(rows):
    lines = ["% Generated by the paper_numbers rule from results/tables/claims.csv; do not edit.",
             "\\begin{description}"]
    for verdict in VERDICTS:
        chosen = [r for r in rows if r["verdict"] == verdict]
        lines.append(f"\\item[{verdict.capitalize()} ({len(chosen)} of {len(rows)}).]")
        if not chosen:
            lines.append("none.")
            continue
        claims = {}
        for r in chosen:
            claims.setdefault(r["claim"], []).append(r["reading"])
        lines.append("; ".join(f"{prose(c)} ({', '.join(escape(x) for x in readings)} "
                               f"reading{'s' if len(readings) > 1 else ''})"
                               for c, readings in claims.items()) + ".")
    lines.append("\\end{description}")
    return "\n".join(lines) + "\n"


def manuscript_files(tables: dict, claims: list[dict], p) -> dict:
    """{"numbers", "claims", "verdicts"}: the text of the three files. tables: {name: rows}
    of the analysis tables; claims: the rows of claims.csv; p: the scenes' parameters
    (attributes scenes, specs, readings, analysis, figures, thresholds)."""
    numbers = Numbers()
    for table, rows in tables.items():
        for row in rows:
            numbers.put_row(table, row["scene"], row)
    for row in claims:
        key = f"{row['reading']}-{claim_id(row)}"
        numbers.put_row("claims", key, row)
        for column in ("claim", "measured", "reference"):
            numbers.put("claims", key, column, prose(row[column]))
    for reading in sorted({r["reading"] for r in claims}) + ["all"]:
        chosen = [r for r in claims if reading in ("all", r["reading"])]
        numbers.put_row("summary", reading, {
            v.replace(" ", "_"): sum(r["verdict"] == v for r in chosen) for v in VERDICTS
        } | {"claims": len(chosen)})
    for scene, info in p.scenes.items():
        numbers.put_row("scene", scene, info)
    geometry = geometry_rows(p.specs)
    for scene, values in geometry.items():
        numbers.put_row("geometry", scene, values)
    for scene, spec in p.specs.items():
        numbers.put_row("spec", scene, spec)
    for row, phrases in prose_rows(p, geometry).items():
        for column, latex in phrases.items():
            numbers.put("text", row, column, latex)
    for reading, pair in p.readings.items():
        numbers.put_row("readings", reading, pair)
    for table, values in (("analysis", p.analysis), ("figures", p.figures)):
        for row, entries in values.items():
            numbers.put_row(table, row, entries)
    numbers.put_row("thresholds", "claims", p.thresholds)
    return dict(numbers=numbers.tex(), claims=claims_table(claims),
                verdicts=verdict_list(claims), count=len(numbers.entries))
