"""Fig. 3: the scaled energy E~ = E exp(eps n_col) with its mean."""

import numpy as np

from edmd.plots import save
from edmd.plots.energy import scaled_energy_figure
from script_common import as_list, redirect_output

redirect_output(snakemake)
series = {}
for (scene, info), path in zip(snakemake.params.scenes.items(), as_list(snakemake.input.series)):
    d = np.load(path)
    series[scene] = dict(n_col=d["n_col"], log_E_scaled=d["log_E_scaled"],
                         transient=int(d["transient"]), info=info)
save(scaled_energy_figure(series), snakemake.output)
