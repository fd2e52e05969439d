# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm):
#   snakemake --profile profiles/slurm                      # paper config, one job per seed
#   snakemake --profile profiles/slurm --configfile config/ci.yaml
# Adapt it to your cluster (partition, account, limits): docs/cluster.md.
executor: slurm
# Jobs queued or running at once; the cluster's scheduler does the rest.
jobs: 100
# Shared file systems show a job's outputs to the submitting node with a delay.
latency-wait: 60
# A job that fails (node lost, time limit) is submitted again once.
retries: 1
# Resources of every job unless its rule declares its own (the rules declare runtime in
# minutes and mem_mb; see workflow/rules/*.smk). Override one rule with set-resources below.
default-resources:
  slurm_partition: debug
  runtime: 10
  mem_mb: 1000
# set-resources:
#   simulate:
#     runtime: 120
#     mem_mb: 2000
# No SLURM account on the test cluster; on yours delete this line and give
# slurm_account under default-resources (or set SBATCH_ACCOUNT).
slurm-no-account: true
# squeue works without SLURM accounting (sacct needs slurmdbd).
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 5
# One simulate job per seed (a batch of one seed per job): an ensemble fans out over the
# cluster. A larger seeds_per_job batches seeds into one job (fewer, longer jobs); the
# results do not depend on it.
config:
  - seeds_per_job=1
  - batches_per_job=1
  # One core per job: the cluster runs jobs side by side (forked workers share a job's
  # start-up, which a one-seed job does not have; docs/cluster.md).
  - threads_per_job=1
# Interrupted runs leave incomplete outputs: rerun them instead of stopping.
rerun-incomplete: true
printshellcmds: true
