"""Time a clean full rebuild of the pipeline, cold and warm, and say where the time goes.

Runs nested `snakemake --cores N --forceall` in a scratch directory that links Snakefile,
workflow/, config/, src/ and profiles/ (the workflow profile) of this checkout (so results/
here is never touched), with the same config files as the calling run:
- cold: NUMBA_CACHE_DIR is an empty directory and results/ does not exist;
- warm (repeated): results/ removed again, the numba cache of the cold run kept;
- noop: everything up to date (Snakemake start-up, DAG, exit alone).
The nested runs write Python bytecode (PYTHONDONTWRITEBYTECODE, which some environments
set, is unset), as a user's Python does. Every Python process of the nested runs loads a
`sitecustomize` hook (PYTHONPATH) that records its wall time, interpreter start-up, time
inside imports and numba compilation, and its CPU time with that of the workers it forked
(edmd.workers); the rest of a job process is simulation, analysis or plotting. Fresh-process
import times of the heavy modules are measured on their own.

Writes pipeline.csv (phase, quantity, value, unit, note) and pipeline_processes.csv (one row
per process of the nested runs).
"""

import csv
import glob
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HOOK = r'''
"""Timing hook for pipeline_timing.py (loaded as sitecustomize via PYTHONPATH)."""
import atexit, builtins, json, os, sys, time

_log = os.environ.get("EDMD_TIMING_LOG")
if _log:
    _t0 = time.perf_counter()

    def _age():
        try:
            with open("/proc/self/stat") as f:
                start = int(f.read().rsplit(")", 1)[1].split()[19])
            with open("/proc/uptime") as f:
                up = float(f.read().split()[0])
            return max(0.0, up - start / os.sysconf("SC_CLK_TCK"))
        except Exception:
            return 0.0

    _startup = _age()
    _state = {"imports": 0.0, "depth": 0, "numba": None}
    _orig_import = builtins.__import__

    def _hook_numba():
        from numba.core import event
        listener = event.TimingListener()
        event.register("numba:compile", listener)
        _state["numba"] = listener

    def _import(*args, **kwargs):
        if _state["depth"]:
            return _orig_import(*args, **kwargs)
        _state["depth"] = 1
        t = time.perf_counter()
        try:
            return _orig_import(*args, **kwargs)
        finally:
            _state["imports"] += time.perf_counter() - t
            _state["depth"] = 0
            if _state["numba"] is None and "numba.core.event" in sys.modules:
                _state["numba"] = False
                _hook_numba()

    builtins.__import__ = _import

    def _done():
        listener = _state["numba"]
        jit = listener.duration if listener and listener.done else 0.0
        record = dict(argv=sys.argv[:3], pid=os.getpid(), ppid=os.getppid(),
                      startup=_startup, wall=_startup + time.perf_counter() - _t0,
                      imports=_state["imports"], jit=jit, cpu=time.process_time(),
                      children_cpu=sum(os.times()[2:4]))
        with open(_log, "a") as f:
            f.write(json.dumps(record) + "\n")

    atexit.register(_done)
'''

IMPORTS = ["", "numpy", "numba", "h5py", "scipy", "scipy.fft", "matplotlib.pyplot", "pandas",
           "numpy, numba, h5py, matplotlib.pyplot, scipy"]


def log(*args):
    print(*args, flush=True)


def children_cpu():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run(cmd, env, cwd, out):
    start = time.perf_counter()
    with open(out, "w") as f:
        proc = subprocess.run(cmd, cwd=cwd, env=env, stdout=f, stderr=subprocess.STDOUT)
    wall = time.perf_counter() - start
    if proc.returncode:
        raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}); see {out}")
    return wall


def kind(argv):
    """What a recorded process was: the snakemake main process or a job script."""
    text = " ".join(argv)
    m = re.search(r"\.snakemake/scripts/tmp[^.]*\.(\w+)\.py", text)
    if m:
        return m.group(1)
    if "snakemake" in text:
        return "snakemake"
    return "other"


def category(name):
    if name == "simulate":
        return "simulate"
    if name.startswith("fig"):
        return "figures"
    if name in ("snakemake", "other"):
        return name
    return "analysis"


