#!/usr/bin/env bash
# The SLURM profile, tested for real: a single-node SLURM cluster on localhost (Debian
# slurm-wlm + munge), the reduced config (config/ci.yaml) run once locally (or taken from
# LOCAL_RESULTS, a results/ folder of such a run) and once through
# `snakemake --profile profiles/slurm` (SEEDS_PER_GROUP seeds per SLURM job) for a part of
# the DAG with every kind of job, and its results compared with the local ones. Every daemon
# started here is stopped by its pid on exit. Needs root (apt-get, /etc/slurm/slurm.conf). Called from .ci/run;
# alone: `.ci/slurm.sh` (KEEP=1 keeps the temporary folder for a look at the logs).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
start=$SECONDS
say() { echo "== slurm: $* ($((SECONDS - start)) s)"; }

# snakemake and the package from the caller's PATH (.ci/run puts .venv-ci first), else .venv.
if ! command -v snakemake >/dev/null; then
    export PATH="$repo/.venv/bin:$PATH"
fi
command -v snakemake >/dev/null || { echo "slurm.sh: no snakemake on PATH" >&2; exit 1; }
python -c "import snakemake_executor_plugin_slurm" 2>/dev/null || {
    echo "slurm.sh: snakemake-executor-plugin-slurm is not installed in $(command -v python)" >&2
    exit 1
}

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    say "installing slurm-wlm and munge"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        slurm-wlm munge >/dev/null
fi
for port in 6817 6818; do
    if ss -ltn 2>/dev/null | grep -q ":$port "; then
        echo "slurm.sh: port $port is in use: is another SLURM running here? Stop it first." >&2
        exit 1
    fi
done

