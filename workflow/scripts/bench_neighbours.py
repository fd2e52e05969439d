"""Benchmark 4: the neighbour search chosen per state, old code against new. The old code is
the `src/` of the baseline commit (params.baseline), extracted with `git archive` into a
temporary folder; both codes run the same states in turn, in alternating order, by
`edmd.benchmarks.throughput.old_new_comparison`; this script only collects them."""

import os
import subprocess
import tarfile
import tempfile

from edmd.benchmarks import throughput as bench
from edmd.benchmarks.accuracy import plain
from edmd.pipeline.files import write_csv
from script_common import redirect_output

redirect_output(snakemake)
p = snakemake.params
root = os.path.abspath(".")
with tempfile.TemporaryDirectory(prefix="edmd-baseline-") as tmp:
    archive = os.path.join(tmp, "src.tar")
    try:
        subprocess.run(["git", "-C", root, "archive", "-o", archive, p.baseline, "src"],
                       check=True, capture_output=True, text=True)
    except (OSError, subprocess.CalledProcessError) as err:
        detail = getattr(err, "stderr", "") or err
        raise SystemExit(f"edmd: cannot extract the baseline code {p.baseline} with git "
                         f"archive ({str(detail).strip()}); run from a git checkout that "
                         "holds that commit")
    with tarfile.open(archive) as tar:
        tar.extractall(tmp, filter="data")
    rows = bench.old_new_comparison(os.path.join(tmp, "src"), os.path.join(root, "src"),
                                    n_values=p.n_values, area_fractions=p.area_fractions,
                                    rounds=p.rounds, melt=p.melt, timed=p.timed)
rows = [dict(baseline=p.baseline, **plain(r)) for r in rows]
write_csv(snakemake.output.table, rows)
with open(snakemake.output.markdown, "w") as f:
    f.write(f"Old: `src/` of {p.baseline}; new: this checkout. M collisions per CPU second, "
            f"best and median of {p.rounds} alternating rounds. Event mix per collision. "
            "|psi6|: hexatic order of the state the new code's last run left (1 in a "
            "perfect triangular crystal, of order N^-1/2 in a fluid).\n\n")
    f.write(bench.old_new_markdown(rows))
