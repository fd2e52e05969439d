"""One figure (the rules of workflow/rules/figures.smk): its loader in edmd.pipeline.figures,
named like the rule, draws it; its PDF and PNG are written, its titles and legends logged."""

import matplotlib.pyplot as plt

from edmd.pipeline import figures
from edmd.plots import figure_text, save
from script_common import refusing_damaged_inputs

inputs = {k: list(v) if not isinstance(v, str) else [v]
          for k, v in snakemake.input.items() if k != "code"}
with refusing_damaged_inputs():
    fig = getattr(figures, snakemake.rule)(inputs, dict(snakemake.params.items()))
save(fig, list(snakemake.output))
with open(snakemake.log[0], "w") as log:
    print(f"{snakemake.rule}: its titles and legends:\n{figure_text(fig)}", file=log)
plt.close(fig)
