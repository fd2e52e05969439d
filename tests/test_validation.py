"""Bad input gets one clear line naming the key, the value and what is allowed; a failing
job leaves earlier results intact; a damaged run file is re-simulated on the next run.

Config checks: src/edmd/pipeline/config.py (called from workflow/rules/common.smk).
CLI checks: the options not already covered by tests/test_cli.py.
"""

import copy
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from edmd.pipeline.config import ConfigError, check_config

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"
CI = yaml.safe_load((ROOT / "config/ci.yaml").read_text())
PAPER = yaml.safe_load((ROOT / "config/config.yaml").read_text())


def test_the_shipped_configs_pass():
    for config in (CI, PAPER):
        checked = check_config(copy.deepcopy(config), SCHEMA)
        assert checked["scenes"]["paper_tight"]["normal_restitution"] == 1.0  # a default


def test_defaults_are_those_snakemake_validate_fills_in():
    """Once the scenes are complete, the schema's defaults are what snakemake.utils.validate
    would fill in: every scene of the CI config has all its keys."""
    from snakemake.utils import validate

    ours = check_config(copy.deepcopy(CI), SCHEMA)
    theirs = copy.deepcopy(ours)
    for scene in theirs["scenes"].values():
        scene.pop("count_walls")  # a default: validate puts it back
    validate(theirs, str(SCHEMA))
    assert ours == theirs


def test_a_control_and_a_stationary_scene_follow_their_paper_scene():
    """Edit the paper scene (e = 0.8, phi = 1.3, N = 36): its control is the same scene with
    e = 1 (and only its own energy stride), its stationary scene differs only in transient."""
    config = copy.deepcopy(CI)
    config["scenes"]["paper_tight"].update(tangential_restitution=0.8, phi=1.3, lx=6, ly=6)
    config["analysis"]["displacement"] = {"grid": 6}
    scenes = check_config(config, SCHEMA)["scenes"]
    paper, control = scenes["paper_tight"], scenes["elastic_tight"]
    stationary = scenes["stationary_tight"]
    assert paper["phi"] == control["phi"] == stationary["phi"] == 1.3
    assert paper["lx"] == control["lx"] == stationary["lx"] == 6
    assert control["tangential_restitution"] == 1.0 and stationary["tangential_restitution"] == 0.8
    differ = {k for k in paper if paper[k] != control[k]}
    assert differ == {"tangential_restitution", "observables"}
    assert control["observables"]["snapshots"] == paper["observables"]["snapshots"]
    assert {k for k in paper if paper[k] != stationary[k]} == {"transient"}
    assert scenes["elastic_literal"]["phi"] == 1.1  # the other reading is untouched


def test_a_control_that_sets_a_key_keeps_it():
    config = copy.deepcopy(CI)
    config["scenes"]["paper_tight"]["phi"] = 1.3
    config["scenes"]["elastic_tight"]["phi"] = 1.2
    scenes = check_config(config, SCHEMA)["scenes"]
    assert scenes["elastic_tight"]["phi"] == 1.2 and scenes["stationary_tight"]["phi"] == 1.3


def setter(path, value):
    """A mutation of the CI config: set the value at a dotted path (None deletes the key)."""
    keys = path.split(".")

    def mutate(config):
        node = config
        for key in keys[:-1]:
            node = node.setdefault(key, {})
        if value is None:
            del node[keys[-1]]
        else:
            node[keys[-1]] = value

    return mutate


def rename(path, new):
    keys = path.split(".")

    def mutate(config):
        node = config
        for key in keys[:-1]:
            node = node[key]
        node[new] = node.pop(keys[-1])

    return mutate


def both(*mutations):
    def mutate(config):
        for m in mutations:
            m(config)

    return mutate


