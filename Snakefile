# Taguchi & Takayasu (1995), hard disks with tangentially inelastic collisions, reproduced.
#   snakemake --cores 2                        all figures and the claims table (config/config.yaml)
#   snakemake --cores 2 --configfile config/ci.yaml    the reduced configuration
#   snakemake --cores 2 notebooks | paper | benchmarks
#   snakemake --cores 2 sweeps                 beyond the paper: claims over e, phi, N
# The rule graph is the table of contents: simulate -> analyse -> table -> figures -> claims
# -> paper.

import sys

from snakemake.utils import min_version

min_version("9.0")

# Config files are read strictly first (Snakemake's own reader keeps the last of duplicate
# keys): a duplicate key or a YAML error stops with the file and line. A --configfile with
# a syntax error Snakemake reads itself, before this file runs.
from edmd.pipeline.config import ConfigError, check_config_files

try:
    check_config_files(["config/config.yaml", *map(str, workflow.configfiles)])
except ConfigError as err:
    sys.exit(f"Config error: {err}")


configfile: "config/config.yaml"


# Jobs find this venv's tools through PATH (set in workflow/rules/common.smk).
envvars:
    "PATH",


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/analyse.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/notebooks.smk"
include: "workflow/rules/benchmarks.smk"
include: "workflow/rules/sweep_scenes.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/movie_scenes.smk"
include: "workflow/rules/movies.smk"
include: "workflow/rules/paper.smk"
include: "workflow/rules/report.smk"


# The HTML report opens on the story of what was found (written by rule story).
report: STORY


# Jobs that only gather small tables run where Snakemake runs, not as cluster jobs.
localrules:
    table,
    claims,
    story,
    paper_numbers,
    sweep_table,
    sweep_summary,
    sweep_benchmark,
    sweep_paper,


rule all:
    default_target: True
    input:
        all_figures(),
        f"{TABLES}/claims.csv",
        f"{TABLES}/claims.md",
        STORY,
