"""Simulate the seed batches of one job (rule simulate or simulate_<k>): one folder per batch,
one run file per seed (docs/run-file.md), on the job's threads (edmd.workers)."""

import os
import time

from edmd import simulate
from edmd.sim.spec import RunSpec
from edmd.sim.output_files import exit_on_sigterm
from edmd.sim.runner import Progress
from edmd.workers import run_tasks
from job_usage import record_usage


def run_seed(task):
    """One seed of one batch; its progress and time go to the job's log."""
    # Checked once, by simulate (the config was checked as a whole before).
    spec = RunSpec(**{**task["spec"], "seed": task["seed"]})
    label = f"{task['folder']} seed {task['seed']}: "
    start = time.perf_counter()
    # Output checked and locked before the run; a finished temporary file renamed into
    # place: no truncated run files.
    simulate(spec, out=task["path"], progress=Progress(spec.collisions, label, LOG))
    print(f"seed {task['seed']}: {spec.collisions} collisions in "
          f"{time.perf_counter() - start:.2f} s -> {task['path']}", file=LOG)


exit_on_sigterm()  # a cancelled job removes its .part files and locks like Ctrl-C
record_usage(snakemake)
with open(snakemake.log[0], "w", buffering=1) as LOG:  # line by line: workers share it
    tasks = []
    folders = snakemake.output.runs
    folders = [folders] if isinstance(folders, str) else folders
    for folder, batch in zip(folders, snakemake.params.batches, strict=True):
        os.makedirs(folder, exist_ok=True)
        tasks += [dict(spec=batch["spec"], seed=seed, path=path, folder=folder)
                  for seed, path in zip(batch["seeds"], batch["files"])]
    # The shortest run first, here: the workers inherit the kernels it loaded.
    run_tasks(run_seed, tasks, snakemake.threads,
              cost=lambda task: task["spec"]["collisions"], warm_up=True)
