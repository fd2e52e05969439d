"""Fig. 6: displacement vectors over dn with coarse-grained vorticity."""

import numpy as np

from edmd.plots import save
from edmd.plots.displacement import displacement_figure
from script_common import as_list, redirect_output

redirect_output(snakemake)
data = {}
for (scene, info), path in zip(snakemake.params.scenes.items(), as_list(snakemake.input.fields)):
    data[scene] = dict(np.load(path), info=info)
rows = [dict(paper=data[pair["paper"]], control=data[pair["control"]])
        for pair in snakemake.params.readings.values()]
save(displacement_figure(rows), snakemake.output)
