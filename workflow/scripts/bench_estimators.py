"""Benchmark 1: error bar of eps, of the E~ spectral exponent and of the v~_x excess kurtosis
against CPU seconds, at the paper's parameters, for both geometry readings."""

import numpy as np

from edmd.benchmarks.accuracy import estimator_costs, estimator_samples, plain
from edmd.sim.spec import RunSpec
from edmd.plots import save
from edmd.plots.benchmarks import estimator_figure
from edmd.pipeline.files import write_csv
from script_common import redirect_output

redirect_output(snakemake)
p = snakemake.params
rows = []
for reading, scene in p.scenes.items():
    spec = RunSpec.from_dict(scene["spec"])
    # Warm-up: load the compiled kernels before anything is timed.
    estimator_samples(RunSpec(**{**vars(spec), "seed": 0}), 256, [2560])
    samples = {
        seed: estimator_samples(RunSpec(**{**vars(spec), "seed": seed}), scene["transient"],
                                p.lengths, p.sample_every, p.segment_points,
                                p.snapshot_every, p.window)
        for seed in range(p.first_seed, p.first_seed + p.seeds)
    }
    rng = np.random.default_rng(p.first_seed)
    for row in estimator_costs(samples, p.runs, rng, p.subsets, p.sample_every, p.fit_bins):
        rows.append(dict(reading=reading, geometry=spec.geometry, phi=spec.phi,
                         e=spec.tangential_restitution, n_disks=spec.disk_count,
                         transient=scene["transient"], **row))
    paper = [r for r in rows if r["reading"] == reading and r["length"] == p.paper_length
             and r["runs"] == p.paper_runs]
    for r in paper:
        print(f"{reading}: paper protocol ({p.paper_runs} x {p.paper_length}) costs "
              f"{r['cpu_s']:.3f} CPU s: eps {r['eps']:.5g} +- {r['eps_err']:.2g}, slope "
              f"{r['slope']:.3f} +- {r['slope_err']:.3f}, kurtosis {r['kurtosis']:.2f} +- "
              f"{r['kurtosis_err']:.2f}")
write_csv(snakemake.output.table, [plain(r) for r in rows])
save(estimator_figure(rows, p.paper_length, p.paper_runs), snakemake.output.figure)
