"""The tidy table of one sweep (results/tables/sweep_<name>.csv), from its jobs' stage tables
(the first round's, then the further seeds' of a precision, which replace them), the runs
at equal cooling and, for points that are scenes of the paper, the paper's own tables and
runs."""

import os

from edmd.sim import geometry
from edmd.analysis.clustering import clustering_of_run_files
from edmd.sim.spec import RunSpec
from edmd.pipeline.sweep_runs import TABLE_OF
from edmd.pipeline.sweep_table import COLLISIONS, COOLING, tidy_rows
from edmd.pipeline.files import read_table, rows_by, write_csv
from script_common import as_list, redirect_output


def read_rows(path):
    """{scene: row} of a stage table (a job with no point of a stage leaves it empty)."""
    return rows_by(read_table(path))


def read_folder(folder, tables, clustering):
    for name, stage in TABLE_OF.items():
        tables[name].update(read_rows(os.path.join(folder, f"{stage}.csv")))
    clustering.update(read_rows(os.path.join(folder, "clustering.csv")))


def main(snakemake):
    redirect_output(snakemake)
    p = snakemake.params
    tables = {name: {} for name in TABLE_OF}
    clustering = {}
    for folder in as_list(snakemake.input.jobs):
        read_folder(folder, tables, clustering)
    # Points that are paper scenes: the paper's tables, and clustering from its run files.
    for name in TABLE_OF:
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
    points = [dict(pt, scene=scene, family=COLLISIONS) for scene, pt in p.points.items()]
    # The runs at equal cooling: their source point's box and control, their own lengths.
    for folder in as_list(snakemake.input.cooling):
        read_folder(folder, tables, clustering)
        (run,) = read_table(os.path.join(folder, "cooling.csv"))
        source = p.points[run["source"]]
        info = dict(source["info"], scene=run["scene"], transient=int(run["transient"]),
                    collisions=int(run["collisions"]))
        points.append(dict(source, scene=run["scene"], info=info, reused=False,
                           family=COOLING, cooling_factor=run["factor_used"],
                           reference_n=p.points[run["reference"]]["n_disks"],
                           values=dict(source["values"], cooling_factor=run["factor_used"])))
        boxes[run["scene"]] = boxes[run["source"]]
    # The seeds each point ran (a precision may have added some to its first round).
    for point in points:
        row = tables["dissipation"].get(point["scene"]) or tables["pdf"].get(point["scene"])
        if row:
            point["info"] = dict(point["info"], seeds=int(row["seeds"]))
    rows = tidy_rows(snakemake.wildcards.sweep, points, tables, clustering, boxes,
                     p.thresholds, p.precision)
    write_csv(snakemake.output.table, rows)
    print(f"{len(points)} points, {len(rows)} rows")


if "snakemake" in globals():
    main(snakemake)
