"""Clean edges: config files read strictly, every scene key checked before any job, names
matched in full, failure messages that say what to change."""

import copy
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import edmd
from edmd.pipeline.config import ConfigError, check_config, load_config_file
from edmd.sim.engine import SimulationError
from edmd.sim.spec import RunSpec

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"
CI = yaml.safe_load((ROOT / "config/ci.yaml").read_text())


def test_a_duplicate_key_is_refused_naming_file_and_line(tmp_path):
    """Was: accepted, the last one winning."""
    path = tmp_path / "dup.yaml"
    path.write_text("scenes:\n  paper_tight:\n    phi: 1.1\n    lx: 8\n    phi: 1.3\n")
    with pytest.raises(ConfigError, match=rf"^{path}:5: duplicate key 'phi' \(first at "
                                          r"line 3\)"):
        load_config_file(path)


def test_a_yaml_syntax_error_names_file_and_line(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("scene_defaults: {seeds: 4}\nreadings: {tight: [paper\nscenes: {}\n")
    with pytest.raises(ConfigError, match=rf"^{path}:3: YAML syntax error"):
        load_config_file(path)


def test_snakemake_refuses_a_duplicate_key_in_a_configfile(tmp_path):
    extra = tmp_path / "extra.yaml"
    extra.write_text("claims:\n  sigmas: 2.0\nfigures: {}\nclaims: {sigmas: 3.0}\n")
    result = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--configfile",
                             "config/ci.yaml", str(extra)], cwd=ROOT, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode != 0
    assert f"Config error: {extra}:4: duplicate key 'claims'" in result.stderr


def check(change):
    config = copy.deepcopy(CI)
    change(config)
    return check_config(config, SCHEMA)


def test_a_scene_name_with_a_trailing_newline_is_refused():
    """Was accepted: re.search with '...$' matches before a final newline."""
    def rename(c):
        c["scenes"]["paper_tight\n"] = c["scenes"].pop("paper_tight")
    with pytest.raises(ConfigError, match="bad name"):
        check(rename)


def test_the_stationary_scene_is_checked_like_the_paper_scene():
    """Was: its energy stride and its e passed validation and failed jobs later. (Its own
    keys override those it takes from the paper scene, edmd.pipeline.scenes.)"""
    with pytest.raises(ConfigError, match=r"analysis.spectrum.sample_every = 10: must be a "
                                          r"multiple of scenes.stationary_tight.observables"):
        check(lambda c: c["scenes"]["stationary_tight"].update(
            observables={"energy": {"stride": 4}}))
    with pytest.raises(ConfigError, match=r"scenes.stationary_tight.tangential_restitution "
                                          r"= 1.0: must be < 1"):
        check(lambda c: c["scenes"]["stationary_tight"].update(tangential_restitution=1.0))


def test_a_dilute_elastic_gas_is_told_what_to_change():
    """Was: a message about a 'dilute dissipative gas' for an elastic one."""
    # Two disks in separate columns bouncing vertically off the walls: they never meet.
    pos = np.array([[2.0, 3.0], [8.0, 5.0]])
    vel = np.array([[0.0, 1.0], [0.0, -1.0]])
    spec = RunSpec(collisions=10, tangential_restitution=1.0, lx=2, ly=2, phi=3.0)
    with pytest.raises(SimulationError) as err:
        edmd.simulate(spec, initial=(pos, vel, 10.0, 10.0))
    message = str(err.value)
    assert "dissipative" not in message and "lower phi or add disks" in message
