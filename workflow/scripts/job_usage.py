"""A job's own record of its wall time, CPU time and peak memory.

Standard library only: the simulation job uses it without depending on the package's table
code (editing that must not rerun simulations). The record is written as edmd.pipeline.files writes
its tables, atomically and with a `sha256sum` digest beside it, which edmd.pipeline.files.read_table
checks.
"""

import atexit
import hashlib
import os
import resource
import time


def record_usage(snakemake):
    """At exit, write the job's wall time, CPU time and peak memory to its named output
    `usage` (a TSV: s, cpu_time, max_rss; what bench_rule_times and sweep_benchmark read).

    The job measures itself: Snakemake's `benchmark:` directive samples the job's
    processes (their /proc smaps) every half second from the main Snakemake process, which
    cost a second of CPU on the two cores of a warm rebuild. The wall time runs from the
    process's start; the CPU time adds the job's forked workers (edmd.workers), which have
    exited by then; max_rss (MB) is the job process's peak plus the largest of its
    workers' peaks."""
    path = snakemake.output.usage
    started = _process_start()

    def write():
        cpu = sum(os.times()[:4])
        rss_kb = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
                  + resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
        data = (f"s\tcpu_time\tmax_rss\n"
                f"{time.time() - started:.4f}\t{cpu:.4f}\t{rss_kb / 1024:.2f}\n").encode()
        digest = f"{hashlib.sha256(data).hexdigest()}  {os.path.basename(path)}\n".encode()
        os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
        for target, content in ((path, data), (f"{path}.sha256", digest)):
            with open(f"{target}.part", "wb") as f:
                f.write(content)
            os.replace(f"{target}.part", target)

    atexit.register(write)


def _process_start() -> float:
    """The epoch time this process started (Linux /proc; else now)."""
    try:
        with open("/proc/self/stat") as f:
            ticks = int(f.read().rsplit(")", 1)[1].split()[19])
        with open("/proc/uptime") as f:
            uptime = float(f.read().split()[0])
        return time.time() - (uptime - ticks / os.sysconf("SC_CLK_TCK"))
    except (OSError, ValueError, IndexError):
        return time.time()
