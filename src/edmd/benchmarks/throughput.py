"""Engine benchmarks: throughput against N and area fraction, the brute-force engine for a
ratio, and the event-queue designs against each other. Plain functions returning rows
(dicts), for the pipeline's `benchmarks` target and for interactive use.

Protocol (every function): the kernels are loaded/compiled by a small throw-away run first;
each measured simulation then runs a warm-up stretch (lattice melting, page faults) before
the timed stretch. Time is kernel time only (`Simulation.wall_time`, the compiled event loop)
and, beside it, the CPU time of the calling thread over the same stretch (the machine may be
shared, so the CPU-time rate is the steadier number). The boxes are the paper's: walls, the
tight lattice of lx = ly = sqrt(N) disks, phi solved for the requested area fraction.

How the engine got its speed, and what was tried and rejected: docs/performance.md.
"""

from __future__ import annotations

import hashlib
import math
import resource
import time

import numpy as np

from edmd.sim import geometry
from edmd.sim.engine import Simulation
from edmd.sim.spec import RunSpec

DEFAULT_N = (256, 4096, 65536, 1_000_000)
DEFAULT_AREA_FRACTIONS = (0.39, 0.72)
# Timed collisions per disk: ~0.1-1 s at small N, a few seconds at N = 10^6.
DEFAULT_COLLISIONS_PER_DISK = {256: 4000, 4096: 250, 65536: 16, 1_000_000: 2}


def lattice_phi(lx: int, ly: int, area_fraction: float) -> float:
    """phi of the tight lattice box (walls) with the given area fraction. The paper's
    phi = 1.1 at lx = ly = 16 is area fraction 0.7200."""
    spec = RunSpec(geometry="tight", lx=lx, ly=ly, phi=1.0)
    width, height = geometry.box_size(spec)
    return math.sqrt(lx * ly * math.pi / (area_fraction * width * height))


def lattice_spec(n: int, area_fraction: float, collisions: int, e: float = 0.5,
                 seed: int = 1) -> RunSpec:
    side = math.isqrt(n)
    if side * side != n:
        raise ValueError(f"N = {n}: the lattice benchmark needs a square number of disks")
    phi = lattice_phi(side, side, area_fraction)
    return RunSpec(geometry="tight", lx=side, ly=side, phi=phi, tangential_restitution=e,
                   collisions=collisions, log_energy_stride=0, seed=seed).validate()


def _per_disk(value, n):
    if isinstance(value, dict):
        return value[n] if n in value else value[min(value, key=lambda k: abs(k - n))]
    return value


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # Linux: KiB


def _warm_kernels(queue: str) -> None:
    """Load (or compile) the kernels outside any timed stretch."""
    spec = lattice_spec(16, 0.72, 200)
    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h, queue=queue)
    sim.start()
    sim.run_to(200)


def measure(n: int, area_fraction: float, collisions_per_disk: float,
            warmup_per_disk: float = 0.5, queue: str = "tree", e: float = 0.5,
            seed: int = 1, cell_side: float | None = None) -> dict:
    """One timed simulation: warm up, then time `collisions_per_disk * n` collisions.
    `cell_side`: the engine's cells (None: sized to the density, as in every run)."""
    warm = max(1, int(round(warmup_per_disk * n)))
    timed = max(1, int(round(collisions_per_disk * n)))
    spec = lattice_spec(n, area_fraction, warm + timed, e=e, seed=seed)
    pos, vel, w, h = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, w, h, queue=queue, cell_side=cell_side)
    array_mb = sum(a.nbytes for a in vars(sim).values() if isinstance(a, np.ndarray)) / 2**20
    sim.start()
    sim.run_to(warm)
    before = sim.counters()
    wall0, cpu0 = sim.wall_time, time.thread_time()
    sim.run_to(warm + timed)
    cpu = time.thread_time() - cpu0
    kernel = sim.wall_time - wall0
    after = sim.counters()
    d = {k: after[k] - before[k] for k in after}
    col = d["disk_collisions"]
    digest = hashlib.sha1(np.ascontiguousarray(sim.positions_now()).tobytes()).hexdigest()[:12]
    return {
        "N": n, "area_fraction": round(geometry.area_fraction(n, w, h), 6),
        "phi": spec.phi, "queue": queue, "cell_side": min(sim.cell_grid[2:]),
        "collisions": col,
        "kernel_seconds": kernel, "cpu_seconds": cpu,
        "collisions_per_second": col / kernel if kernel > 0 else math.nan,
        "collisions_per_cpu_second": col / cpu if cpu > 0 else math.nan,
        "events_per_collision": d["events"] / col,
        "stale_per_collision": d["stale_predictions"] / col,
        "cell_crossings_per_collision": d["cell_crossings"] / col,
        "wall_hits_per_collision": d["wall_hits"] / col,
        "array_mb": array_mb, "peak_rss_mb": _peak_rss_mb(),
        "warmup_collisions": warm, "final_positions_sha1": digest,
    }


