"""Fig. 2: E(n_col) on a log scale for the paper's run, both geometry readings."""

import numpy as np

from edmd.plots import save
from edmd.plots.energy import energy_figure
from script_common import as_list, redirect_output

redirect_output(snakemake)
series = {}
for (scene, info), path in zip(snakemake.params.scenes.items(), as_list(snakemake.input.series)):
    d = np.load(path)
    series[scene] = dict(n_col=d["n_col"], log_E=d["log_E"], eps=d["eps"],
                         transient=int(d["transient"]), info=info)
save(energy_figure(series), snakemake.output)
