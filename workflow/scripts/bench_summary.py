"""The benchmarks' headline numbers (results/benchmarks/summary.md) from their CSVs."""

import datetime
import os
import platform

from edmd.benchmarks.summary import summary_markdown
from edmd.pipeline.files import read_table
from script_common import redirect_output


def machine() -> str:
    """CPU model and count of this machine, and the date the engine benchmark was written."""
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            model = next(line.split(":", 1)[1].strip() for line in f
                         if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    when = datetime.datetime.fromtimestamp(os.path.getmtime(snakemake.input.engine),
                                           datetime.timezone.utc)
    return f"{model}, {os.cpu_count()} logical CPUs; engine benchmark of {when:%Y-%m-%d}"


redirect_output(snakemake)
p = snakemake.params
text = summary_markdown(
    read_table(snakemake.input.engine), read_table(snakemake.input.accuracy),
    read_table(snakemake.input.estimators),
    {kind: read_table(path)[0] for kind, path in zip(p.kinds, snakemake.input.stress)},
    p.paper_length, p.paper_runs, machine=machine(),
    neighbours=read_table(snakemake.input.neighbours))
with open(snakemake.output[0], "w") as f:
    f.write(text)
print(text)