def engine_throughput(n_values=DEFAULT_N, area_fractions=DEFAULT_AREA_FRACTIONS,
                      collisions_per_disk=DEFAULT_COLLISIONS_PER_DISK,
                      warmup_per_disk=0.5, queue: str = "tree", e: float = 0.5,
                      seed: int = 1, repeats: int = 2) -> list[dict]:
    """Collisions per second for each N and area fraction (walls, tight lattice, e = 0.5).

    `collisions_per_disk` is a number or a dict {N: number} (nearest N is used). Each row
    is the best of `repeats` identical runs by CPU-time rate: on a shared machine a single
    run's rate drifts by 10-20%, and the best run is the least disturbed one.
    `peak_rss_mb` is the process's peak resident memory so far (monotone over the rows:
    run the largest N last); `array_mb` is the exact size of the simulation's arrays."""
    _warm_kernels(queue)
    rows = []
    for n in n_values:
        for eta in area_fractions:
            runs = [measure(n, eta, _per_disk(collisions_per_disk, n),
                            warmup_per_disk=warmup_per_disk, queue=queue, e=e, seed=seed)
                    for _ in range(repeats)]
            best = max(runs, key=lambda r: r["collisions_per_cpu_second"])
            best["repeats"] = repeats
            rows.append(best)
    return rows


def same_state_comparison(n_small: int = 256, n_large: int = 1_000_000,
                          area_fraction: float = 0.72, collisions_per_disk: float = 2,
                          warmup_per_disk: float = 0.5, small_runs: int = 400,
                          large_repeats: int = 2, e: float = 0.5) -> list[dict]:
    """Cost per collision against N at the same dynamical state. The throughput rows time
    N = 256 over thousands of collisions per disk (a cooled, clustered state) but N = 10^6
    over 2 (the young lattice state: more stale predictions, other event mix), so their
    ratio mixes the effect of N with that of the state. Here both sizes run the same
    collisions per disk from the lattice start; the small box repeats from `small_runs`
    seeds to time enough collisions; the large one is the best of `large_repeats` runs (see
    engine_throughput). Rates are kernel-time rates summed over the runs."""
    _warm_kernels("tree")
    rows = []
    for n, runs, repeats in ((n_small, small_runs, 1), (n_large, 1, large_repeats)):
        parts = [max((measure(n, area_fraction, collisions_per_disk,
                              warmup_per_disk=warmup_per_disk, e=e, seed=seed)
                      for _ in range(repeats)), key=lambda r: r["collisions_per_second"])
                 for seed in range(1, runs + 1)]
        col = sum(r["collisions"] for r in parts)
        kernel = sum(r["kernel_seconds"] for r in parts)
        cpu = sum(r["cpu_seconds"] for r in parts)
        rows.append({
            "N": n, "area_fraction": parts[0]["area_fraction"], "phi": parts[0]["phi"],
            "queue": "tree", "collisions": col, "repeats": max(runs, repeats),
            "warmup_collisions": parts[0]["warmup_collisions"],
            "kernel_seconds": kernel, "cpu_seconds": cpu,
            "collisions_per_second": col / kernel,
            "collisions_per_cpu_second": col / cpu if cpu > 0 else math.nan,
            "stale_per_collision": sum(r["stale_per_collision"] * r["collisions"]
                                       for r in parts) / col,
            "events_per_collision": sum(r["events_per_collision"] * r["collisions"]
                                        for r in parts) / col,
        })
    # Kernel time: at N = 256 a fresh run's set-up is comparable to its 640 collisions.
    ratio = rows[0]["collisions_per_second"] / rows[1]["collisions_per_second"]
    for row in rows:
        row["slowdown_large_vs_small"] = ratio
    return rows


