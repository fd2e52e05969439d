# Workflow profile: Snakemake reads it on every run in this directory (its default
# --workflow-profile), also beside --profile profiles/slurm, which it overrides key by key.
#
# Greedy job selection. The default ILP selection starts an external solver (CBC) each time
# jobs are picked; this workflow has a dozen jobs, ordered by rule priorities
# (PRIORITY in workflow/rules/common.smk), which the greedy selection follows too. Measured
# on the paper's config: a warm rebuild about 1.4 s faster (docs/performance.md).
scheduler: greedy