T = "scenes.paper_tight"
L = "scenes.paper_literal"
BAD_CONFIGS = [
    # ranges of the collision rule
    (setter(f"{T}.tangential_restitution", 1.5),
     [f"{T}.tangential_restitution = 1.5", "in [0, 1]"]),
    (setter(f"{T}.tangential_restitution", -0.1),
     [f"{T}.tangential_restitution = -0.1", "in [0, 1]"]),
    (setter(f"{T}.normal_restitution", 0),
     [f"{T}.normal_restitution = 0", "(0, 1]"]),
    (setter(f"{T}.normal_restitution", 1.2),
     [f"{T}.normal_restitution = 1.2", "(0, 1]"]),
    (setter(f"{T}.tangential_restitution", float("nan")),
     [f"{T}.tangential_restitution = nan", "finite"]),
    # geometry
    (setter(f"{T}.phi", 1.0), [f"{T}.phi = 1.0", "> 1 for the tight geometry"]),
    (setter(f"{T}.phi", 0.8), [f"{T}.phi = 0.8", "[1, 100]"]),
    (both(setter(f"{L}.ly", 2), setter(f"{L}.phi", 1.1)),
     [f"{L}.phi = 1.1", ">= 1.155", "ly = 2", "hold ly rows"]),
    (setter(f"{T}.geometry", "square"),
     [f"{T}.geometry = 'square'", "one of tight, literal"]),
    (setter(f"{T}.geometry", "tigth"), [f"{T}.geometry", "did you mean 'tight'"]),
    (both(setter(f"{L}.boundary", "periodic")),
     [f"{L}.boundary = 'periodic'", "walls for the literal geometry"]),
    (both(setter(f"{T}.boundary", "periodic"), setter(f"{T}.ly", 7)),
     [f"{T}.ly = 7", "even for a periodic tight lattice"]),
    # integers
    (setter(f"{T}.lx", 0), [f"{T}.lx = 0", "an integer in [1, 10000]"]),
    (setter(f"{T}.ly", 1), [f"{T}.ly = 1", "[2, 10000]"]),
    (setter(f"{T}.seeds", 4.0), [f"{T}.seeds = 4.0", "an integer"]),
    (setter(f"{T}.seeds", 0), [f"{T}.seeds = 0", "an integer in [1, 1000000]"]),
    (setter(f"{T}.seeds", True), [f"{T}.seeds = True", "an integer"]),
    (setter(f"{T}.first_seed", -1), [f"{T}.first_seed = -1", "an integer in [0, "]),
    (setter("analysis.spectrum.null_seed", -1), ["analysis.spectrum.null_seed = -1",
                                                 "an integer in [0, "]),
    (setter("analysis.displacement.null_seed", "x"),
     ["analysis.displacement.null_seed = 'x'", "an integer"]),
    (setter(f"{T}.collisions", 0), [f"{T}.collisions = 0", "an integer in [1, 1000000000000]"]),
    (setter(f"{T}.count_walls", "yes"), [f"{T}.count_walls = 'yes'", "true or false"]),
    # lengths and sampling
    (setter(f"{T}.transient", 300000),
     [f"{T}.transient = 300000", "<= 100 x collisions = 256000"]),
    (setter(f"{T}.transient", -5), [f"{T}.transient = -5", "in [0, "]),
    (both(setter(f"{T}.collisions", 1000), setter(f"{T}.observables.snapshots.every", 32)),
     [f"{T}.collisions = 1000", ">= 1200", "analysis.spectrum.fit_bins = 12",
      "120 samples"]),
    (setter(f"{T}.observables.snapshots.every", 5000),
     [f"{T}.observables.snapshots.every = 5000", "<= collisions = 2560"]),
    (setter(f"{T}.observables.snapshots.every", 256),
     [f"{T}.collisions = 2560", ">= 5120", "analysis.displacement.lag_snapshots = 20"]),
    (setter(f"{T}.observables.energy.stride", 4),
     ["analysis.spectrum.sample_every = 10", "multiple of", "energy.stride = 4"]),
    (setter(f"{T}.observables.energy.stride", 7),
     [f"{T}.observables.energy.stride = 7", "divisor of transient = 1280"]),
    (setter("analysis.dissipation.windows", 100),
     ["scenes.elastic_tight.collisions = 2560", "analysis.dissipation.windows = 100"]),
    (setter(f"{T}.observables.traces.disks", 65),
     [f"{T}.observables.traces.disks = 65", "lx * ly = 64"]),
    (setter("analysis.lorentzian.segment", 1024),
     [f"{T}.collisions = 2560", "analysis.lorentzian.segment = 1024"]),
    (setter("analysis.displacement.grid", 9),
     ["analysis.displacement.grid = 9", "<= lx = 8"]),
    (setter("analysis.spectrum.window", "hamming"),
     ["analysis.spectrum.window = 'hamming'", "one of hann, boxcar"]),
    (setter("analysis.spectrum.sample_every", 0),
     ["analysis.spectrum.sample_every = 0", "an integer in [1, 1000000000]"]),
    (setter("analysis.pdf.range", 0), ["analysis.pdf.range = 0", "in (0, 1000]"]),
    (setter("analysis.pdf.bins", 3), ["analysis.pdf.bins = 3", "in [5, 100000]"]),
    (setter("claims.slow_weight_max", 1.5), ["claims.slow_weight_max = 1.5", "in [0, 1]"]),
    # a removed key is refused like a misspelt one
    (setter("claims.fit_quality_min", 0.99), ["claims.fit_quality_min: unknown key",
                                             "allowed here: sigmas, eps_drift_max"]),
    (setter("claims.sigmas", -1), ["claims.sigmas = -1", "> 0"]),
    (setter("figures.billiard.phi", 1.0), ["figures.billiard.phi = 1.0", "in (1, 100]"]),
    (setter("figures.box.phi_dense", 1.5),
     ["figures.box.phi_expanded = 1.3", ">= figures.box.phi_dense = 1.5"]),
    # unknown keys, at every level, with the nearest valid name
    (setter(f"{T}.colisions", 2560),
     [f"{T}.colisions: unknown key", "did you mean 'collisions'"]),
    (setter("seeds_per_job", 10), ["seeds_per_job: unknown key"]),
    (setter(f"{T}.observables.snapshot", {"every": 64}),
     [f"{T}.observables.snapshot: unknown key", "did you mean 'snapshots'"]),
    (setter(f"{T}.observables.traces.evry", 4),
     [f"{T}.observables.traces.evry: unknown key", "did you mean 'every'"]),
    (setter("analysis.spectrum.samples_every", 10),
     ["analysis.spectrum.samples_every: unknown key", "did you mean 'sample_every'"]),
    (setter("claim", {"sigmas": 2}), ["claim: unknown key", "did you mean 'claims'"]),
    (rename("readings.tight", "tihgt"),
     ["readings.tihgt: unknown key", "did you mean 'tight'"]),
    # readings and scenes
    (setter("readings.tight.paper", "paper_tihgt"),
     ["readings.tight.paper = 'paper_tihgt'", "no such scene", "did you mean 'paper_tight'"]),
    (setter("readings.tight.control", "elastic_literal"),
     ["readings.literal.control = 'elastic_literal'", "already the control of reading tight",
      "serves one reading"]),
    (both(setter("scenes.other", {"geometry": "literal"}),
          setter("readings.tight.control", "other")),
     ["readings.tight.control = 'other'", "geometry 'literal', expected 'tight'"]),
    (setter("scene_defaults.phi", 0.8), ["scene_defaults.phi = 0.8", "[1, 100]"]),
    (setter("scene_defaults.colisions", 10), ["scene_defaults.colisions: unknown key",
                                              "did you mean 'collisions'"]),
    (setter("scenes.elastic_tight.tangential_restitution", 0.9),
     ["scenes.elastic_tight.tangential_restitution = 0.9", "must be elastic"]),
    (setter(f"{T}.tangential_restitution", 1.0),
     [f"{T}.tangential_restitution = 1.0", "must dissipate"]),
    (setter("scene_defaults.observables.energy", None),
     [f"{T}.observables: must record energy"]),
    (setter("readings.tight.papr", "paper_tight"),
     ["readings.tight.papr: unknown key", "did you mean 'paper'"]),
    (setter("readings.tight.paper", None), ["readings.tight.paper: missing (required)"]),
    (setter("scenes.bad-name", {}), ["scenes.bad-name: bad name"]),
    # rough disks that rotate
    (setter("scenes.rough_tight.roughness", 1.5),
     ["scenes.rough_tight.roughness = 1.5", "in [-1, 1]"]),
    (lambda c: c["scenes"]["rough_tight"].update(moment_of_inertia=0, roughness=None)
     or c["scenes"]["rough_tight"].pop("roughness"),
     ["scenes.rough_tight.moment_of_inertia = 0", "> 0", "a rotating scene of reading tight"]),
    (setter("scenes.paper_tight.roughness", 0.5),
     ["scenes.paper_tight.roughness = 0.5", "moment_of_inertia > 0"]),
    (setter("scenes.rough_elastic_tight.roughness", 0.5),
     ["scenes.rough_elastic_tight.roughness = 0.5", "must conserve energy"]),
    (setter("readings.tight.rotating_control", None),
     ["readings.tight.rotating_control: missing"]),
    (setter("scenes", ["paper_tight"]), ["scenes = ['paper_tight']", "a mapping"]),
]