def brute_force_throughput(reference_callable, n: int = 256, collisions: int = 300,
                           area_fraction: float = 0.72, e: float = 0.5, seed: int = 1,
                           engine_collisions_per_disk: float = 2000) -> dict:
    """Time `reference_callable(positions, velocities, width, height, e, r, n_collisions)`
    (the tests' brute-force engine) from the same start as the fast engine, and the fast
    engine on that start, for the speed ratio."""
    spec = lattice_spec(n, area_fraction, collisions, e=e, seed=seed)
    pos, vel, w, h = geometry.initial_state(spec)
    cpu0, t0 = time.thread_time(), time.perf_counter()
    reference_callable(pos.copy(), vel.copy(), w, h, e, 1.0, collisions)
    seconds, cpu = time.perf_counter() - t0, time.thread_time() - cpu0
    fast = measure(n, area_fraction, engine_collisions_per_disk, warmup_per_disk=0.0, e=e,
                   seed=seed) if engine_collisions_per_disk else None
    row = {"N": n, "area_fraction": round(geometry.area_fraction(n, w, h), 6),
           "phi": spec.phi, "engine": "brute_force", "collisions": collisions,
           "seconds": seconds, "cpu_seconds": cpu,
           "collisions_per_second": collisions / seconds,
           "collisions_per_cpu_second": collisions / cpu if cpu > 0 else math.nan}
    if fast is not None:
        row["fast_collisions_per_second"] = fast["collisions_per_second"]
        row["speedup"] = fast["collisions_per_second"] / row["collisions_per_second"]
    return row


def queue_comparison(n_values=(256, 65536, 1_000_000), area_fractions=(0.72,),
                     queues=("tree", "heap"), collisions_per_disk=DEFAULT_COLLISIONS_PER_DISK,
                     warmup_per_disk=0.5, repeats: int = 2, e: float = 0.5,
                     seed: int = 1) -> list[dict]:
    """The event-queue designs on identical runs (they pop the same event sequence, so the
    trajectories agree bit for bit: compare `final_positions_sha1`). Runs are interleaved
    `repeats` times and each row keeps the repeat with the best CPU-time rate."""
    for q in queues:
        _warm_kernels(q)
    rows = []
    for n in n_values:
        for eta in area_fractions:
            best = {}
            for _ in range(repeats):
                for q in queues:
                    row = measure(n, eta, _per_disk(collisions_per_disk, n),
                                  warmup_per_disk=warmup_per_disk, queue=q, e=e, seed=seed)
                    if q not in best or (row["collisions_per_cpu_second"]
                                         > best[q]["collisions_per_cpu_second"]):
                        best[q] = row
            reference = best[queues[0]]["collisions_per_cpu_second"]
            for q in queues:
                best[q]["relative_to_" + queues[0]] = (best[q]["collisions_per_cpu_second"]
                                                       / reference)
                best[q]["repeats"] = repeats
                rows.append(best[q])
    return rows




# Old against new: the neighbour-search table. Elastic periodic states run on from the
# lattice (a crystal at 0.72) and the paper's walled inelastic box.
OLD_NEW_N = (256, 4096, 65536, 1_000_000)
OLD_NEW_AREA_FRACTIONS = (0.02, 0.05, 0.45, 0.72)
OLD_NEW_MELT = {256: 50, 4096: 10, 65536: 3, 1_000_000: 1.5}
OLD_NEW_TIMED = {256: 2000, 4096: 200, 65536: 12, 1_000_000: 2}


def _worker(src: str):
    import json
    import os
    import subprocess
    import sys

    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "ab_worker.py")
    env = dict(os.environ, PYTHONPATH=os.path.abspath(src))
    proc = subprocess.Popen([sys.executable, path], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True, env=env)
    ready = json.loads(proc.stdout.readline())
    return proc, ready["ready"]


