"""A sweep point observed over the same energy decay as its reference (config
sweeps.<name>.equal_cooling): the point's run lengths and sampling intervals per disk times
(eps N)_reference / (eps N)_point, from the measured eps of both (their dissipation rows),
simulated with the point's seeds and analysed as every point is (edmd.pipeline.sweep_runs).

cooling.csv states the measured eps N of both, the factor asked and the factor used (whole
collisions: edmd.pipeline.precision.cooling_scene) and the lengths run.
"""

import copy
import os
import shutil
import tempfile
from contextlib import redirect_stdout

from edmd.pipeline.files import read_table, rows_by, write_csv
from edmd.pipeline.precision import cooling_scene, equal_cooling_factor
from edmd.pipeline.scenes import run_spec, scene_info
from edmd.pipeline.sweep_runs import STAGES, analyse_point, simulate_seeds
from script_common import as_list


def main(snakemake):
    p = snakemake.params
    out = snakemake.output.job
    os.makedirs(out, exist_ok=True)
    eps = {}
    tables = [*as_list(snakemake.input.paper),
              *(os.path.join(d, "dissipation.csv") for d in as_list(snakemake.input.folders))]
    for path in tables:  # later tables (more seeds) win
        eps.update({scene: row for scene, row in rows_by(read_table(path)).items()})
    source, reference = eps[p.source], eps[p.reference]
    eps_n = source["eps"] * source["n_disks"]
    eps_n_ref = reference["eps"] * reference["n_disks"]
    factor = equal_cooling_factor(eps_n_ref, eps_n)
    scene, used = cooling_scene(p.scene, p.lengths, factor)
    analysis = copy.deepcopy(p.analysis)
    if "observables.energy.stride" in p.lengths:
        analysis["spectrum"]["sample_every"] = round(
            analysis["spectrum"]["sample_every"] * used)
    seeds = int(source["seeds"])
    scene["seeds"] = seeds
    name = p.name
    point = dict(spec=run_spec(scene), info=scene_info(name, scene),
                 observables=sorted(scene["observables"]), elastic=False,
                 analysis=analysis,
                 seeds=list(range(scene["first_seed"], scene["first_seed"] + seeds)))
    tables = {stage: [] for stage in STAGES}
    with open(snakemake.log[0], "w") as log, redirect_stdout(log):
        scratch = tempfile.mkdtemp(prefix=f"edmd-{name}.")
        try:
            files, collisions = simulate_seeds(point, point["seeds"],
                                               os.path.join(scratch, name))
            rows, cluster = analyse_point(point, files, scratch, p.disks_per_cell)
        finally:
            shutil.rmtree(scratch, ignore_errors=True)
        for stage, row in rows.items():
            tables[stage].append(row)
        for stage, rows_ in tables.items():
            write_csv(os.path.join(out, f"{stage}.csv"), rows_)
        write_csv(os.path.join(out, "clustering.csv"), [cluster] if cluster else [])
        write_csv(os.path.join(out, "cooling.csv"), [dict(
            scene=name, source=p.source, reference=p.reference, eps_n=eps_n,
            eps_n_reference=eps_n_ref, factor=factor, factor_used=used,
            transient=scene["transient"], collisions=scene["collisions"], seeds=seeds)])
        print(f"{name}: eps N {eps_n:.4g} against {eps_n_ref:.4g} ({p.reference}): lengths "
              f"x {used:.4g} (asked {factor:.4g}); {collisions} collisions", flush=True)


if "snakemake" in globals():
    main(snakemake)
