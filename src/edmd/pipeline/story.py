"""The landing page of the HTML report (`snakemake --report`): what the reproduction found, in
a few paragraphs written from the claims table and the scenes' parameters (no number typed
by hand), with links to the figures, the claims and the sweeps.

`story_rst` returns reStructuredText for Snakemake's `report:` workflow description; links
like `fig2_energy.png`_ are the report's own targets (one per file in the report).
"""

from __future__ import annotations

from collections import Counter

from edmd.pipeline.claims import INCONCLUSIVE, NOT_REPRODUCED, REPRODUCED

VERDICTS = (REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE)


def escape(text: str) -> str:
    """Plain text safe inside reStructuredText (no emphasis, substitution or reference)."""
    for char in "\\*|_`":
        text = text.replace(char, "\\" + char)
    return text


def _count(rows) -> str:
    counts = Counter(r["verdict"] for r in rows)
    return ", ".join(f"{counts[v]} {v}" for v in VERDICTS)


def _scene_line(info: dict) -> str:
    return (f"N = {info['n_disks']} disks, phi = {info['phi']:g}, e = {info['e']:g}"
            + (f", r = {info['r']:g}" if info["r"] != 1 else "")
            + f", {info['seeds']} seeds, transient {info['transient']} and "
            f"{info['collisions']} collisions observed")


def _list(rows) -> list[str]:
    return [f"- **{escape(r['claim'])}** ({r['reading']}): {escape(r['measured'])}"
            for r in rows]


def story_rst(claims: list[dict], scenes: dict, readings: dict, figures: list[str],
              movies: list[str] = ()) -> str:
    """The landing page. claims: rows of claims.csv; scenes: {scene: scene_info}; readings:
    config readings; figures: the report's figure PNG names; movies: its movie names."""
    paper = {reading: scenes[pair["paper"]] for reading, pair in readings.items()}
    papers = {pair["paper"] for pair in readings.values()}
    own = [r for r in claims if r["scenes"].split(", ")[0] in papers]
    beyond = [r for r in claims if r not in own]
    out = ["Hard disks with tangentially inelastic collisions: Taguchi & Takayasu (1995), "
           "reproduced", "=" * 90, "",
           "Y-h. Taguchi and H. Takayasu modelled granular matter as hard disks whose collisions "
           "keep the normal relative velocity and damp the tangential one by e. This report "
           "reruns their experiments with an event-driven engine and judges each claim of the "
           "paper against the measured numbers, with error bars over seeds. The paper's box "
           "height has two readings, both run:", ""]
    out += [f"- **{reading}**: {_scene_line(info)}" for reading, info in paper.items()]
    out += ["", "What was found", "--------------", "",
            f"Of the {len(own)} checks of the paper's claims on its own protocol: "
            f"{_count(own)}. Each verdict follows the criterion printed beside it in "
            "claims.csv_ (thresholds from the config's ``claims:``).", ""]
    for verdict, title in ((REPRODUCED, "Reproduced"), (NOT_REPRODUCED, "Not reproduced"),
                           (INCONCLUSIVE, "Inconclusive: the error bars cannot tell")):
        chosen = [r for r in own if r["verdict"] == verdict]
        if chosen:
            out += [f"**{title}**", "", *_list(chosen), ""]
    if beyond:
        out += ["Beyond the paper", "----------------", "",
                "The same claims after a long transient (eps stationary) and for rough disks "
                f"that rotate: {_count(beyond)}; every row is in claims.csv_.", ""]
    out += ["Where to look", "-------------", ""]
    out.append("- The figures, in the paper's numbering: "
               + ", ".join(f"`{name}`_" for name in figures) + ".")
    out.append("- The claims table: claims.csv_ (one row per claim, reading and scene, with the "
               "measured values and the criterion).")
    if movies:
        out.append("- Movies of the runs (disks coloured by their scaled speed): "
                   + ", ".join(f"`{name}`_" for name in movies) + ".")
    else:
        out.append("- Movies of the runs (not in the default target): ``snakemake --cores 2 "
                   "movies``, then ``snakemake --report results/report.html all movies``; "
                   "they play under Movies.")
    out.append("- Where each claim holds over e, phi and N (the sweeps, not in the default "
               "target): ``snakemake --cores 2 sweeps``, then ``snakemake --report "
               "results/report.html all sweeps``.")
    out.append("")
    return "\n".join(out)
