#!/usr/bin/env bash
# deploy/slurm/irvic.sbatch against a real single-node SLURM: this test writes
# a slurm.conf of its own (its own ports and state dir), starts munged if it
# is not running, slurmctld and slurmd, submits the job (learner + 2 actors
# with srun, CURVE keys in the run dir), kills an actor mid-run and checks
# that the launcher restarted it and the run finished; then runs two
# data-parallel learners as one job (deploy/slurm/irvic_data_parallel.sbatch,
# one task each) to the end of their budget. Needs root and
# Debian's slurmctld, slurmd, slurm-client and munge (deploy/setup.sh
# installs them): exits 77 (skipped) without.
#   slurm_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
bin="${1:?usage: slurm_test.sh BIN_DIR SOURCE_DIR}"
src="${2:?usage: slurm_test.sh BIN_DIR SOURCE_DIR}"
skip() { echo "SKIPPED: $*"; rm -rf "${dir:-}"; exit 77; }
dir="$(mktemp -d)"
fail() {
  echo "FAILED: $*"
  for f in "$dir/job.out" "$dir/run/learner.log" "$dir/dp.out" "$dir/dp/rank-0/learner.log" "$dir/dp/rank-1/learner.log" \
    "$dir/slurmctld.log" "$dir/slurmd.log"; do
    [ -f "$f" ] && { echo "--- $f"; tail -n 15 "$f"; }
  done
  exit 1
}

[ "$(id -u)" = 0 ] || skip "needs root (starts slurmctld and slurmd)"
for b in slurmctld slurmd sbatch srun scontrol munged munge unmunge; do
  command -v "$b" > /dev/null || skip "needs $b (deploy/setup.sh installs slurmctld slurmd slurm-client munge)"
done
# slurmd 22.05 cannot run without a cgroup filesystem (its cgroup plugin has
# no "disabled"): a chroot or container without /sys/fs/cgroup cannot host it.
mountpoint -q /sys/fs/cgroup 2> /dev/null || skip "slurmd needs a cgroup filesystem mounted at /sys/fs/cgroup"
export SLURM_CONF="$dir/slurm.conf"
started_munge=0
cleanup() {
  scancel --quiet --full "${job:-0}" 2> /dev/null
  for p in slurmd slurmctld; do [ -f "$dir/$p.pid" ] && kill -TERM "$(cat "$dir/$p.pid")" 2> /dev/null; done
  [ "$started_munge" = 1 ] && pkill -TERM -x munged
  sleep 1
  rm -rf "$dir"
}
trap cleanup EXIT

if ! munge -n 2> /dev/null | unmunge > /dev/null 2>&1; then
  [ -f /etc/munge/munge.key ] || fail "no /etc/munge/munge.key (reinstall munge)"
  mkdir -p /run/munge && chown munge:munge /run/munge
  su -s /bin/sh munge -c /usr/sbin/munged || fail "munged did not start"
  started_munge=1
  for _ in $(seq 1 50); do munge -n 2> /dev/null | unmunge > /dev/null 2>&1 && break; sleep 0.1; done
fi

node="$(hostname -s)"
port=$((20000 + $$ % 20000))
mkdir -p "$dir/state" "$dir/spool"
cat > "$SLURM_CONF" << EOF
ClusterName=irvic-test
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=irvic Nodes=$node Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:8
EOF
slurmctld || fail "slurmctld did not start"
slurmd || fail "slurmd did not start"
for _ in $(seq 1 100); do [ "$(sinfo -h -o %t 2> /dev/null)" = idle ] && break; sleep 0.2; done
[ "$(sinfo -h -o %t 2> /dev/null)" = idle ] || fail "the node is not idle: $(sinfo -h 2>&1)"

run="$dir/run"
IRVIC_BIN="$bin" IRVIC_ROOT="$src" sbatch --parsable --wait --nodes=1 --output="$dir/job.out" \
  "$src/deploy/slurm/irvic.sbatch" configs/goal_multiroom_n2s4.pbtxt --actors 2 --run-dir "$run" \
  --set runtime.total_env_steps=400000 > "$dir/sbatch.out" 2>&1 &
sbatch_pid=$!
for _ in $(seq 1 300); do [ -s "$run/endpoint" ] && break; sleep 0.1; done
job="$(head -n 1 "$dir/sbatch.out" 2> /dev/null)"
[ -s "$run/endpoint" ] || fail "the job's learner wrote no endpoint (job '$job')"
endpoint="$(head -n 1 "$run/endpoint")"
rows() { [ -f "$run/metrics.csv" ] && echo $(($(wc -l < "$run/metrics.csv") - 1)) || echo 0; }
for _ in $(seq 1 1200); do [ "$(rows)" -ge 100 ] && break; sleep 0.1; done
[ "$(rows)" -ge 100 ] || fail "no progress: $(rows) updates"
pkill -KILL -f "irvic-actor --learner $endpoint --actor-id 1" || fail "no actor 1 process to kill"
echo "killed actor 1 at $(rows) updates"
for _ in $(seq 1 3000); do kill -0 "$sbatch_pid" 2> /dev/null || break; sleep 0.1; done
kill -0 "$sbatch_pid" 2> /dev/null && fail "the job did not finish within 300 s"
wait "$sbatch_pid" || fail "sbatch --wait failed: $(cat "$dir/sbatch.out")"
[ -f "$run/done.json" ] || fail "no done.json: the run did not finish"
case "$endpoint" in tcp://*:*) ;; *) fail "endpoint '$endpoint' is not tcp://ADDRESS:PORT" ;; esac
[ -f "$run/keys/learner.pub" ] && [ -n "$(ls "$run/keys/allowed")" ] || fail "no CURVE keys in the run dir"
grep -q "SLURM job $job: learner on $node" "$dir/job.out" || fail "the job did not run in --slurm mode"
grep -q "actor 1 died (exit .*); restarting it" "$dir/job.out" || fail "the killed actor was not restarted"
joins=$(grep -c "joined from" "$run/learner.log")
[ "$joins" -ge 3 ] || fail "$joins actor joins (2 and the restarted one expected)"

dp="$dir/dp"
IRVIC_BIN="$bin" IRVIC_ROOT="$src" sbatch --parsable --wait --nodes=1 --ntasks=2 --output="$dir/dp.out" \
  "$src/deploy/slurm/irvic_data_parallel.sbatch" configs/goal_multiroom_n2s4.pbtxt --actors 1 --run-dir "$dp" \
  --port $((port + 10)) --set runtime.total_env_steps=100000 > "$dir/dp_sbatch.out" 2>&1 ||
  fail "the data-parallel job failed: $(cat "$dir/dp_sbatch.out")"
dp_job="$(head -n 1 "$dir/dp_sbatch.out")"
grep -q "SLURM job $dp_job: 2 learners x 1 actors" "$dir/dp.out" || fail "the data-parallel job did not start its two learners"
[ -f "$dp/rank-0/done.json" ] || fail "no done.json in rank 0's run dir: the data-parallel run did not finish"
head -n 1 "$dp/rank-0/metrics.csv" | grep -q collective_ms || fail "rank 0's metrics have no collective_ms: not a data-parallel run"
[ ! -f "$dp/rank-1/metrics.csv" ] || fail "rank 1 wrote metrics.csv: rank 0 is the run's one writer"
grep -q "^1: " "$dir/dp.out" || fail "no output from task 1 of the data-parallel job"
echo "PASSED: job $job, learner at $endpoint with CURVE, actor 1 killed and restarted ($joins joins), run finished;" \
  "data-parallel job $dp_job: 2 learners, one task each, finished"
