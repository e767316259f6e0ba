#!/usr/bin/env bash
# A Monte-Carlo campaign on Slurm (tools/umi/README.md, "On a Slurm cluster"; docs/cluster.md):
# starts a single-node Slurm cluster on this machine in a temporary directory (a generated munge
# key, munged on its own socket, slurmctld and slurmd on localhost from a generated slurm.conf,
# as the current user), submits a 6-sample campaign of a short ORU pull as a job array of 3
# tasks with `gcmsc-umi campaign submit --slurm --wait`, collects it, and checks that the merged
# report equals the local run of the same seeds; a campaign with a task's samples missing is
# collected as PARTIAL (exit 1). Every daemon is stopped at the end (trap), also on failure.
# Without Slurm or munge installed (mk/deps.sh installs them) it fails. Wall time:
# docs/testing.md.
set -u
. "$(dirname "$0")/../../lib/uplink.sh"
w=$(mktemp -d)
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  [ -S "$w/munge.sock" ] && munged -s --socket="$w/munge.sock" >/dev/null 2>&1
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  rm -rf "$w"
}
trap cleanup EXIT

for b in munged mungekey slurmctld slurmd sbatch sinfo; do
  if ! command -v "$b" >/dev/null; then
    bad "Slurm and munge installed ($b missing: bash mk/deps.sh installs slurm-wlm and munge)"
    echo "$pass passed, $fail failed"
    exit 1
  fi
done

# munge: a key of our own, its own socket
mungekey -c -k "$w/munge.key"
munged -f --socket="$w/munge.sock" --key-file="$w/munge.key" --log-file="$w/munged.log" \
  --pid-file="$w/munged.pid" --seed-file="$w/munged.seed"
check "munged runs on its own socket" "munge -S '$w/munge.sock' -n | unmunge -S '$w/munge.sock' >/dev/null"

# slurm.conf: one node (this host, all its CPUs), one partition, ports from the PID
h=$(hostname -s)
port=$((27000 + ($$ % 1000) * 2))
me=$(id -un)
mkdir -p "$w/state" "$w/spool"
cat >"$w/slurm.conf" <<C
ClusterName=gcmsctest
SlurmctldHost=$h(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$me
SlurmdUser=$me
AuthType=auth/munge
AuthInfo=socket=$w/munge.sock
CredType=cred/munge
StateSaveLocation=$w/state
SlurmdSpoolDir=$w/spool
SlurmctldPidFile=$w/slurmctld.pid
SlurmdPidFile=$w/slurmd.pid
SlurmctldLogFile=$w/slurmctld.log
SlurmdLogFile=$w/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
InactiveLimit=0
KillWait=5
NodeName=$h NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
C
export SLURM_CONF=$w/slurm.conf
slurmctld -D -i -f "$w/slurm.conf" >"$w/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$w/slurm.conf" -N "$h" >"$w/slurmd.out" 2>&1 &
pids+=($!)
up=0
for i in $(seq 100); do
  sinfo -h -o '%t' 2>/dev/null | grep -qx idle && { up=1; break; }
  sleep 0.2
done
check "single-node cluster up (sinfo: node idle)" "[ $up = 1 ]"
[ $up = 1 ] || { tail -20 "$w/slurmctld.log" "$w/slurmd.log" "$w"/*.out 2>/dev/null; }

pull=$(dirname "$0")/fixtures/pull.toml   # a short ORU pull (its comment)
cat >"$w/u.toml" <<'T'
[scene.oru_hold_friction_n]
dist = "uniform"
min = 12.0
max = 22.0
[sensor.force_bias_n]
dist = "normal"
mean = 0.0
std = 0.5
T
args=("$pull" --samples 6 --uncertainty "$w/u.toml" --seed 3)

# the same campaign on the cluster, as a job array of 3 tasks of 2 samples
start=$(date +%s.%N)
timeout 120 $umi campaign submit "${args[@]}" --out "$w/shared" --slurm --tasks 3 --wait \
  >"$w/submit.txt" 2>&1; rc=$?
echo "submit --wait: $(echo "$(date +%s.%N) - $start" | bc) s wall"
cat "$w/submit.txt"
check "campaign submit --slurm --wait: one array of 3 tasks, ended" \
  "[ $rc = 0 ] && grep -q '^#SBATCH --array=0-2' '$w/shared/slurm/array.sh' && grep -q 'Submitted batch job' '$w/submit.txt'"
check "each array task ran its range with the local command (simulate --range)" \
  "grep -q 'ran samples 0..1' '$w/shared/slurm/task-0.out' && grep -q 'ran samples 2..3' '$w/shared/slurm/task-1.out' && grep -q 'ran samples 4..5' '$w/shared/slurm/task-2.out'"
$umi campaign collect "$w/shared" >"$w/collect.txt" 2>&1; crc=$?
cat "$w/collect.txt"
check "campaign collect: 6 of 6, not partial (exit 0)" "[ $crc = 0 ] && grep -q '6 of 6 samples;' '$w/collect.txt'"

# the local run of the same seeds
$umi simulate "${args[@]}" --out "$w/local" --jobs 2 >"$w/local.txt" 2>/dev/null
check "the merged cluster result equals the local run (report.json, directory aside)" \
  "diff <(sed 's|$w/shared|D|g' '$w/shared/report.json') <(sed 's|$w/local|D|g' '$w/local/report.json')"
check "... and every sample record is the same" "diff -r '$w/shared/samples' '$w/local/samples' -x '*.log'"

# a partial campaign: one task's samples gone
rm "$w/shared/samples/000004.toml" "$w/shared/samples/000005.toml"
$umi campaign collect "$w/shared" --no-plot >"$w/partial.txt" 2>&1; prc=$?
check "collect with samples missing: reported PARTIAL (exit 1, report.json partial)" \
  "[ $prc = 1 ] && grep -q '4 of 6 samples (PARTIAL)' '$w/partial.txt' && grep -q '\"partial\" : true' '$w/shared/report.json'"

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
