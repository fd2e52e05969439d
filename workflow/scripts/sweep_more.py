"""The seeds a precision asks for (config sweeps.<name>.precision): one first-round job's
points that need more, each simulated for its further seeds and analysed over all of them,
sized again from that larger ensemble until its errors meet the targets or it reaches
max_seeds.

seeds.csv of the first round (workflow/scripts/sweep_batch.py) says how many seeds each
point runs; its run files of those points are in its runs/<scene>/. The rows written here
replace the first round's (edmd.pipeline.sweep_runs; results/tables/sweep_<name>.csv
states the seeds of each point and the precision reached).
"""

import os
import shutil
import tempfile
import time
from contextlib import redirect_stdout

from edmd.pipeline.files import read_table
from edmd.pipeline.precision import ensemble_size
from edmd.pipeline.sweep_runs import (
    analyse_point,
    errors_of,
    own_measures,
    simulate_seeds,
    write_job_tables,
)


def main(snakemake):
    p = snakemake.params
    first = snakemake.input.job
    out = snakemake.output.job
    os.makedirs(out, exist_ok=True)
    analysed, timing = [], []
    with open(snakemake.log[0], "w") as log, redirect_stdout(log):
        for size in read_table(os.path.join(first, "seeds.csv")):
            scene, n, done = size["scene"], int(size["seeds"]), int(size["first_round"])
            if n <= done:
                continue
            point = p.points[scene]
            info = point["info"]
            more = range(info["first_seed"] + done, info["first_seed"] + n)
            kept = [os.path.join(first, "runs", scene, f"seed{seed}.h5")
                    for seed in point["seeds"]]
            scratch = tempfile.mkdtemp(prefix=f"edmd-{scene}.")
            files, collisions, simulate_s, analyse_s = kept, 0, 0.0, 0.0
            try:
                # The first round's scatter is itself uncertain: until the errors at n seeds
                # meet the targets (or n reaches the cap), size again and add seeds.
                while True:
                    t0 = time.perf_counter()
                    new, count = simulate_seeds(point, more, os.path.join(scratch, scene))
                    files, collisions = files + new, collisions + count
                    t1 = time.perf_counter()
                    sized = dict(point, info=dict(info, seeds=n))
                    rows, cluster = analyse_point(sized, files, scratch, p.disks_per_cell)
                    simulate_s, analyse_s = simulate_s + t1 - t0, analyse_s + (
                        time.perf_counter() - t1)
                    errors = errors_of(own_measures(scene, sized, rows, cluster))
                    size = ensemble_size(errors, n, p.precision, p.max_seeds)
                    if size["seeds"] <= n:
                        break
                    more = range(info["first_seed"] + n, info["first_seed"] + size["seeds"])
                    n = size["seeds"]
            finally:
                shutil.rmtree(scratch, ignore_errors=True)
            analysed.append((rows, cluster))
            timing.append(dict(scene=scene, n_disks=info["n_disks"], collisions=collisions,
                               simulate_s=simulate_s, analyse_s=analyse_s, overhead_s=0.0))
            print(f"{scene}: {n} seeds ({n - done} more, {collisions} collisions; needed "
                  f"{size['needed']})", flush=True)
        write_job_tables(out, analysed, timing)


if "snakemake" in globals():
    main(snakemake)
