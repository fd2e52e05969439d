# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm):
#   snakemake --profile profiles/slurm                      # paper config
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
# Seeds per submitted job: every simulate job (one seed) joins the group "seeds", and that
# many of them go into one SLURM job, run one after another (--group-components). 1 fans an
# ensemble out one job per seed; the results do not depend on it.
groups:
  - simulate=seeds
group-components:
  - seeds=1
# Interrupted runs leave incomplete outputs: rerun them instead of stopping.
rerun-incomplete: true
printshellcmds: true
