"""Benchmark 2, one geometry reading: the engine against an extended-precision re-run of the
same initial state (and against the float64 brute-force engine), the divergence of a 1e-12
perturbation, and the agreement of eps and of the collision rate over the ensemble."""

import numpy as np

from edmd.benchmarks import accuracy as A
from edmd.sim import geometry
from edmd.sim.spec import RunSpec
from edmd.pipeline.files import write_csv
from script_common import redirect_output

redirect_output(snakemake)
p = snakemake.params
base = RunSpec.from_dict({**p.spec, "collisions": p.collisions})
e, r, n_disks = base.tangential_restitution, base.normal_restitution, base.disk_count
A.engine_trajectory(RunSpec(**{**vars(base), "collisions": 100}),
                    geometry.initial_state(base), 10)  # warm-up: load the kernels
records, runs = [], []
for seed in range(p.first_seed, p.first_seed + p.seeds):
    row, seed_records = A.accuracy_of_seed(
        RunSpec(**{**vars(base), "seed": seed}), p.record_every, p.threshold, p.perturbation,
        p.fit_lo, p.fit_hi,
        p.brute_force_collisions if seed < p.first_seed + p.brute_force_seeds else 0)
    runs.append(row)
    records += seed_records
    print(f"seed {seed}: horizon {row['horizon']} collisions, lambda {row['lyapunov']:.4g} +- "
          f"{row['lyapunov_err']:.2g} per collision, reference {row['reference_cpu_s']:.1f} s, "
          f"engine {row['engine_cpu_s']:.3f} s", flush=True)
info = dict(reading=p.reading, geometry=base.geometry, phi=base.phi, e=e, n_disks=n_disks,
            collisions=p.collisions, threshold=p.threshold, perturbation=p.perturbation,
            reference_dtype=str(np.finfo(np.longdouble).dtype),
            reference_eps_machine=float(np.finfo(np.longdouble).eps))
write_csv(snakemake.output.runs, [A.plain({**info, **row}) for row in runs])
write_csv(snakemake.output.records,
          [A.plain({"reading": p.reading, **row}) for row in records])
