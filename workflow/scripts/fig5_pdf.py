"""Fig. 5: PDF of v~_x, e = 0.5 against e = 1, pooled and per-snapshot normalised."""

import numpy as np

from edmd.plots import save
from edmd.plots.pdf import pdf_figure
from script_common import as_list, redirect_output

redirect_output(snakemake)
data = {}
for (scene, info), path in zip(snakemake.params.scenes.items(), as_list(snakemake.input.pdfs)):
    data[scene] = dict(np.load(path), info=info)
rows = [dict(paper=data[pair["paper"]], control=data[pair["control"]])
        for pair in snakemake.params.readings.values()]
save(pdf_figure(rows), snakemake.output)
