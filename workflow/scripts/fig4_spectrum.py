"""Fig. 4: power spectrum of E~ with fitted slope and the shuffled-increment null."""

import numpy as np

from edmd.plots import save
from edmd.plots.spectrum import spectrum_figure
from script_common import as_list, redirect_output

redirect_output(snakemake)
spectra = {}
for (scene, info), path in zip(snakemake.params.scenes.items(), as_list(snakemake.input.spectra)):
    spectra[scene] = dict(np.load(path), info=info)
save(spectrum_figure(spectra), snakemake.output)
