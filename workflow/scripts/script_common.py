"""Small helpers shared by the workflow scripts (Snakemake puts this folder on sys.path)."""

import csv
import glob
import os
import re
import sys

import run_guard  # noqa: F401  (a damaged run file is re-simulated on the next run)


def redirect_output(snakemake):
    """Send print() and warnings of the script to its rule log."""
    log = open(snakemake.log[0], "w", buffering=1)
    sys.stdout = sys.stderr = log
    return log


def as_list(value):
    return [value] if isinstance(value, str) else list(value)


def run_files(snakemake, scene):
    """The run files of a scene, ordered by seed, from its batch folders (named input)."""
    files = []
    for folder in as_list(snakemake.input[f"runs_{scene}"]):
        files.extend(glob.glob(os.path.join(folder, "seed*.h5")))
    return sorted(files, key=lambda f: int(re.search(r"seed(\d+)\.h5$", f).group(1)))


def load_runs(snakemake, scene, datasets, attrs=()):
    """Only what a stage needs from each run file of a scene, ordered by seed.

    One dict per run: the named datasets ("snapshots/positions") as arrays and the named
    attributes ("seed" of the file, "counters/wall_hits" of a group) as Python scalars.
    Reading a few datasets with h5py directly is several times cheaper than edmd.io.read_run,
    which loads everything. A missing, truncated or incomplete file raises
    edmd.io.RunFileError (run_guard then removes its batch so it is simulated again).
    """
    return [read_datasets(path, datasets, attrs) for path in run_files(snakemake, scene)]


def read_datasets(path, datasets, attrs=()):
    """The named datasets and attributes of one run file (see load_runs)."""
    from edmd.io import read_datasets as read

    return read(path, datasets, attrs)


def load_npz(path, keys=None):
    """The arrays of an .npz file as a dict (read once: NpzFile re-reads on every access)."""
    import numpy as np

    with np.load(path) as data:
        return {k: data[k] for k in (data.files if keys is None else keys)}


def output_for(paths, scene, name):
    """The output among `paths` that belongs to `scene` (results/analysis/<scene>/<name>)."""
    want = os.path.join("results", "analysis", scene, name)
    for path in as_list(paths):
        if os.path.normpath(path) == os.path.normpath(want):
            return path
    raise KeyError(f"no output {want} among {paths}")


def write_csv(path, rows):
    """Rows (dicts with the same keys) as CSV; floats with full precision."""
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})


def mean_and_error(values):
    """(mean, standard error over independent runs); the error is NaN for one value."""
    import numpy as np

    x = np.asarray(values, dtype=float).ravel()
    if x.size < 2:
        return float(x.mean()), float("nan")
    return float(x.mean()), float(x.std(ddof=1) / np.sqrt(x.size))
