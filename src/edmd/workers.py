"""The tasks of one job on several cores: forked workers that inherit the parent's imports.

A job process pays its imports, numba's start (loading the cached kernels) and matplotlib's
fonts once. Workers forked from it inherit all of that, copy on write, so a job with
`threads: 2` runs its tasks on two cores for the fixed cost of one process. Tasks are handed
out one at a time, longest first, to whichever worker is free, so the cores finish
together. With one worker everything runs in this process, in order.
"""

from __future__ import annotations

import multiprocessing


def run_tasks(function, tasks, workers: int, cost=None, warm_up: bool = False) -> list:
    """[function(task) for task in tasks], computed by `workers` forked processes.

    function: a module-level function (workers find it by name); tasks and results must
    pickle. cost(task): a relative duration, to hand out the longest first. warm_up: run
    the cheapest task here before forking, so that what its first call loads (numba's
    kernels) is loaded once, for all workers. An exception in a task is raised here.
    """
    tasks = list(tasks)
    workers = min(int(workers), len(tasks))
    if workers <= 1:
        return [function(task) for task in tasks]
    weight = (lambda i: cost(tasks[i])) if cost is not None else (lambda i: 0)
    order = sorted(range(len(tasks)), key=lambda i: -weight(i))  # stable: ties keep order
    results = {}
    if warm_up:
        first = order.pop()
        results[first] = function(tasks[first])
    # Fork (not spawn): the point is to inherit the loaded modules. The parent holds no
    # open HDF5 file and runs no thread here.
    pool = multiprocessing.get_context("fork").Pool(min(workers, len(order)))
    try:
        for i, result in zip(order, pool.imap(function, [tasks[i] for i in order],
                                              chunksize=1)):
            results[i] = result
        # Done: the workers end on the pool's sentinel. Pool.terminate (what `with Pool`
        # does) signals them instead, and a worker that inherited a SIGTERM handler
        # (edmd.sim.output_files.exit_on_sigterm) can be caught waiting on the task queue's lock
        # that another held as it was stopped: the join then waits forever.
        pool.close()
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.join()
    return [results[i] for i in range(len(tasks))]