def main(snakemake):
    from script_common import redirect_output

    redirect_output(snakemake)
    p = snakemake.params
    root = Path.cwd()
    out_csv = Path(snakemake.output.csv).resolve()
    out_proc = Path(snakemake.output.processes).resolve()
    work = Path(tempfile.mkdtemp(prefix="edmd-pipeline-"))
    for name in ("Snakefile", "workflow", "config", "src", "profiles"):
        (work / name).symlink_to(root / name)
    hook_dir = work / ".timing"
    hook_dir.mkdir()
    (hook_dir / "sitecustomize.py").write_text(HOOK)
    numba_cache = Path(tempfile.mkdtemp(prefix="edmd-numba-cache-"))
    python = sys.executable
    snakemake_bin = str(Path(python).with_name("snakemake"))
    base = [snakemake_bin, "--cores", str(p.cores)]
    for configfile in p.configfiles:
        base += ["--configfile", str(Path(configfile).resolve())]
    env0 = dict(os.environ, NUMBA_CACHE_DIR=str(numba_cache))
    # Python's default, which some environments turn off: compiled modules are kept, as on a
    # user's machine (without it every job recompiles the package's sources).
    env0.pop("PYTHONDONTWRITEBYTECODE", None)
    env0.pop("SNAKEMAKE_PROFILE", None)
    rows, processes = [], []

    def add(phase, quantity, value, unit="s", note=""):
        rows.append(dict(phase=phase, quantity=quantity, value=round(value, 4), unit=unit,
                         note=note))
        log(f"{phase:14} {quantity:34} {value:9.3f} {unit} {note}")

    load = os.getloadavg()[0]
    add("machine", "load_average_1min_before", load, "", f"{os.cpu_count()} CPUs")

    # Fresh-process imports (best of 3): what every job pays before it does anything.
    for module in IMPORTS:
        code = f"import {module}" if module else "pass"
        best = min(
            run([python, "-c", code], env0, work, str(hook_dir / "imports.out"))
            for _ in range(3)
        )
        add("imports", f"python -c '{code}'", best, "s", "fresh process, best of 3")

    def nested(phase, extra, clean):
        if clean:
            shutil.rmtree(work / "results", ignore_errors=True)
        timing_log = hook_dir / f"{phase}.jsonl"
        env = dict(env0, EDMD_TIMING_LOG=str(timing_log),
                   PYTHONPATH=os.pathsep.join(
                       [str(hook_dir)] + [x for x in [os.environ.get("PYTHONPATH")] if x]))
        cpu0 = children_cpu()
        wall = run(base + extra, env, work, str(hook_dir / f"{phase}.out"))
        cpu = children_cpu() - cpu0
        add(phase, "wall", wall, "s", " ".join(["snakemake", "--cores", str(p.cores)] + extra))
        add(phase, "cpu (user+sys, all processes)", cpu, "s",
            f"cpu/{p.cores} = {cpu / p.cores:.1f} s bounds the wall on idle cores from below")
        records = [json.loads(line) for line in timing_log.read_text().splitlines()]
        sums = {}
        for r in records:
            name = kind(r["argv"])
            if category(name) != "snakemake":  # a job's forked workers (edmd.workers)
                r["cpu"] = r.get("cpu", 0.0) + r.get("children_cpu", 0.0)
            rest = r["wall"] - r["startup"] - r["imports"] - r["jit"]
            processes.append(dict(phase=phase, process=name, category=category(name),
                                  wall=round(r["wall"], 4), startup=round(r["startup"], 4),
                                  imports=round(r["imports"], 4), jit=round(r["jit"], 4),
                                  rest=round(rest, 4), cpu=round(r.get("cpu", 0.0), 4)))
            s = sums.setdefault(category(name),
                                dict(n=0, wall=0, startup=0, imports=0, jit=0, cpu=0))
            s["n"] += 1
            for key in ("wall", "startup", "imports", "jit", "cpu"):
                s[key] += r.get(key, 0.0)
        for cat, s in sorted(sums.items()):
            rest = s["wall"] - s["startup"] - s["imports"] - s["jit"]
            add(phase, f"{cat}: processes", s["n"], "")
            add(phase, f"{cat}: process wall (sum)", s["wall"])
            add(phase, f"{cat}: interpreter start-up (sum)", s["startup"])
            add(phase, f"{cat}: imports (sum)", s["imports"])
            add(phase, f"{cat}: numba compile (sum)", s["jit"])
            add(phase, f"{cat}: compute, I/O, plotting (sum)", rest)
            add(phase, f"{cat}: process cpu (sum)", s["cpu"])
        # Simulation proper: the per-seed times the simulate jobs log, and their usage TSVs.
        if not clean:
            return wall
        seeds = 0.0
        for path in glob.glob(str(work / "results/logs/simulate/**/*.log"), recursive=True):
            for m in re.finditer(r"collisions in ([0-9.]+) s", Path(path).read_text()):
                seeds += float(m.group(1))
        if seeds:
            add(phase, "simulate: per-seed run time (sum)", seeds, "s",
                "edmd.simulate calls incl. first-call JIT or cache load")
        bench = 0.0
        for path in glob.glob(str(work / "results/benchmarks/simulate/**/*.tsv"), recursive=True):
            with open(path) as f:
                bench += float(next(csv.DictReader(f, delimiter="\t"))["s"])
        if bench:
            add(phase, "simulate: usage TSV s (sum)", bench, "s", "the job's own record")
        return wall

    try:
        nested("cold", ["--forceall"], clean=True)
        warm = [nested(f"warm{k + 1}", ["--forceall"], clean=True) for k in range(p.repeats)]
        nested("noop", [], clean=False)
        best = min(warm)
        add("summary", "warm clean rebuild (best)", best, "s", f"target {p.target_s:g} s")
        add("summary", "warm target met", float(best < p.target_s), "bool")
    finally:
        shutil.rmtree(numba_cache, ignore_errors=True)
        keep = out_csv.parent / "pipeline_runs"
        shutil.rmtree(keep, ignore_errors=True)
        shutil.copytree(hook_dir, keep, ignore=shutil.ignore_patterns("*.py"))
        shutil.rmtree(work, ignore_errors=True)

    for path, table in ((out_csv, rows), (out_proc, processes)):
        with open(path, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(table[0]))
            writer.writeheader()
            writer.writerows(table)


if "snakemake" in globals():
    main(snakemake)
