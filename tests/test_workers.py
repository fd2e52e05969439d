"""edmd.workers: a job's tasks on forked workers, results in task order, longest first."""

import os

import pytest

from edmd.workers import run_tasks


def _pid_and_square(x):
    return os.getpid(), x * x


def _fail_on_three(x):
    if x == 3:
        raise ValueError("task 3 failed")
    return x


def test_results_come_back_in_task_order_from_other_processes():
    tasks = list(range(8))
    results = run_tasks(_pid_and_square, tasks, workers=2, cost=lambda x: x % 3)
    assert [square for _, square in results] == [x * x for x in tasks]
    pids = {pid for pid, _ in results}
    assert os.getpid() not in pids and 1 <= len(pids) <= 2


def test_warm_up_runs_the_cheapest_task_here_and_the_rest_in_workers():
    costs = {0: 5, 1: 1, 2: 9, 3: 7}
    results = run_tasks(_pid_and_square, list(costs), workers=2, cost=costs.get, warm_up=True)
    here = [task for task, (pid, _) in zip(costs, results) if pid == os.getpid()]
    assert here == [1]
    assert [square for _, square in results] == [x * x for x in costs]


def test_one_worker_runs_everything_here_in_order():
    results = run_tasks(_pid_and_square, [3, 1, 2], workers=1, cost=lambda x: x)
    assert results == [(os.getpid(), 9), (os.getpid(), 1), (os.getpid(), 4)]


def test_a_failing_task_raises_here():
    with pytest.raises(ValueError, match="task 3 failed"):
        run_tasks(_fail_on_three, range(6), workers=2)


def test_workers_with_a_sigterm_handler_end_without_hanging():
    # The simulation job installs exit_on_sigterm before forking; stopping idle workers by
    # signal (what `with Pool` does) could leave one waiting forever on the task queue's
    # lock. 100 rounds hung within seconds that way; they end when the workers are closed.
    import subprocess
    import sys

    code = ("from edmd.sim.output_files import exit_on_sigterm; exit_on_sigterm()\n"
            "from edmd.workers import run_tasks\n"
            "for _ in range(100):\n"
            "    assert run_tasks(abs, range(-4, 4), 2) == [4, 3, 2, 1, 0, 1, 2, 3]\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr
