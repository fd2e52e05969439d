"""The tidy table of one sweep (results/tables/sweep_<name>.csv), from its jobs' stage tables
and, for points that are scenes of the paper, the paper's own tables and runs."""

import os

from edmd.sim import geometry
from edmd.analysis.clustering import clustering_of_run_files
from edmd.sim.spec import RunSpec
from edmd.pipeline.sweep_table import tidy_rows
from edmd.pipeline.files import read_table, rows_by, write_csv
from script_common import as_list, redirect_output

# Stage tables of the analysis rules and of sweep_batch, by the claims' names.
STAGES = {"dissipation": "dissipation", "spectra": "energy_spectrum", "pdf": "velocity_pdf",
          "displacement": "displacement_field", "lorentzian": "single_disk_spectrum"}


def read_rows(path):
    """{scene: row} of a stage table (a job with no point of a stage leaves it empty)."""
    return rows_by(read_table(path))


def main(snakemake):
    redirect_output(snakemake)
    p = snakemake.params
    tables = {name: {} for name in STAGES}
    clustering = {}
    for folder in as_list(snakemake.input.jobs):
        for name, stage in STAGES.items():
            tables[name].update(read_rows(os.path.join(folder, f"{stage}.csv")))
        clustering.update(read_rows(os.path.join(folder, "clustering.csv")))
    # Points that are paper scenes: the paper's tables, and clustering from its run files.
    for name in STAGES:
        key = f"paper_{name}"
        if key in snakemake.input.keys():
            rows = read_rows(snakemake.input[key])
            tables[name].update({s: r for s, r in rows.items() if s in p.reused})
    for scene in p.reused:
        files = p.runs.get(scene, [])
        if files:
            info = p.points[scene]["info"]
            clustering[scene] = dict(scene=scene, **clustering_of_run_files(
                files, info["transient"], info["collisions"], p.disks_per_cell))
    boxes = {scene: geometry.box_size(RunSpec.from_dict({**pt["spec"], "seed": 1}))
             for scene, pt in p.points.items()}
    points = [dict(pt, scene=scene) for scene, pt in p.points.items()]
    rows = tidy_rows(snakemake.wildcards.sweep, points, tables, clustering, boxes,
                     p.thresholds)
    write_csv(snakemake.output.table, rows)
    print(f"{len(points)} points, {len(rows)} rows")


if "snakemake" in globals():
    main(snakemake)
