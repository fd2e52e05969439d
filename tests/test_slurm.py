"""The SLURM profile parses and every rule that does work declares runtime and memory.
The real cluster test is .ci/slurm.sh (needs root and Debian's slurm-wlm)."""

import re
import subprocess
import sys
from pathlib import Path

import yaml

from edmd.pipeline.scenes import expand_scenes

ROOT = Path(__file__).resolve().parents[1]


def dry_run(*args):
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", "--profile", "profiles/slurm", "-n", "--forceall",
         "--configfile", "config/ci.yaml", *args],
        cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-2000:]
    return result.stdout


def test_profile_dry_run_fans_out_one_job_per_seed_or_seeds_per_job():
    config = yaml.safe_load((ROOT / "config/ci.yaml").read_text())
    scenes = expand_scenes(config["scenes"], config["readings"], config.get("scene_defaults"))
    seeds = sum(scene["seeds"] for scene in scenes.values())
    out = dry_run()
    jobs = re.search(r"^simulate\s+(\d+)$", out, re.M)
    assert jobs and int(jobs.group(1)) == seeds
    assert out.count("Group job seeds") == seeds  # each seed its own SLURM job
    assert "slurm_partition=debug" in out
    # The one setting of the fan-out: ten seeds to a SLURM job.
    assert dry_run("--group-components", "seeds=10").count("Group job seeds") == -(-seeds // 10)


def test_profile_uses_the_slurm_executor_without_accounting():
    profile = yaml.safe_load((ROOT / "profiles/slurm/profile.yaml").read_text())
    assert profile["executor"] == "slurm"
    assert profile["slurm-status-command"] == "squeue"
    assert {"slurm_partition", "runtime", "mem_mb"} <= set(profile["default-resources"])


def test_every_working_rule_declares_runtime_and_memory():
    missing = []
    for path in sorted((ROOT / "workflow/rules").glob("*.smk")):
        for block in re.split(r"(?m)^(?=rule )", path.read_text())[1:]:
            name = re.match(r"rule (\w+):", block).group(1)
            if not re.search(r"(?m)^    (script|shell|notebook|run|wrapper):", block):
                continue  # an aggregate target, no job
            res = re.search(r"(?ms)^    resources:\n(.*?)(?=^    \w)", block)
            if not (res and "runtime=" in res.group(1) and "mem_mb=" in res.group(1)):
                missing.append(f"{path.name}:{name}")
    assert not missing, f"rules without runtime/mem_mb: {missing}"
