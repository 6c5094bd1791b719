#!/usr/bin/env bash
# A study as a Slurm job array under a real single-node Slurm: munged,
# slurmctld and slurmd (Debian's slurm-wlm) started here on 127.0.0.1 with
# their own configuration, state and free ports, and always stopped. Three
# array tasks each run one shard (--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT);
# a merge job that depends on the array joins them, as docs/studies.md shows.
#
#   slurm_array_test.sh SOFTSERVO_BINARY SOURCE_DIR WORK_DIR
# Exit 77 (skipped) when Slurm or munge is not installed.
set -euo pipefail
exe=$(realpath "$1") src=$(realpath "$2") work=$3
for tool in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" >/dev/null || { echo "skipped: $tool not installed (scripts/install-deps.sh)"; exit 77; }
done
rm -rf "$work"
mkdir -p "$work"/{state,spool,out}
work=$(cd "$work" && pwd)
pids=()
cleanup() {
  for f in "$work"/slurmd.pid "$work"/slurmctld.pid "$work"/munged.pid; do
    [[ -f $f ]] && kill "$(cat "$f")" 2>/dev/null || true
  done
  sleep 1
  for f in "$work"/slurmd.pid "$work"/slurmctld.pid "$work"/munged.pid; do
    [[ -f $f ]] && kill -9 "$(cat "$f")" 2>/dev/null || true
  done
}
trap cleanup EXIT

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
ctld_port=$(free_port)
d_port=$(free_port)
node=$(hostname -s)

# munge: a fresh key and socket of our own (no system daemon is touched).
dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge.key"
munged --force --key-file="$work/munge.key" --socket="$work/munge.sock" --pid-file="$work/munged.pid" \
  --log-file="$work/munged.log" --seed-file="$work/munged.seed"

cat > "$work/slurm.conf" <<CONF
ClusterName=softservo-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge.sock
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld
slurmd
for _ in $(seq 1 120); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %T | grep -q idle || { echo "error: the Slurm node did not come up"; tail -5 "$work"/slurm*.log; exit 1; }

# A 6-case study of the linear task, three shards.
cat > "$work/study.toml" <<STUDY
[study]
name = "slurm"
timeout_s = 300
[[groups]]
name = "lin"
pipeline = "$src/configs/linear_point_2dof.toml"
axes = { "tracker.roll_deg" = [0.0, 30.0, 45.0], "estimator.gain" = [0.01, 0.1] }
STUDY
cat > "$work/study.sbatch" <<SBATCH
#!/bin/bash
#SBATCH --array=1-3
#SBATCH --cpus-per-task=1
#SBATCH --output=$work/out/slurm-%A_%a.out
set -euo pipefail
"$exe" sweep "$work/study.toml" --out "$work/out/shard-\$SLURM_ARRAY_TASK_ID" \\
  --shard "\$SLURM_ARRAY_TASK_ID/\$SLURM_ARRAY_TASK_COUNT" --jobs "\$SLURM_CPUS_PER_TASK"
SBATCH
array=$(sbatch --parsable "$work/study.sbatch")
merge=$(sbatch --parsable --dependency=afterany:"$array" --output="$work/out/merge-%j.out" \
  --wrap "\"$exe\" sweep merge $work/out/shard-1 $work/out/shard-2 $work/out/shard-3 --out $work/out/all")
for _ in $(seq 1 600); do
  [[ -z $(squeue -h -j "$array,$merge" 2>/dev/null) ]] && break
  sleep 1
done
[[ -z $(squeue -h -j "$array,$merge" 2>/dev/null) ]] || { echo "error: the jobs did not finish"; squeue; exit 1; }
cat "$work"/out/merge-*.out
rows=$(($(wc -l < "$work/out/all/results.csv") - 1))
converged=$(grep -c ',true,converged,' "$work/out/all/results.csv" || true)
for i in 1 2 3; do [[ -f $work/out/shard-$i/results.csv ]] || { echo "error: shard $i wrote nothing"; cat "$work"/out/slurm-*_$i.out; exit 1; }; done
echo "merged rows: $rows, converged: $converged"
[[ $rows == 6 && $converged == 6 ]] || { echo "error: expected 6 merged rows, all converged"; exit 1; }
[[ -f $work/out/all/summary.md && -f $work/out/all/axis_tracker.roll_deg.png ]] || { echo "error: no summary"; exit 1; }
echo "ok: a 3-task Slurm job array and its dependent merge job"
