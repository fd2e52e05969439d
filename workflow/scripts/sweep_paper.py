"""results/paper/sweeps.tex: the manuscript's sweep section (edmd.pipeline.claims_map.latex_section),
from the sweep tables and the mechanism numbers."""

from edmd.pipeline.claims_map import latex_section
from edmd.pipeline.files import read_table
from script_common import as_list, redirect_output

FAMILIES = {
    "dissipation": r"$\varepsilon$ over its dilute (molecular-chaos) value $(1-e^2)/2N$, and "
                   r"its relative drift between the halves of the observation (claim: one "
                   "rate)",
    "spectrum": r"slope of the spectrum of $\tilde E$ (claim: $-2$) and its excess over the "
                "shuffled and the drift-aware null models",
    "pdf": r"excess kurtosis of $\tilde v_x$, each snapshot over its own rms, and pooled "
           "(claim: non-Gaussian for $e<1$, Gaussian at $e=1$)",
    "eddies": "vortex number over its shuffled null and over the $e=1$ control (claim: "
              "eddies absent at $e=1$), and the box over the shear-instability length",
    "relaxation": r"single-disk relaxation time $\tau$ (claim: Lorentzian, the same as at "
                  "$e=1$), the clustering (cell-occupancy variance over its ideal-gas value) "
                  "and its growth between the halves",
    "size": "measures against $N$ at the paper's $\\phi$ and $e$, filled markers $e<1$, open "
            "the $e=1$ control, dashed the null model, ringed the paper's point",
}
MAP = ("over $(\\phi, e)$ for both readings and both transients; each cell gives the mean "
       "over seeds, its marker the claim's verdict (o reproduced, x not reproduced, "
       "diamond inconclusive; a dot: more than 2 standard errors from its null); framed: "
       "the paper's point")


def main(snakemake):
    redirect_output(snakemake)
    by_sweep = {s: read_table(path) for s, path in zip(snakemake.params.sweeps,
                                                      as_list(snakemake.input.tables))}
    stats = {r["quantity"]: r["value"] for r in read_table(snakemake.input.stats)}
    figures = {}
    for name in snakemake.params.figures:
        sweep, family = name.rsplit("_", 1)
        what = FAMILIES[family] if family == "size" else f"{FAMILIES[family]}, {MAP}"
        figures[name] = f"Sweep \\texttt{{{sweep.replace('_', chr(92) + '_')}}}: {what}."
    figures["mechanism"] = (
        r"Mechanism: (a) drift of $\varepsilon$ against the growth of clustering, (b) excess "
        r"kurtosis of $\tilde v_x$ against the clustering over its $e=1$ control, (c) the "
        r"eddy measure against the longest box side over half the critical length $L_c$ of "
        r"the shear instability (dashed: predicted onset).")
    with open(snakemake.output[0], "w") as f:
        f.write(latex_section(by_sweep, stats, figures, snakemake.params.sigmas))


if "snakemake" in globals():
    main(snakemake)