@pytest.mark.parametrize("mutate, words", BAD_CONFIGS,
                         ids=[" ".join(w[:1]) for _, w in BAD_CONFIGS])
def test_bad_config_is_one_line_naming_key_value_and_allowed(mutate, words):
    config = copy.deepcopy(CI)
    mutate(config)
    with pytest.raises(ConfigError) as info:
        check_config(config, SCHEMA)
    message = str(info.value)
    assert "\n" not in message
    for word in words:
        assert word in message, message


def test_at_least_25_bad_configs():
    assert len(BAD_CONFIGS) >= 25


# ----------------------------------------------------------------------------- through snakemake
def snakemake(*args, cwd=ROOT, timeout=600):
    env = {**os.environ, "PYTHONPATH": str(Path(cwd) / "src")}
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


def pick(*firsts):
    return [(m, w) for m, w in BAD_CONFIGS if w[0] in firsts]


@pytest.mark.parametrize("mutate, words", pick(
    f"{T}.tangential_restitution = 1.5", f"{T}.phi = 1.0", f"{T}.collisions = 1000",
    f"{T}.colisions: unknown key", "readings.tight.paper = 'paper_tihgt'"))
def test_snakemake_rejects_a_bad_config_at_parse_time_in_one_line(tmp_path, mutate, words):
    config = copy.deepcopy(CI)
    mutate(config)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(config))
    result = snakemake("-n", "--configfile", str(path))
    assert result.returncode != 0
    out = result.stdout + result.stderr
    assert "Traceback" not in out and "File \"" not in out, out
    lines = [line for line in out.splitlines() if line.startswith("Config error: ")]
    assert len(lines) == 1, out
    for word in words:
        assert word in lines[0]


