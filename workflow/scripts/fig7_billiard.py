"""Fig. 7: the dispersing billiard at the paper's phi, with one trajectory."""

import numpy as np

from edmd.analysis.billiard import (
    billiard_trajectory,
    cage,
    mean_free_path,
    reachable_area,
    reachable_region,
)
from edmd.plots import save
from edmd.plots.billiard import billiard_figure
from script_common import redirect_output

redirect_output(snakemake)
b = snakemake.params.billiard
angle = np.random.default_rng(b["seed"]).uniform(0, 2 * np.pi)
path = billiard_trajectory(b["phi"], (0.0, 0.0), (np.cos(angle), np.sin(angle)), b["bounces"])
fig = billiard_figure(b["phi"], cage(b["phi"]), reachable_region(b["phi"], 600), path.points,
                      reachable_area(b["phi"]), mean_free_path(b["phi"]))
save(fig, snakemake.output)
