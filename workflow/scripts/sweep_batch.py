"""Simulate and analyse one job's points of a sweep, in one process.

The same code as the paper's scenes, batched: each point is simulated by edmd.simulate (as
workflow/scripts/simulate.py does) into run files of the usual layout (edmd.sim.runfile) and
analysed by the stage functions the analysis rules call (edmd.pipeline.stages), with the
same settings and null seeds. A point's run files live in a scratch folder that is removed
once its rows are written: the sweep keeps only tables (one row per point and stage, in the
columns of results/tables/<stage>.csv), and a job pays its imports and JIT once.
timing.csv records where the job's time went (imports and compilation vs simulation and
analysis), the input of the sweep benchmark.
"""

import time

START = time.perf_counter()

import os  # noqa: E402
import shutil  # noqa: E402
import tempfile  # noqa: E402
from contextlib import redirect_stdout  # noqa: E402

from edmd import simulate  # noqa: E402
from edmd.pipeline import stages  # noqa: E402
from edmd.pipeline.files import write_csv  # noqa: E402
from edmd.sim.spec import RunSpec  # noqa: E402

STAGES = ("dissipation", "energy_spectrum", "velocity_pdf", "displacement_field",
          "single_disk_spectrum")


def analyse_point(point, files, scratch, disks_per_cell) -> tuple[dict, dict | None]:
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


def main(snakemake):
    p = snakemake.params
    out = snakemake.output.job
    os.makedirs(out, exist_ok=True)
    tables = {name: [] for name in STAGES}
    clustering, timing = [], []
    with open(snakemake.log[0], "w") as log, redirect_stdout(log):
        # Compile (or load) the kernels once, on a tiny run: counted as overhead.
        simulate(RunSpec.from_dict(dict(lx=4, ly=4, collisions=200)))
        ready = time.perf_counter()
        for scene, point in p.points.items():
            scratch = tempfile.mkdtemp(prefix=f"edmd-{scene}.")
            try:
                runs = os.path.join(scratch, scene)
                os.makedirs(runs)
                t0 = time.perf_counter()
                collisions = 0
                for seed in point["seeds"]:
                    spec = RunSpec.from_dict({**point["spec"], "seed": seed})
                    simulate(spec, out=os.path.join(runs, f"seed{seed}.h5"))
                    collisions += spec.collisions
                t1 = time.perf_counter()
                files = [os.path.join(runs, f"seed{seed}.h5") for seed in point["seeds"]]
                stages_rows, cluster = analyse_point(point, files, scratch, p.disks_per_cell)
                for stage, row in stages_rows.items():
                    tables[stage].append(row)
                if cluster:
                    clustering.append(cluster)
                t2 = time.perf_counter()
            finally:
                shutil.rmtree(scratch, ignore_errors=True)
            timing.append(dict(scene=scene, n_disks=point["info"]["n_disks"],
                               collisions=collisions, simulate_s=t1 - t0, analyse_s=t2 - t1,
                               overhead_s=0.0))
            print(f"{scene}: {collisions} collisions in {t1 - t0:.2f} s, analysis "
                  f"{t2 - t1:.2f} s", file=log, flush=True)
        # A stage no point of the job has gets an empty table.
        for stage, rows in tables.items():
            write_csv(os.path.join(out, f"{stage}.csv"), rows)
        write_csv(os.path.join(out, "clustering.csv"), clustering)
        end = time.perf_counter()
        work = sum(t["simulate_s"] + t["analyse_s"] for t in timing)
        # The job's own cost: imports and compilation, then writing the tables.
        timing.append(dict(scene="(job)", n_disks=0, collisions=0, simulate_s=0.0,
                           analyse_s=0.0, overhead_s=(ready - START) + (end - ready - work)))
        write_csv(os.path.join(out, "timing.csv"), timing)
        print(f"imports and compilation {ready - START:.2f} s; points {work:.2f} s; rest "
              f"{end - ready - work:.2f} s", file=log)


if "snakemake" in globals():
    main(snakemake)
