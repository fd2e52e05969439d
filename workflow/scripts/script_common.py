"""Small helpers of the workflow scripts (Snakemake puts this folder on sys.path)."""

import sys
from contextlib import contextmanager


@contextmanager
def refusing_damaged_inputs():
    """A damaged, missing or misplaced input ends the job with one line that names the file
    and the remedy (edmd.sim.runfile.RunFileError, edmd.pipeline.files.DamagedFileError),
    not a traceback. Nothing is deleted: the remedy says what to delete."""
    from edmd.pipeline.files import DamagedFileError
    from edmd.sim.runfile import RunFileError

    try:
        yield
    except (RunFileError, DamagedFileError) as err:
        sys.exit(f"edmd: {err}")


def redirect_output(snakemake):
    """Send print() and warnings of the script to its rule log."""
    log = open(snakemake.log[0], "w", buffering=1)
    sys.stdout = sys.stderr = log
    return log


def as_list(value):
    return [value] if isinstance(value, str) else list(value)


def benchmark_rows(path):
    """The rows of a TSV written by Snakemake's `benchmark:` directive, numbers as floats
    (its "NA" as nan)."""
    import pandas as pd

    return pd.read_csv(path, sep="\t", na_values=["NA", "-"]).to_dict("records")