def old_new_comparison(old_src: str, new_src: str, n_values=OLD_NEW_N,
                       area_fractions=OLD_NEW_AREA_FRACTIONS, rounds: int = 3,
                       melt=OLD_NEW_MELT, timed=OLD_NEW_TIMED, walled: bool = True,
                       log=print) -> list[dict]:
    """Throughput of two codes (their src/ folders) on the same states, one long-lived
    worker process per code (edmd/benchmarks/ab_worker.py): per state and round both codes
    run it, in an order that alternates, `rounds` rounds; each row gives the best and the
    median rate of each code (this machine drifts 10-20% over minutes and may be shared),
    the event mix of the new code's last run (the old one's beside it) and the hexatic
    order |psi_6| of the state that run left (ab_worker.hexatic_order: a fluid or a
    crystal)."""
    import json
    import statistics

    procs = {}
    for code, src in (("old", old_src), ("new", new_src)):
        procs[code] = _worker(src)
        log(f"{code}: {procs[code][1]}")
    states = [dict(n=n, area_fraction=eta, walled=False) for n in n_values for eta in area_fractions]
    if walled and 256 in n_values:
        states.append(dict(n=256, area_fraction=0.72, walled=True))
    runs = {}
    try:
        for r in range(rounds):
            for k, state in enumerate(states):
                request = dict(state, melt=_per_disk(melt, state["n"]),
                               timed=_per_disk(timed, state["n"]))
                for code in (("old", "new") if (r + k) % 2 == 0 else ("new", "old")):
                    proc = procs[code][0]
                    order = code == "new" and r == rounds - 1
                    proc.stdin.write(json.dumps(dict(request, order=order)) + "\n")
                    proc.stdin.flush()
                    row = json.loads(proc.stdout.readline())
                    runs.setdefault(k, {}).setdefault(code, []).append(row)
                    log(f"round {r} {code} {state}: "
                        f"{row['collisions_per_cpu_second'] / 1e6:.3f} M/s")
    finally:
        for proc, _ in procs.values():
            proc.stdin.close()
            proc.wait()
    rows = []
    for k, state in enumerate(states):
        old, new = runs[k]["old"], runs[k]["new"]
        rate = {c: [x["collisions_per_cpu_second"] for x in runs[k][c]] for c in ("old", "new")}
        row = {"N": state["n"], "area_fraction": state["area_fraction"],
               "state": "walls, phi = 1.1, e = 0.5" if state["walled"] else "periodic, elastic",
               "rounds": rounds}
        for c in ("old", "new"):
            row[f"{c}_best"] = max(rate[c])
            row[f"{c}_median"] = statistics.median(rate[c])
        row["ratio_best"] = row["new_best"] / row["old_best"]
        row["ratio_median"] = row["new_median"] / row["old_median"]
        for key in ("events_per_collision", "cell_crossings_per_collision",
                    "stale_per_collision", "list_rebuilds_per_collision", "cell_side",
                    "neighbour_search"):
            row[f"old_{key}"] = old[-1][key]
            row[f"new_{key}"] = new[-1][key]
        row["same_final_positions"] = (old[-1]["final_positions_sha1"]
                                       == new[-1]["final_positions_sha1"])
        row["psi6"] = new[-1]["psi6"]
        rows.append(row)
    return rows


def old_new_markdown(rows) -> str:
    """The comparison as a Markdown table (M collisions per CPU second)."""
    out = ["| N | area fraction | state | search (cell side) | old best | old median | "
           "new best | new median | new/old best | new/old median | events per collision "
           "old -> new | crossings | stale | list rebuilds | \\|psi6\\| | same positions |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(
            f"| {r['N']} | {r['area_fraction']} | {r['state']} | {r['new_neighbour_search']} "
            f"({r['new_cell_side']:.2f}) | {r['old_best'] / 1e6:.3f} | "
            f"{r['old_median'] / 1e6:.3f} | {r['new_best'] / 1e6:.3f} | "
            f"{r['new_median'] / 1e6:.3f} | {r['ratio_best']:.2f} | {r['ratio_median']:.2f} | "
            f"{r['old_events_per_collision']:.2f} -> {r['new_events_per_collision']:.2f} | "
            f"{r['old_cell_crossings_per_collision']:.2f} -> "
            f"{r['new_cell_crossings_per_collision']:.2f} | "
            f"{r['old_stale_per_collision']:.2f} -> {r['new_stale_per_collision']:.2f} | "
            f"{r['new_list_rebuilds_per_collision']:.3f} | {r['psi6']:.2f} | "
            f"{'yes' if r['same_final_positions'] else 'no'} |")
    return "\n".join(out) + "\n"
