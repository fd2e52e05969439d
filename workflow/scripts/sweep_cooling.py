"""A sweep point observed over the same energy decay as its reference (config
sweeps.<name>.equal_cooling), then analysed as every point is (edmd.pipeline.sweep_runs).

eps falls as the disks cluster, so the lengths are read off ln E itself
(edmd.pipeline.precision): the reference's dissipation row gives the mean ln E it lost over
its transient and over its observation; probe runs of the point (a few
of its seeds, the energy only, as long as the ratio of eps N suggests and doubled until they
get there) give the collisions at which the point has lost as much. Large systems cool far
more slowly once they cluster (N = 4096 in the tight box: ln E falls by 18 only after about
6000 collisions per disk, against 60 at N = 256), so these runs take the scene's seeds (the
first round of a precision), not the seeds the precision added. cooling.csv states the
drops, the probes and the lengths run.
"""

import os
import shutil
import tempfile
import time
from contextlib import redirect_stdout

from edmd.pipeline.files import read_table, rows_by, write_csv
from edmd.pipeline.precision import collisions_to_drop, cooling_lengths, equal_cooling_factor
from edmd.pipeline.scenes import run_spec, scene_info
from edmd.pipeline.sweep_runs import (analyse_point, mean_log_energy, simulate_seeds,
                                      write_job_tables)
from script_common import as_list

# The probes hold about this many disks in all. Once clustered, ln E varies from seed to seed
# (at N = 4096 one probe seed left the ten seeds' mean drop at 8.5 against the reference's
# 11.5; the table's log_drop shows it), but probing with all ten cooled them further, until
# one seed stalled (a jammed cluster) after 3e7 events.
PROBE_DISKS = 4096
LONGEST = 256  # the probes stop at this many times the point's own run


def seeds_of(scene: dict, count: int):
    return list(range(scene["first_seed"], scene["first_seed"] + count))


def main(snakemake):
    p = snakemake.params
    out = snakemake.output.job
    os.makedirs(out, exist_ok=True)
    rows_of = {}
    tables = [*as_list(snakemake.input.paper),
              *(os.path.join(d, "dissipation.csv") for d in as_list(snakemake.input.folders))]
    for path in tables:  # later tables (more seeds) win
        rows_of.update(rows_by(read_table(path)))
    source, reference = rows_of[p.source], rows_of[p.reference]
    # How far the reference cooled, mean over its seeds (its dissipation row).
    drop_transient = reference["log_drop_transient"]
    drop_end = drop_transient + reference["log_drop"]
    with open(snakemake.log[0], "w") as log, redirect_stdout(log):
        t0 = time.perf_counter()
        # How long the point takes to cool as far: probes from the ratio of eps N, doubled.
        factor = equal_cooling_factor(reference["eps"] * reference["n_disks"],
                                      source["eps"] * source["n_disks"])
        own = p.scene["transient"] + p.scene["collisions"]
        length = max(own, round(factor * own))
        n_disks = p.scene["lx"] * p.scene["ly"]
        probes = seeds_of(p.scene, min(-(-PROBE_DISKS // n_disks), int(source["seeds"])))
        while True:
            n, log_e = mean_log_energy(p.point, probes, length)
            end = collisions_to_drop(n, log_e, drop_end)
            if end is not None:
                break
            if length >= LONGEST * own:
                raise RuntimeError(
                    f"{p.source}: ln E fell by {-log_e[-1]:.3g} in {length} collisions, not the "
                    f"{drop_end:.3g} of {p.reference}; no run at equal cooling within "
                    f"{LONGEST}x its own length")
            length *= 2
        start = collisions_to_drop(n, log_e, drop_transient)
        scene, used = cooling_lengths(p.scene, p.lengths, start, end - start)
        t1 = time.perf_counter()
        seeds = p.scene["seeds"]  # the first round: these runs are 10-100x longer
        scene["seeds"] = seeds
        analysis = dict(p.point["analysis"], spectrum=dict(p.point["analysis"]["spectrum"]))
        stride = "observables.energy.stride"
        if stride in p.lengths:  # the spectrum's samples scale with the energy stride
            analysis["spectrum"]["sample_every"] = (
                analysis["spectrum"]["sample_every"] // p.scene["observables"]["energy"]["stride"]
                * scene["observables"]["energy"]["stride"])
        name = p.name
        point = dict(spec=run_spec(scene), info=scene_info(name, scene),
                     observables=sorted(scene["observables"]), elastic=False,
                     analysis=analysis, seeds=seeds_of(scene, seeds))
        scratch = tempfile.mkdtemp(prefix=f"edmd-{name}.")
        try:
            files, collisions = simulate_seeds(point, point["seeds"],
                                               os.path.join(scratch, name))
            t2 = time.perf_counter()
            rows, cluster = analyse_point(point, files, scratch, p.disks_per_cell)
            t3 = time.perf_counter()
        finally:
            shutil.rmtree(scratch, ignore_errors=True)
        # The probes count as simulation.
        write_job_tables(out, [(rows, cluster)], [dict(
            scene=name, n_disks=scene["lx"] * scene["ly"], collisions=collisions,
            simulate_s=t2 - t0, analyse_s=t3 - t2, overhead_s=0.0)])
        write_csv(os.path.join(out, "cooling.csv"), [dict(
            scene=name, source=p.source, reference=p.reference,
            reference_drop_transient=drop_transient, reference_drop_end=drop_end,
            eps_n=source["eps"] * source["n_disks"],
            eps_n_reference=reference["eps"] * reference["n_disks"], eps_factor=factor,
            probe_seeds=len(probes), probe_collisions=length, transient=scene["transient"],
            collisions=scene["collisions"], factor_used=used, seeds=seeds)])
        print(f"{name}: {p.reference} loses {drop_transient:.3g} of ln E in its transient, "
              f"{drop_end:.3g} by its end; {p.source} as much after {start} and {end} "
              f"collisions (probes {t1 - t0:.1f} s); observation x {used:.4g} (eps N ratio "
              f"{factor:.4g}); {collisions} collisions", flush=True)


if "snakemake" in globals():
    main(snakemake)
