"""Fig. S1: single-disk spectra of v~_x with Lorentzian fits, e = 0.5 against e = 1."""

import numpy as np

from edmd.plots import save
from edmd.plots.lorentzian import lorentzian_figure
from script_common import as_list, redirect_output

redirect_output(snakemake)
data = {}
for (scene, info), path in zip(snakemake.params.scenes.items(), as_list(snakemake.input.spectra)):
    data[scene] = dict(np.load(path), info=info)
rows = [dict(paper=data[pair["paper"]], control=data[pair["control"]])
        for pair in snakemake.params.readings.values()]
save(lorentzian_figure(rows), snakemake.output)
