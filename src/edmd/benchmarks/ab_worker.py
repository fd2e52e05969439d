"""One side of an old-against-new throughput comparison (throughput.old_new_comparison).

Run as a script with PYTHONPATH set to one code's src/ (this file imports nothing of the
package it sits in, so it runs the same against an older checkout, whose modules had other
paths). Loads the kernels, prints one JSON line {"ready": <edmd path>}, then answers each
JSON request on stdin with one JSON row on stdout:
{"n", "area_fraction", "walled"} plus "melt" and "timed" collisions per disk. The state:
the periodic tight lattice of sqrt(N) x sqrt(N) disks at that area fraction, elastic (e = r
= 1), melted for `melt` collisions per disk; or, with "walled", the paper's box (walls,
phi = 1.1, e = 0.5). Only the timed stretch is timed (CPU time of this thread). With
"order", the row also gives |psi_6| of the final state (`hexatic_order`), which tells a
melted state from a crystal.
"""

import hashlib
import json
import math
import sys
import time

import numpy as np

try:
    from edmd.sim import geometry
    from edmd.sim.engine import Simulation
    from edmd.sim.spec import RunSpec
except ImportError:  # the package layout before edmd.sim
    from edmd import geometry
    from edmd.engine import Simulation
    from edmd.model import RunSpec


def state_spec(n: int, area_fraction: float, walled: bool, collisions: int):
    side = math.isqrt(n)
    if walled:
        return RunSpec(geometry="tight", lx=side, ly=side, phi=1.1,
                       tangential_restitution=0.5, collisions=collisions,
                       log_energy_stride=0, seed=1).validate()
    # Periodic tight lattice: area fraction pi / (2 sqrt(3) phi^2).
    phi = math.sqrt(math.pi / (2.0 * math.sqrt(3.0) * area_fraction))
    return RunSpec(geometry="tight", lx=side, ly=side, phi=phi, boundary="periodic",
                   tangential_restitution=1.0, normal_restitution=1.0,
                   collisions=collisions, log_energy_stride=0, seed=1).validate()


def hexatic_order(pos, width: float, height: float, periodic: bool) -> float:
    """|psi_6| = |<exp(6 i theta_jk)>| over every disk's six nearest neighbours: about 1 in
    a perfect triangular crystal, 0.6-0.9 in a thermalised one, of order N^(-1/2) in a
    fluid."""
    from scipy.spatial import cKDTree

    box = np.array([width, height])
    p = np.mod(pos, box) if periodic else np.asarray(pos)
    p = np.where(p >= box, 0.0, p)  # np.mod can round up to the box length
    _, nb = cKDTree(p, boxsize=box if periodic else None).query(p, k=7)
    bond = p[nb[:, 1:]] - p[:, None, :]
    if periodic:
        bond -= box * np.round(bond / box)
    return float(abs(np.exp(6j * np.arctan2(bond[..., 1], bond[..., 0])).mean()))


def measure(request: dict) -> dict:
    n = request["n"]
    melt = int(round(request["melt"] * n))
    timed = int(round(request["timed"] * n))
    spec = state_spec(n, request["area_fraction"], request.get("walled", False), melt + timed)
    pos, vel, width, height = geometry.initial_state(spec)
    sim = Simulation(spec, pos, vel, width, height)
    sim.start()
    sim.run_to(melt)
    before = sim.counters()
    cpu0 = time.thread_time()
    sim.run_to(melt + timed)
    cpu = time.thread_time() - cpu0
    after = sim.counters()
    d = {k: after[k] - before[k] for k in after}
    col = d["disk_collisions"]
    final = sim.positions_now()
    digest = hashlib.sha1(np.ascontiguousarray(final).tobytes()).hexdigest()
    order = (hexatic_order(final, width, height, spec.boundary == "periodic")
             if request.get("order") else None)
    return {
        "collisions": col, "cpu_seconds": cpu,
        "collisions_per_cpu_second": col / cpu if cpu > 0 else math.nan,
        "events_per_collision": d["events"] / col,
        "cell_crossings_per_collision": d["cell_crossings"] / col,
        "stale_per_collision": d["stale_predictions"] / col,
        "wall_hits_per_collision": d["wall_hits"] / col,
        "list_rebuilds_per_collision": d.get("list_rebuilds", 0) / col,
        "neighbour_search": getattr(sim, "neighbour_search", "block"),
        "cell_side": float(min(getattr(sim, "cell_grid", (0, 0, 2.0, 2.0))[2:])),
        "final_positions_sha1": digest[:12],
        "psi6": order,
    }


def main() -> None:
    for request in ({"n": 256, "area_fraction": 0.72}, {"n": 256, "area_fraction": 0.05},
                    {"n": 256, "area_fraction": 0.72, "walled": True}):
        measure(dict(request, melt=1, timed=1))  # load (or compile) the kernels
    import edmd

    print(json.dumps({"ready": edmd.__file__}), flush=True)
    for line in sys.stdin:
        print(json.dumps(measure(json.loads(line))), flush=True)


if __name__ == "__main__":
    main()