tmp=$(mktemp -d /tmp/edmd-slurm.XXXXXX)
conf=/etc/slurm/slurm.conf
pids=()
backup=""
cleanup() {
    local status=$?
    # Stop our daemons, newest first, each by its pid.
    for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
        kill "${pids[i]}" 2>/dev/null || true
        wait "${pids[i]}" 2>/dev/null || true
    done
    if [ -n "$backup" ]; then mv -f "$backup" "$conf"; else rm -f "$conf"; fi
    if [ "${KEEP:-0}" = 1 ] || [ "$status" -ne 0 ]; then
        echo "slurm.sh: logs kept in $tmp" >&2
    else
        rm -rf "$tmp"
    fi
    exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# ----------------------------------------------------------------------------- munge
if [ ! -s /etc/munge/munge.key ]; then
    mungekey --create 2>/dev/null || dd if=/dev/urandom of=/etc/munge/munge.key bs=128 count=1
    chown munge:munge /etc/munge/munge.key && chmod 600 /etc/munge/munge.key
fi
mkdir -p /run/munge /var/lib/munge /var/log/munge
chown munge:munge /run/munge /var/lib/munge /var/log/munge
chmod 755 /run/munge
if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    say "munged already running: using it"
else
    setpriv --reuid=munge --regid=munge --init-groups \
        /usr/sbin/munged --foreground --log-file="$tmp/munged.log" 2>"$tmp/munged.out" &
    pids+=($!)
    for _ in $(seq 50); do
        munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
        sleep 0.1
    done
    munge -n | unmunge >/dev/null || { echo "slurm.sh: munged did not start" >&2; exit 1; }
fi

# ----------------------------------------------------------------------------- slurm
host=$(hostname)
mem_mb=$(awk '/MemTotal/ {m = int($2 / 1024 * 0.8); print (m < 20000 ? m : 20000)}' /proc/meminfo)
mkdir -p "$tmp/state" "$tmp/spool"
if [ -e "$conf" ]; then backup="$tmp/slurm.conf.orig"; cp -p "$conf" "$backup"; fi
mkdir -p /etc/slurm
cat >"$conf" <<EOF
# Written by .ci/slurm.sh for a single-node test cluster; removed when it exits.
ClusterName=edmdci
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MinJobAge=600
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
NodeName=$host CPUs=$(nproc) RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -i >"$tmp/slurmctld.out" 2>&1 &
pids+=($!)
sleep 1
slurmd -D >"$tmp/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 60); do
    state=$(sinfo -h -o %T 2>/dev/null | head -1 || true)
    [ "$state" = idle ] && break
    sleep 0.5
done
[ "$state" = idle ] || { echo "slurm.sh: node not idle (state '$state')" >&2; exit 1; }
say "cluster up: $(sinfo -h -o '%P %D %T %c CPUs %m MB')"

# ----------------------------------------------------------------------------- runs
# Two copies of the working tree (tracked and untracked files, no results), each using its
# own src/ (PYTHONPATH precedes the editable install), so both see the same code.
copy() {
    mkdir -p "$1"
    git ls-files -z --cached --others --exclude-standard |
        xargs -0 -I{} sh -c 'test -e "{}" && printf "%s\0" "{}"' |
        tar --null -T - -cf - | tar -xf - -C "$1"
}
copy "$tmp/local"
copy "$tmp/slurm"

if [ -n "${LOCAL_RESULTS:-}" ]; then
    say "local results from $LOCAL_RESULTS"
    local_results=$LOCAL_RESULTS
else
    say "local run of config/ci.yaml"
    (cd "$tmp/local" && PYTHONPATH="$tmp/local/src" timeout 900 \
        snakemake --cores 2 --configfile config/ci.yaml >"$tmp/local.log" 2>&1) ||
        { tail -30 "$tmp/local.log"; exit 1; }
    local_results=$tmp/local/results
fi

# The profile's own fan-out, one SLURM job per seed (SEEDS_PER_GROUP=2 puts two into each;
# a group asks for one core per seed, so on this two-core node its seeds then share the
# node with nothing else). The results must not depend on it.
seeds_per_group=${SEEDS_PER_GROUP:-1}
# A part of the DAG that has every kind of cluster job (simulations, analyses of one scene
# and of several, a figure) at a tenth of the whole's jobs: on a two-core test node each
# SLURM job pays seconds of start-up.
targets=(results/figures/fig2_energy.png results/analysis/paper_tight/pdf.npz
         results/analysis/elastic_tight/pdf.npz)
say "run of config/ci.yaml through profiles/slurm ($seeds_per_group seeds per SLURM job)"
(cd "$tmp/slurm" && PYTHONPATH="$tmp/slurm/src" timeout 1800 \
    snakemake "${targets[@]}" --profile profiles/slurm --configfile config/ci.yaml --jobs 4 \
    --group-components seeds="$seeds_per_group" --seconds-between-status-checks 2 \
    >"$tmp/slurm.log" 2>&1) || { tail -40 "$tmp/slurm.log"; exit 1; }

# ----------------------------------------------------------------------------- checks
jobs_seen=$(scontrol show job -o 2>/dev/null | grep -c JobId= || true)
runs=$(find "$tmp/slurm/results/runs" -name 'seed*.h5' | wc -l)
simulate_jobs=$(((runs + seeds_per_group - 1) / seeds_per_group))
say "$jobs_seen SLURM jobs, $runs run files in groups of $seeds_per_group"
[ "$runs" -gt 0 ] && [ "$jobs_seen" -ge "$simulate_jobs" ] ||
    { echo "slurm.sh: the simulations did not go through SLURM" >&2; exit 1; }
if scontrol show job -o | grep -v "JobState=COMPLETED" | grep -q JobId=; then
    scontrol show job -o | grep -v "JobState=COMPLETED" >&2
    echo "slurm.sh: not every SLURM job completed" >&2
    exit 1
fi

# The targets' files byte for byte, and the per-scene rows equal except their wall-clock
# columns (collisions per second differ between any two runs).
python - "$local_results" "$tmp/slurm/results" "${targets[@]}" <<'PY'
import csv, filecmp, re, sys
from pathlib import Path

local, slurm = Path(sys.argv[1]), Path(sys.argv[2])
targets = [Path(t).relative_to("results") for t in sys.argv[3:]]
timing = re.compile(r"per_second|wall_time|elapsed")
bad = [str(t) for t in targets
       if not ((slurm / t).exists() and filecmp.cmp(local / t, slurm / t, shallow=False))]
rows = sorted(p.relative_to(slurm) for p in slurm.glob("analysis/*/*.csv"))
for f in rows:
    # Each table's last line is its digest (edmd.pipeline.files), not a row.
    tables = [[{k: v for k, v in row.items() if not timing.search(k)}
               for row in csv.DictReader(line for line in open(p)
                                         if not line.startswith("# sha256"))]
              for p in (local / f, slurm / f)]
    if tables[0] != tables[1]:
        bad.append(str(f))
for name in bad:
    print(f"slurm.sh: {name} differs between the local and the SLURM run", file=sys.stderr)
if not rows or bad:
    sys.exit(1)
print(f"== slurm: {len(targets)} targets byte-identical, {len(rows)} analysis tables equal "
      "(wall-clock columns aside)")
PY
say "passed"
