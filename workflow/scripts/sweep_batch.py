"""Simulate and analyse one job's points of a sweep, in one process (the first round).

Each point is simulated and analysed as the paper's scenes are (edmd.pipeline.sweep_runs).
A point's run files live in a scratch folder that is removed once its rows are written: the
sweep keeps only tables (one row per point and stage, in the columns of
results/tables/<stage>.csv), and a job pays its imports and JIT once.

With `precision:` the first round's errors size each point's ensemble
(edmd.pipeline.precision.ensemble_size); seeds.csv says how many seeds each point runs, and
a point that needs more keeps its run files under runs/<scene>/ for the job that adds them
(workflow/scripts/sweep_more.py). timing.csv records where the job's time went (imports and
compilation vs simulation and analysis), the input of the sweep benchmark.
"""

import time

START = time.perf_counter()

import os  # noqa: E402
import shutil  # noqa: E402
import tempfile  # noqa: E402
from contextlib import redirect_stdout  # noqa: E402

from edmd import simulate  # noqa: E402
from edmd.pipeline.files import write_csv  # noqa: E402
from edmd.pipeline.precision import ensemble_size  # noqa: E402
from edmd.pipeline.sweep_runs import (  # noqa: E402
    analyse_point,
    errors_of,
    own_measures,
    simulate_seeds,
    write_job_tables,
)
from edmd.sim.spec import RunSpec  # noqa: E402


def main(snakemake):
    p = snakemake.params
    out = snakemake.output.job
    os.makedirs(out, exist_ok=True)
    analysed, timing, sizes = [], [], []
    with open(snakemake.log[0], "w") as log, redirect_stdout(log):
        # Compile (or load) the kernels once, on a tiny run: counted as overhead.
        simulate(RunSpec.from_dict(dict(lx=4, ly=4, collisions=200)))
        ready = time.perf_counter()
        for scene, point in p.points.items():
            scratch = tempfile.mkdtemp(prefix=f"edmd-{scene}.")
            try:
                t0 = time.perf_counter()
                files, collisions = simulate_seeds(point, point["seeds"],
                                                   os.path.join(scratch, scene))
                t1 = time.perf_counter()
                rows, cluster = analyse_point(point, files, scratch, p.disks_per_cell)
                analysed.append((rows, cluster))
                first = len(point["seeds"])
                size = dict(seeds=first, needed=first, limiting=None)
                if p.precision:
                    errors = errors_of(own_measures(scene, point, rows, cluster))
                    size = ensemble_size(errors, first, p.precision, p.max_seeds)
                    if size["seeds"] > first:  # the next round analyses these with its own
                        shutil.move(os.path.join(scratch, scene),
                                    os.path.join(out, "runs", scene))
                sizes.append(dict(scene=scene, first_round=first, seeds=size["seeds"],
                                  needed=size["needed"], limiting=size["limiting"] or ""))
                t2 = time.perf_counter()
            finally:
                shutil.rmtree(scratch, ignore_errors=True)
            timing.append(dict(scene=scene, n_disks=point["info"]["n_disks"],
                               collisions=collisions, simulate_s=t1 - t0, analyse_s=t2 - t1,
                               overhead_s=0.0))
            print(f"{scene}: {collisions} collisions in {t1 - t0:.2f} s, analysis "
                  f"{t2 - t1:.2f} s; seeds {sizes[-1]['seeds']} (needed "
                  f"{sizes[-1]['needed']})", file=log, flush=True)
        write_csv(os.path.join(out, "seeds.csv"), sizes)
        end = time.perf_counter()
        work = sum(t["simulate_s"] + t["analyse_s"] for t in timing)
        # The job's own cost: imports and compilation, and what the points' timings leave
        # out (the seeds table; the other tables are written after it is measured).
        timing.append(dict(scene="(job)", n_disks=0, collisions=0, simulate_s=0.0,
                           analyse_s=0.0, overhead_s=(ready - START) + (end - ready - work)))
        write_job_tables(out, analysed, timing)
        print(f"imports and compilation {ready - START:.2f} s; points {work:.2f} s; rest "
              f"{end - ready - work:.2f} s", file=log)


if "snakemake" in globals():
    main(snakemake)
