"""One seed of one scene (rule simulate): its run file (docs/run-file.md), progress in the log."""

import sys

from edmd import simulate
from edmd.sim.engine import SimulationError
from edmd.sim.output_files import exit_on_sigterm
from edmd.sim.runner import Progress
from edmd.sim.spec import RunSpec

exit_on_sigterm()  # a cancelled job removes its .part file and lock as on Ctrl-C
spec = RunSpec(**{**snakemake.params.spec, "seed": int(snakemake.wildcards.seed)})
with open(snakemake.log[0], "w", buffering=1) as log:
    # The output is checked and locked before the run, and a finished temporary file is
    # renamed into place: no truncated run files.
    try:
        run = simulate(spec, out=snakemake.output[0],
                       progress=Progress(spec.collisions, f"{snakemake.output[0]}: ", log))
    except SimulationError as err:  # a physical failure (a jammed packing, collapse): one line
        sys.exit(f"edmd: {snakemake.output[0]}: {err}")
    print(f"{spec.collisions} collisions at {run.attrs['collisions_per_second']:,.0f} per "
          "second", file=log)
