"""Simulate and analyse a sweep point's seeds in one process: what the sweep jobs share.

A point is simulated by edmd.simulate into run files of the usual layout (edmd.sim.runfile)
and analysed by the stage functions the analysis rules call (edmd.pipeline.stages), with
the same settings and null seeds. The sweep jobs (workflow/scripts/sweep_batch.py, its
first round; sweep_more.py, the seeds a precision asks for; sweep_cooling.py, the runs at
equal cooling) keep only the rows.
"""

from __future__ import annotations

import math
import os

from edmd.pipeline import stages
from edmd.pipeline.sweep_table import point_measures
from edmd.sim import geometry
from edmd.sim.spec import RunSpec

STAGES = ("dissipation", "energy_spectrum", "velocity_pdf", "displacement_field",
          "single_disk_spectrum")
# The stage tables by the names the sweep table and the claims use.
TABLE_OF = {"dissipation": "dissipation", "spectra": "energy_spectrum", "pdf": "velocity_pdf",
            "displacement": "displacement_field", "lorentzian": "single_disk_spectrum"}


def simulate_seeds(point: dict, seeds, folder: str) -> tuple[list[str], int]:
    """Run files of the point's seeds in `folder` (seed<n>.h5) and the collisions run."""
    from edmd import simulate

    os.makedirs(folder, exist_ok=True)
    files, collisions = [], 0
    for seed in seeds:
        spec = RunSpec.from_dict({**point["spec"], "seed": seed})
        path = os.path.join(folder, f"seed{seed}.h5")
        simulate(spec, out=path)
        files.append(path)
        collisions += spec.collisions
    return files, collisions


def analyse_point(point: dict, files, scratch: str, disks_per_cell: int):
    """({stage: table row}, clustering row or None) of one point whose run files (ordered by
    seed) are `files`: the stages the analysis rules (workflow/rules/analyse.smk) run for a
    scene recording these observables, and the clustering measure of its snapshots."""
    info, obs, a = point["info"], point["observables"], point["analysis"]
    inputs = dict(runs=files, series=os.path.join(scratch, "energy.npz"))
    settings = dict(dissipation=a["dissipation"], energy_spectrum=a["spectrum"],
                    velocity_pdf=a["pdf"], displacement_field=a["displacement"],
                    single_disk_spectrum=a["lorentzian"],
                    clustering=dict(disks_per_cell=disks_per_cell))
    wanted = dict(dissipation="energy" in obs,
                  energy_spectrum="energy" in obs and not point["elastic"],
                  velocity_pdf="energy" in obs and "snapshots" in obs,
                  displacement_field="snapshots" in obs,
                  single_disk_spectrum="energy" in obs and "traces" in obs,
                  clustering="snapshots" in obs)
    out = {}
    for stage, needed in wanted.items():
        if needed:
            params = dict(settings[stage], info=info, spec=point["spec"])
            results = stages.STAGES[stage](inputs, params)
            if stage == "dissipation":  # the energy series the later stages read
                stages.write(results, dict(series=inputs["series"]))
            out[stage] = results["row"][0]
    return {k: v for k, v in out.items() if k != "clustering"}, out.get("clustering")


def write_job_tables(out: str, analysed, timing) -> None:
    """A sweep job's folder: <stage>.csv for every stage (a stage no point has gets an
    empty table), clustering.csv and timing.csv, from each point's (rows, clustering row)
    as analyse_point gives them."""
    from edmd.pipeline.files import write_csv

    tables = {name: [] for name in STAGES}
    clustering = []
    for rows, cluster in analysed:
        for stage, row in rows.items():
            tables[stage].append(row)
        if cluster:
            clustering.append(cluster)
    for stage, rows in tables.items():
        write_csv(os.path.join(out, f"{stage}.csv"), rows)
    write_csv(os.path.join(out, "clustering.csv"), clustering)
    write_csv(os.path.join(out, "timing.csv"), timing)


def mean_log_energy(point: dict, seeds, collisions: int):
    """(n, ensemble-mean ln E(n) - ln E(0)) over `collisions` collisions of the point's run
    for these seeds, recording the energy only (the probes of the runs at equal cooling)."""
    import numpy as np

    from edmd import simulate

    spec = dict(point["spec"], collisions=collisions, snapshot_every=0, snapshot_start=0,
                trace_every=0, trace_start=0, trace_disks=[])
    logs = [simulate(RunSpec.from_dict({**spec, "seed": seed})).log_E for seed in seeds]
    mean = np.mean([log - log[0] for log in logs], axis=0)
    return np.arange(mean.size) * spec["log_energy_stride"], mean


def own_measures(scene: str, point: dict, rows: dict, cluster) -> dict:
    """{measure: (value, error, null)} of a point from its own rows (no control: the
    measures against the control are NaN)."""
    tables = {name: ({scene: rows[stage]} if stage in rows else {})
              for name, stage in TABLE_OF.items()}
    box = geometry.box_size(RunSpec.from_dict({**point["spec"], "seed": 1}))
    return point_measures(dict(point, scene=scene, n_disks=point["info"]["n_disks"]), tables,
                          {scene: cluster} if cluster else {}, box)


def errors_of(measures: dict) -> dict:
    return {m: (err if isinstance(err, float) else math.nan) for m, (_, err, _) in
            measures.items()}
