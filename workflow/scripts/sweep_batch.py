"""Simulate and analyse one job's points of a sweep, in one process.

The same code as the paper's scenes, batched: each point is simulated by edmd.simulate (as
workflow/scripts/simulate.py does) into run files of the usual layout (edmd.sim.runfile), read back
as the analysis scripts read them and analysed by the same package functions they call (the
`*_protocol` of edmd.analysis.dissipation/spectra/pdf/displacement/lorentzian, their table
rows from edmd.pipeline.rows, with the scripts' random seeds). A point's run files live in a
scratch folder that is removed once its rows are written: the sweep keeps only tables (one
row per point and stage, in the columns of results/tables/<stage>.csv), and a job pays its
imports and JIT once. timing.csv records where the job's time went (imports and compilation
vs simulation and analysis), the input of the sweep benchmark.
"""

import time

START = time.perf_counter()

import os  # noqa: E402
import shutil  # noqa: E402
import tempfile  # noqa: E402

import numpy as np  # noqa: E402

from edmd import simulate  # noqa: E402
from edmd.pipeline import rows as table_rows  # noqa: E402
from edmd.analysis.clustering import clustering_summary  # noqa: E402
from edmd.analysis.displacement import displacement_protocol  # noqa: E402
from edmd.analysis.dissipation import dissipation_protocol  # noqa: E402
from edmd.analysis.lorentzian import single_disk_protocol  # noqa: E402
from edmd.analysis.pdf import pdf_protocol  # noqa: E402
from edmd.analysis.spectra import energy_spectrum_protocol  # noqa: E402
from edmd.sim.runfile import read_datasets  # noqa: E402
from edmd.sim.spec import RunSpec  # noqa: E402
from script_common import record_usage, write_csv  # noqa: E402

STAGES = ("dissipation", "energy_spectrum", "velocity_pdf", "displacement_field",
          "single_disk_spectrum")
# The random seeds of workflow/scripts/energy_spectrum.py and displacement_field.py (a point
# gets the nulls it would get as the only scene of those scripts).
SPECTRUM_SEED, DISPLACEMENT_SEED = 19950101, 19950102


def read_runs(files, datasets, attrs=()):
    return [read_datasets(path, datasets, attrs) for path in files]


def analyse_point(point, files, disks_per_cell) -> tuple[dict, dict | None]:
    """({stage: table row}, clustering row or None) of one point whose run files (ordered by
    seed) are `files`: the stages the analysis rules (workflow/rules/analyse.smk) run for a
    scene recording these observables, and the clustering measure of its snapshots."""
    info, obs, a = point["info"], point["observables"], point["analysis"]
    out, clustering = {}, None
    if "energy" in obs:
        runs = read_runs(files, ["energy/log_E"], ["seed", "collisions_per_second",
                                                  "energy/stride", "counters/wall_hits",
                                                  "counters/disk_collisions"])
        stride = int(runs[0]["energy/stride"])
        log_E = np.array([run["energy/log_E"] for run in runs])
        d = dissipation_protocol(log_E, stride, info["transient"],
                                 a["dissipation"]["windows"])
        out["dissipation"] = table_rows.dissipation_row(
            info, d, table_rows.dissipation_run_rows(runs, d))
        eps = d["eps_runs"]
        if not point["elastic"]:
            s = a["spectrum"]
            spectrum = energy_spectrum_protocol(
                log_E, eps, info["transient"], stride, info["collisions"], s["sample_every"],
                s["window"], s["fit_bins"], s["null_repeats"], s["null_windows"],
                np.random.default_rng(SPECTRUM_SEED))
            out["energy_spectrum"] = table_rows.spectrum_row(info, spectrum)
    if "snapshots" in obs:
        runs = read_runs(files, ["snapshots/n_col", "snapshots/velocities",
                                 "snapshots/log_velocity_unit", "snapshots/positions"],
                         ["seed", "box_width", "box_height"])
        if "energy" in obs:
            snaps = [{k: run[f"snapshots/{k}"] for k in ("n_col", "velocities",
                                                         "log_velocity_unit")} for run in runs]
            pdf = pdf_protocol(snaps, eps, info["transient"], info["collisions"],
                               a["pdf"]["bins"], a["pdf"]["range"])
            out["velocity_pdf"] = table_rows.pdf_row(info, pdf)
        x = a["displacement"]
        fields = [dict(run, n_col=run["snapshots/n_col"], positions=run["snapshots/positions"])
                  for run in runs]
        disp = displacement_protocol(fields, info["transient"], x["lag_snapshots"], x["grid"],
                                     x["shuffles"], x["levels"],
                                     np.random.default_rng(DISPLACEMENT_SEED))
        out["displacement_field"] = table_rows.displacement_row(info, disp,
                                                                x["lag_snapshots"])
        clustering = dict(scene=info["scene"], **clustering_summary(
            ((run["snapshots/n_col"], run["snapshots/positions"], float(run["box_width"]),
              float(run["box_height"])) for run in runs),
            info["transient"], info["collisions"], disks_per_cell))
    if "traces" in obs and "energy" in obs:
        runs = read_runs(files, ["traces/n_col", "traces/velocities",
                                 "traces/log_velocity_unit"], ["seed", "n_disks"])
        traces = [dict(n_disks=run["n_disks"], **{k.split("/")[1]: run[k] for k in run
                                                  if k.startswith("traces/")}) for run in runs]
        lz = single_disk_protocol(traces, eps, dict(n_col=d["n_col"], log_E=log_E),
                                  info["transient"], a["lorentzian"]["segment"])
        out["single_disk_spectrum"] = table_rows.lorentzian_row(info, lz)
    return out, clustering


