"""Small helpers shared by the workflow scripts (Snakemake puts this folder on sys.path)."""

import sys

import run_guard  # a damaged input is removed, so that the next run regenerates it
from edmd.analysis.errors import mean_and_error  # noqa: F401  (the scripts' error bars)
from edmd.pipeline.files import read_table, rows_by, write_csv  # noqa: F401  (the one CSV reader and writer)
from job_usage import record_usage  # noqa: F401  (every job of the default target)


def redirect_output(snakemake):
    """Send print() and warnings of the script to its rule log; let run_guard know the job's
    run files (params.run_batches) and its other inputs (those it may remove when damaged)."""
    run_guard.watch(snakemake.params.get("run_batches"), snakemake.input)
    log = open(snakemake.log[0], "w", buffering=1)
    sys.stdout = sys.stderr = log
    return log


def as_list(value):
    return [value] if isinstance(value, str) else list(value)


def run_files(snakemake, scene):
    """The run files of a scene, ordered by seed (params.runs, from workflow/rules/common.smk)."""
    return list(snakemake.params.runs[scene])


def load_runs(snakemake, scene, datasets, attrs=()):
    """Only what a stage needs from each run file of a scene, ordered by seed.

    One dict per run: the named datasets ("snapshots/positions") as arrays and the named
    attributes ("seed" of the file, "counters/wall_hits" of a group) as Python scalars.
    Reading a few datasets with h5py directly is several times cheaper than edmd.sim.runfile.read_run,
    which loads everything. A missing, truncated or incomplete file raises
    edmd.sim.runfile.RunFileError (run_guard then removes its batch so it is simulated again): an
    ensemble of K seeds gets K runs or stops.
    """
    return [read_datasets(path, datasets, attrs) for path in run_files(snakemake, scene)]


def read_datasets(path, datasets, attrs=()):
    """The named datasets and attributes of one run file (see load_runs)."""
    from edmd.sim.runfile import read_datasets as read

    return read(path, datasets, attrs)


def load_npz(path, keys=None):
    """The arrays of an .npz file of the pipeline as a dict, verified against its digest
    (edmd.pipeline.files: a damaged file raises DamagedFileError naming it; run_guard then removes it)."""
    from edmd.pipeline.files import load_arrays

    return load_arrays(path, keys)


def save_npz(path, **arrays):
    """Write arrays with their digest (edmd.pipeline.files), atomically."""
    from edmd.pipeline.files import save_arrays

    save_arrays(path, **arrays)


def scene_file(snakemake, files, scene):
    """The file of `scene` among `files`, a named input or output listed in the order of
    params.scenes (the rules expand both over the same scenes)."""
    files, scenes = as_list(files), list(snakemake.params.scenes)
    if len(files) != len(scenes):
        raise ValueError(f"{len(files)} files for {len(scenes)} scenes: {files}")
    return files[scenes.index(scene)]
