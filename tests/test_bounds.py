"""Bounded resources: every size-like parameter has an upper bound checked up front, with
the bound in a one-line message (cases that were tried: phi of 1e3 took 4.7 GB, 1e308 an
OverflowError; collisions of 1e15 a numpy allocation traceback; figures.box of 100000 x
100000 24 GB; seeds of 10^6 a DAG that never finished; random placement 8 KB per disk)."""

import copy
import subprocess
import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
import yaml

from edmd.sim import geometry
from edmd.pipeline.config import ConfigError, check_config
from edmd.sim.spec import RunSpec, SpecError

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"
CI = yaml.safe_load((ROOT / "config/ci.yaml").read_text())


@pytest.mark.parametrize("values, words", [
    (dict(phi=1e3), ["phi = 1000.0", "<= 100"]),
    (dict(phi=1e308), ["phi = 1e+308", "<= 100"]),
    (dict(collisions=10**15), ["collisions", "<= 1e+12"]),
    (dict(collisions=10**10), ["74.5 GB", "energy log", "GB of this machine"]),
    (dict(collisions=4 * 10**9, log_energy_stride=0, record_pairs=True), ["collision pairs"]),
    (dict(seed=2**64), ["seed", "2^63 - 1"]),
    (dict(lx=100000, ly=100000), ["number of disks is <= 1e+08"]),
    (dict(geometry="random", n_disks=10**9), ["n_disks", "<= 1e+08"]),
])
def test_run_sizes_are_bounded_up_front(values, words):
    with pytest.raises(SpecError) as err:
        RunSpec.from_dict(values)
    for word in words:
        assert word in str(err.value)


def test_the_memory_bound_is_the_machines_and_named():
    spec = RunSpec(collisions=10**5, snapshot_every=2)  # 50,000 snapshots of 256 disks
    spec.check_resources()
    with pytest.raises(SpecError, match=r"0.383 GB of memory, mostly for the snapshots .* "
                                        r"more than the 0.25 GB"):
        spec.check_resources(limit=2**28)


def test_the_cli_refuses_in_one_line():
    result = subprocess.run([sys.executable, "-m", "edmd.cli", "simulate", "--collisions",
                             "1000000000000000", "--out", "/nonexistent/x.h5"],
                            capture_output=True, text=True)
    assert result.returncode == 2 and result.stderr.count("\n") == 1
    assert "--collisions = 1000000000000000: must be <= 1e+12" in result.stderr


def config_with(change):
    config = copy.deepcopy(CI)
    change(config)
    return config


@pytest.mark.parametrize("change, words", [
    (lambda c: c["scenes"]["paper_tight"].update(phi=1e3),
     ["scenes.paper_tight.phi = 1000.0", "[1, 100]"]),
    (lambda c: c.setdefault("figures", {}).setdefault("box", {}).update(lx=100000, ly=100000),
     ["figures.box.lx = 100000", "[1, 100]"]),
    (lambda c: c["figures"]["billiard"].update(bounces=10**9), ["figures.billiard.bounces"]),
    (lambda c: c["scenes"]["paper_tight"].update(seeds=10**7), ["seeds", "1000000"]),
    (lambda c: [s.update(seeds=100000) for s in c["scenes"].values()],
     [".seeds = 100000: must be smaller", "00 seeds are as many simulate jobs",
      "more than the 2000"]),
    (lambda c: c["sweeps"].update(x={"base": "paper_tight", "jobs": 10**6}),
     ["sweeps.x.jobs = 1000000", "[1, 1000]"]),
    (lambda c: c["scenes"]["paper_tight"].update(collisions=10**10),
     ["scenes.paper_tight:", "GB of memory, mostly for the", "GB of this machine"]),
])
def test_config_sizes_are_bounded_before_any_job(change, words):
    with pytest.raises(ConfigError) as err:
        check_config(config_with(change), SCHEMA)
    for word in words:
        assert word in str(err.value), str(err.value)


def test_random_placement_takes_memory_linear_in_n():
    """Was about 8 KB per disk (the whole supply of random points drawn at once)."""
    n = 300_000
    spec = RunSpec(geometry="random", n_disks=n, area_fraction=0.3, seed=2)
    geometry.initial_state(RunSpec(geometry="random", n_disks=64, area_fraction=0.3))  # JIT
    tracemalloc.start()
    geometry.initial_state(spec)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak / n < 200, f"{peak / n:.0f} bytes per disk"


def test_random_placement_does_not_depend_on_the_block_size():
    """The initial state (positions and the velocities drawn after them) is the same for
    any block of random points, so it equals the one-block state of earlier versions."""
    width, height = geometry.box_size(RunSpec(geometry="random", n_disks=2000,
                                              area_fraction=0.4))
    states = []
    for block in (100, 65536):
        rng = np.random.default_rng(7)
        pos = geometry.random_positions(2000, width, height, rng, walls=True, block=block)
        states.append((pos, rng.random(4)))
    np.testing.assert_array_equal(states[0][0], states[1][0])
    np.testing.assert_array_equal(states[0][1], states[1][1])


def test_a_run_longer_than_the_time_bound_is_refused_before_any_job():
    """Was: 1e10 collisions per run accepted, a job estimated at months started."""
    from edmd.pipeline.config import SLOWEST_RATE

    root = Path(__file__).resolve().parents[1]
    schema = root / "workflow/schemas/config.schema.yaml"

    def config(**limits):
        c = yaml.safe_load((root / "config/ci.yaml").read_text())
        sparse = {"every": 1280}  # light observers: only the run's length matters here
        c["scenes"]["elastic_tight"] = {"collisions": 10**10, "observables": {
            "energy": {"stride": 1280}, "snapshots": sparse, "traces": sparse}}
        if limits:
            c["limits"] = limits
        return c

    with pytest.raises(ConfigError) as err:
        check_config(config(), schema)
    hours = (10**10 + 1280) / SLOWEST_RATE / 3600
    message = str(err.value)
    assert message.startswith("scenes.elastic_tight: transient + collisions = 1e+10")
    assert f"up to {hours:,.0f} CPU hours" in message
    assert "limits.cpu_hours_per_run = 24: shorten the run or raise the bound" in message
    check_config(config(cpu_hours_per_run=hours * 1.01), schema)  # the raised bound admits it
