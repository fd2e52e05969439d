"""Power spectrum of E~ (Fig. 4): the paper's sampling, a fitted slope, the shuffled nulls
(edmd.analysis.spectra.energy_spectrum_protocol), for every scene of the stage."""

import numpy as np

from edmd.pipeline.rows import spectrum_row
from edmd.analysis.spectra import energy_spectrum_protocol
from script_common import load_npz, record_usage, redirect_output, save_npz, scene_file, write_csv

redirect_output(snakemake)
record_usage(snakemake)
p = snakemake.params
rng = np.random.default_rng(19950101)
summary = []
for scene, info in p.scenes.items():
    data = load_npz(scene_file(snakemake, snakemake.input.series, scene),
                    ["stride", "transient", "eps", "log_E"])
    s = energy_spectrum_protocol(
        data["log_E"], data["eps"], int(data["transient"]), int(data["stride"]),
        info["collisions"], p.sample_every, p.window, p.fit_bins, p.null_repeats,
        p.null_windows, rng)
    save_npz(scene_file(snakemake, snakemake.output.spectra, scene), **s)
    summary.append(spectrum_row(info, s))
    print(f"{scene}: slope {s['slope']:.3f} +- {s['slope_err']:.3f}, null "
          f"{s['null_slope']:.3f} +- {s['null_slope_err']:.3f}, drift-aware null "
          f"{s['drift_null_slope']:.3f} +- {s['drift_null_slope_err']:.3f}")
write_csv(snakemake.output.table, summary)