# ----------------------------------------------------------------------------- CLI options
EDMD = [sys.executable, "-m", "edmd.cli"]

# tests/test_cli.py covers --phi 0.9, --e 1.5, --r 0, --collisions 0, --geometry, --boundary,
# --phi x, --trace-every without disks, a disk out of range and a late --snapshot-start.
BAD_OPTIONS = [
    (["--seed", "-1"], ["--seed = -1", "an integer in [0, 2^63 - 1]"]),
    (["--seed", "x"], ["--seed", "invalid int value: 'x'"]),
    (["--lx", "0"], ["--lx = 0", "positive integer"]),
    (["--lx", "2.5"], ["--lx", "invalid int value: '2.5'"]),
    (["--ly", "0"], ["--ly = 0", "positive integer"]),
    (["--collisions", "1.5"], ["--collisions", "invalid int value"]),
    (["--geometry", "random", "--n-disks", "0"], ["--n-disks = 0", "positive integer"]),
    (["--geometry", "random", "--area-fraction", "0.9"], ["--area-fraction = 0.9", "(0, 0.5]"]),
    (["--geometry", "literal", "--boundary", "periodic"],
     ["--boundary = 'periodic'", "walls for the literal geometry"]),
    (["--boundary", "periodic", "--ly", "3"], ["--ly = 3", "even"]),
    (["--log-energy-stride", "-1"], ["--log-energy-stride = -1", "non-negative integer"]),
    (["--snapshot-every", "-3"], ["--snapshot-every = -3", "non-negative integer"]),
    (["--segment-collisions", "-5"], ["--segment-collisions = -5", "non-negative integer"]),
    (["--renormalise-log-drop", "0"], ["--renormalise-log-drop = 0.0", "(0, 200]"]),
    (["--trace-every", "5", "--trace-disks", "1", "--trace-start", "99999"],
     ["--trace-start = 99999", "smaller than collisions"]),
    (["--trace-every", "3", "--trace-disks", "-1"], ["--trace-disks contains -1", "[0, 255]"]),
    (["--phi", "nan"], ["--phi = nan", "finite"]),
    (["--phi", "inf"], ["--phi = inf", "finite"]),
    (["--phi", "1.0"], ["--phi = 1.0", "> 1 for the tight geometry"]),
    (["--geometry", "literal", "--ly", "2", "--phi", "1.1"], ["--phi = 1.1", "literal height"]),
    (["--geometry", "literal", "--phi", "0.9"], ["--phi = 0.9", ">= 1 for the literal"]),
    (["--e", "-0.1"], ["--tangential-restitution = -0.1", "[0, 1]"]),
    (["--e", "nan"], ["--tangential-restitution = nan", "[0, 1]"]),
    (["--r", "1.1"], ["--normal-restitution = 1.1", "[0, 1]"]),
    (["--count-walls", "1"], ["unrecognized arguments: 1"]),
    (["--colisions", "100"], ["--colisions", "did you mean --collisions"]),
    (["--checkpoint-every", "-1"], ["--checkpoint-every = -1", "> 0"]),
]


