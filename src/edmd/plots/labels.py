"""What the figures say about their runs: titles stating the run parameters (`describe`,
`describe_pair`), panel labels (a), (b), ..., and the figure's text for the figure log
(`figure_text`)."""

from __future__ import annotations


def _restitution(info: dict) -> str:
    """'e = 0.5', with ', r = 0.9' when the normal restitution is not 1."""
    r = info.get("r", 1.0)
    return f"e = {info['e']:g}" + (f", r = {r:g}" if r != 1.0 else "")


def describe(info: dict, seeds: bool = True, multiline: bool = True) -> str:
    """'tight reading, phi = 1.1, e = 0.5, N = 256, 10 seeds' (mathtext; r when r != 1); by
    default on two lines (reading, then parameters), which fits above a narrow panel."""
    text = (f"{info['geometry']} reading" + ("\n" if multiline else ", ")
            + f"$\\phi$ = {info['phi']:g}, {_restitution(info)}, N = {info['n_disks']}")
    if seeds:
        text += f", {info['seeds']} seed" + ("s" if info["seeds"] != 1 else "")
    return text


def collisions_axis(*infos) -> str:
    """The label of an n_col axis: what n_col counts in the runs shown (config count_walls)."""
    walls = {bool(info.get("count_walls", False)) for info in infos}
    counted = ("disk-disk and wall collisions" if walls == {True} else "disk-disk collisions"
               if walls == {False} else "disk-disk collisions, with wall hits in some runs")
    return f"$n_{{col}}$ ({counted})"


def describe_pair(paper: dict, control: dict) -> str:
    """Caption of a panel comparing a scene with its elastic control (two lines). A parameter
    the two share is stated once, one they do not share as 'paper vs control'."""

    def both(key, form="{:g}"):
        a, b = form.format(paper[key]), form.format(control[key])
        return a if a == b else f"{a} vs {b}"

    r = both("r") if paper.get("r", 1.0) != 1.0 or control.get("r", 1.0) != 1.0 else None
    geometry = both("geometry", "{}")
    return (f"{geometry} reading\n$\\phi$ = {both('phi')}, "
            f"e = {paper['e']:g} vs {control['e']:g}" + (f", r = {r}" if r else "")
            + f", N = {both('n_disks', '{}')}, {paper['seeds']} + {control['seeds']} seeds")


def panel_label(ax, letter: str):
    """(a), (b), ... just outside the top-left corner, clear of the data, and raised by a
    tick label's size so a tick label at the top of the axis (Fig. 3's 2.5, or a 10^k with
    its superscript) stays clear of it.
    Regular weight: a bold label was the only bold text, and its font an extra one in
    every PDF."""
    import matplotlib as mpl
    from matplotlib.font_manager import FontProperties

    raise_pt = FontProperties(size=mpl.rcParams["ytick.labelsize"]).get_size_in_points()
    ax.annotate(f"({letter})", xy=(0, 1), xycoords="axes fraction",
                xytext=(-2, 1 + raise_pt), textcoords="offset points", va="bottom", ha="right")


def figure_text(fig) -> str:
    """The figure's title, then one line per panel: its title and legend entries, joined by
    ' | ' (what a reader is told about the run; the workflow writes it to the figure log)."""

    def flat(texts):
        return " | ".join(t.replace("\n", " ") for t in texts if t)

    lines = [flat([fig.get_suptitle()])]
    for ax in fig.axes:
        legend = ax.get_legend()
        lines.append(flat([ax.get_title()]
                          + ([t.get_text() for t in legend.get_texts()] if legend else [])))
    lines += [flat([t.get_text() for t in legend.get_texts()]) for legend in fig.legends]
    return "\n".join(line for line in lines if line)
