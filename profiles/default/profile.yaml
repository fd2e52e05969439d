# Workflow profile: Snakemake reads it on every run in this directory (its default
# --workflow-profile), also beside --profile profiles/slurm, which it overrides key by key.
#
# Greedy job selection: the default ILP selection starts an external solver (CBC) each time
# jobs are picked, and a rebuild has a few hundred small jobs.
scheduler: greedy