@pytest.mark.parametrize("args, words", BAD_OPTIONS, ids=[" ".join(a) for a, _ in BAD_OPTIONS])
def test_bad_option_is_one_line_naming_the_option(tmp_path, args, words):
    out = tmp_path / "x.h5"
    result = subprocess.run([*EDMD, "simulate", *args, "--collisions", "2000", "--quiet",
                             "--out", str(out)] if "--collisions" not in args else
                            [*EDMD, "simulate", *args, "--quiet", "--out", str(out)],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode != 0, result.stdout
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    for word in words:
        assert word in lines[0], lines[0]
    assert not out.exists()


def test_with_test_cli_at_least_25_bad_options():
    assert len(BAD_OPTIONS) + 10 >= 25


def test_progress_writes_periodic_lines_when_not_on_a_terminal():
    import io

    from edmd.sim.runner import Progress

    stream = io.StringIO()  # no isatty: a rule log
    progress = Progress(1000, "seed 3: ", stream, every_s=0.0)
    for done in (250, 500, 1000):
        progress(done, final=done == 1000)
    lines = stream.getvalue().splitlines()
    assert len(lines) == 3 and "\r" not in stream.getvalue()
    assert lines[0].startswith("seed 3: 250/1000 collisions (25%)")
    assert "/s" in lines[0] and "s left" in lines[0]
