"""A damaged or missing input stops the job with one clear line and is regenerated on the
next run.

Imported by script_common (so by every workflow script). On an uncaught edmd.sim.runfile.RunFileError
(a run file missing, truncated, damaged or incomplete) it removes the batch folder holding
the file, the output of rule simulate; on an uncaught edmd.pipeline.files.DamagedFileError (an
analysis array or table that fails its digest) it removes that file and its digest. The
next `snakemake` call then regenerates exactly what was removed. It exits with one line
naming the file, in the rule log and on the terminal. What may be removed is given by
`watch`: the run files and their batch folders (the rule's params.run_batches, from
workflow/rules/common.smk) and the job's input files; nothing else is ever removed.
"""

import os
import shutil
import sys

_BATCHES = {}
_INPUTS = set()


def watch(batches, inputs=()):
    """{run file: batch folder} and the other input files of the job."""
    _BATCHES.update(batches or {})
    _INPUTS.update(os.path.normpath(f) for f in inputs if os.path.isfile(f))


def _batch_folder(message: str):
    for path, folder in _BATCHES.items():
        if message.startswith(f"{path}: "):
            return folder
    return None


def _input_file(message: str):
    for path in _INPUTS:
        if message.startswith(f"{path}: "):
            return path
    return None


def _say(line):
    for stream in {sys.stderr, sys.__stderr__}:
        try:
            stream.write(line + "\n")
            stream.flush()
        except (OSError, ValueError):
            pass


def _hook(kind, error, tb):
    from edmd.sim.runfile import RunFileError
    from edmd.pipeline.files import DamagedFileError

    if isinstance(error, RunFileError):
        folder = _batch_folder(str(error))
        if folder:
            # Another analysis job may have removed the folder already.
            shutil.rmtree(folder, ignore_errors=True)
            what = str(error).split("; ")[0]
            _say(f"edmd: damaged run file: {what}; removed {folder}: run snakemake again "
                 f"with --forcerun {folder} to simulate that batch anew and rerun what "
                 "depends on it (the rest of the results are kept)")
        else:
            _say(f"edmd: damaged run file: {error}")
    elif isinstance(error, DamagedFileError):
        path = _input_file(str(error))
        if path:
            for name in (path, f"{path}.sha256"):
                try:
                    os.remove(name)
                except OSError:
                    pass
            _say(f"edmd: damaged file: {str(error).split('; ')[0]}; removed it: run "
                 f"snakemake again with --forcerun {path} to regenerate it and what "
                 "depends on it")
        else:
            _say(f"edmd: damaged file: {error}")
    else:
        return _previous(kind, error, tb)
    sys.exit(1)


_previous = sys.excepthook
sys.excepthook = _hook