def main(snakemake):
    record_usage(snakemake)
    p = snakemake.params
    out = snakemake.output.job
    os.makedirs(out, exist_ok=True)
    tables = {name: [] for name in STAGES}
    clustering, timing = [], []
    with open(snakemake.log[0], "w") as log:
        # Compile (or load) the kernels once, on a tiny run: counted as overhead.
        simulate(RunSpec.from_dict(dict(lx=4, ly=4, collisions=200)))
        ready = time.perf_counter()
        for scene, point in p.points.items():
            scratch = tempfile.mkdtemp(prefix=f"edmd-{scene}.")
            try:
                runs = os.path.join(scratch, scene)
                os.makedirs(runs)
                t0 = time.perf_counter()
                collisions = 0
                for seed in point["seeds"]:
                    spec = RunSpec.from_dict({**point["spec"], "seed": seed})
                    simulate(spec, out=os.path.join(runs, f"seed{seed}.h5"))
                    collisions += spec.collisions
                t1 = time.perf_counter()
                files = [os.path.join(runs, f"seed{seed}.h5") for seed in point["seeds"]]
                stages, cluster = analyse_point(point, files, p.disks_per_cell)
                for stage, row in stages.items():
                    tables[stage].append(row)
                if cluster:
                    clustering.append(cluster)
                t2 = time.perf_counter()
            finally:
                shutil.rmtree(scratch, ignore_errors=True)
            timing.append(dict(scene=scene, n_disks=point["info"]["n_disks"],
                               collisions=collisions, simulate_s=t1 - t0, analyse_s=t2 - t1,
                               overhead_s=0.0))
            print(f"{scene}: {collisions} collisions in {t1 - t0:.2f} s, analysis "
                  f"{t2 - t1:.2f} s", file=log, flush=True)
        # A stage no point of the job has gets an empty table (with its digest).
        for stage, rows in tables.items():
            write_csv(os.path.join(out, f"{stage}.csv"), rows)
        write_csv(os.path.join(out, "clustering.csv"), clustering)
        end = time.perf_counter()
        work = sum(t["simulate_s"] + t["analyse_s"] for t in timing)
        # The job's own cost: imports and compilation, then writing the tables.
        timing.append(dict(scene="(job)", n_disks=0, collisions=0, simulate_s=0.0,
                           analyse_s=0.0, overhead_s=(ready - START) + (end - ready - work)))
        write_csv(os.path.join(out, "timing.csv"), timing)
        print(f"imports and compilation {ready - START:.2f} s; points {work:.2f} s; rest "
              f"{end - ready - work:.2f} s", file=log)


if "snakemake" in globals():
    main(snakemake)
