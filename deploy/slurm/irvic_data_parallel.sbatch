#!/usr/bin/env bash
#SBATCH --job-name=irvic-dp
#SBATCH --output=irvic-dp-%j.out
# Data-parallel learners as one SLURM job, one task per learner: each task runs
# its learner and N actors on its node (deploy/launch.sh), Gloo between the
# learners, the rendezvous served by task 0 on the job's first node:
#   sbatch --ntasks=L [--nodes=...] deploy/slurm/irvic_data_parallel.sbatch CONFIG --actors N --run-dir DIR [--port P] [--set field=value]...
# Submit from the repository root (or set IRVIC_ROOT); DIR must be on a
# filesystem all nodes share. Learner R's run dir is DIR/rank-R; rank 0's holds
# the metrics, checkpoints and done.json. The config's a2c.batch_envs (or a
# --set of it) is the whole update's: each learner takes batch_envs / L, as
# deploy/launch_data_parallel.sh does. Learner R listens on
# 127.0.0.1:(P + 2R) (and P + 2R + 1) for its own actors, the rendezvous on the
# first node's address, port P + 2L; P defaults to 5555. scancel stops every
# rank (rank 0 checkpoints first); submitting again on the same DIR resumes.
# The job exits non-zero when a rank failed.
set -uo pipefail
usage() { echo "usage: sbatch --ntasks=L deploy/slurm/irvic_data_parallel.sbatch CONFIG --actors N --run-dir DIR [--port P] [--set field=value]..." >&2; exit 2; }
root="${IRVIC_ROOT:-${SLURM_SUBMIT_DIR:-.}}"
[ -x "$root/deploy/launch.sh" ] || {
  echo "irvic_data_parallel.sbatch: no deploy/launch.sh under $root: submit from the repository root or set IRVIC_ROOT" >&2
  exit 2
}
cd "$root" || exit 2
source tools/rundir.sh

config="" actors="" run_dir="" port=5555 sets=() batch_envs=""
args=("$@")
while [ $# -gt 0 ]; do
  case "$1" in
    --actors) actors="$2"; shift 2 ;;
    --run-dir) run_dir="$2"; shift 2 ;;
    --port) port="$2"; shift 2 ;;
    --set)
      case "$2" in a2c.batch_envs=*) batch_envs="${2#a2c.batch_envs=}" ;; *) sets+=(--set "$2") ;; esac
      shift 2 ;;
    -*) echo "irvic_data_parallel.sbatch: unknown option $1" >&2; usage ;;
    *) if [ -z "$config" ]; then config="$1"; shift; else echo "irvic_data_parallel.sbatch: unexpected argument $1" >&2; usage; fi ;;
  esac
done
[ -n "$config" ] && [ -n "$run_dir" ] || usage
[ -f "$config" ] || { echo "irvic_data_parallel.sbatch: no such config: $config" >&2; exit 2; }
[ -n "${SLURM_JOB_ID:-}" ] && command -v srun > /dev/null ||
  { echo "irvic_data_parallel.sbatch: run it with sbatch (it needs a SLURM allocation and srun)" >&2; exit 2; }
learners="${SLURM_NTASKS:-1}"
[ "$learners" -ge 2 ] ||
  { echo "irvic_data_parallel.sbatch: $learners task: submit with --ntasks=L, L >= 2 (one learner: deploy/slurm/irvic.sbatch)" >&2; exit 2; }
[[ "$actors" =~ ^[0-9]+$ ]] && [ "$actors" -ge 1 ] ||
  { echo "irvic_data_parallel.sbatch: --actors (per learner) needs a number >= 1, got '$actors'" >&2; exit 2; }
[[ "$port" =~ ^[0-9]+$ ]] && [ $((port + 2 * learners)) -le 65535 ] ||
  { echo "irvic_data_parallel.sbatch: --port $port leaves no room for $learners learners" >&2; exit 2; }
if [ -z "$batch_envs" ]; then
  batch_envs="$(sed -n 's/^ *batch_envs: *\([0-9]*\).*/\1/p' "$config" | head -n 1)"
  batch_envs="${batch_envs:-64}"  # config.proto's default
fi
if ! [[ "$batch_envs" =~ ^[0-9]+$ ]] || [ $((batch_envs % learners)) -ne 0 ]; then
  echo "irvic_data_parallel.sbatch: a2c.batch_envs $batch_envs does not split into $learners equal parts" >&2
  exit 2
fi

if [ -n "${IRVIC_DP_TASK:-}" ]; then
  # One task of the job step below: learner SLURM_PROCID and its actors.
  r="$SLURM_PROCID"
  here="$(bash deploy/node_address.sh "${SLURMD_NODENAME:-$(hostname -s)}")" || exit 2
  exec bash deploy/launch.sh "$config" --actors "$actors" --run-dir "$(run_rank "$run_dir" "$r")" \
    --url "tcp://127.0.0.1:$((port + 2 * r))" "${sets[@]}" --set "a2c.batch_envs=$((batch_envs / learners))" \
    --set "runtime.data_parallel.world_size=$learners" --set "runtime.data_parallel.rank=$r" \
    --set "runtime.data_parallel.store_address=$IRVIC_DP_STORE" \
    --set "runtime.data_parallel.interface_address=$here"
fi

first="$(scontrol show hostnames "$SLURM_JOB_NODELIST" | head -n 1)"
[ -n "$first" ] || { echo "irvic_data_parallel.sbatch: SLURM_JOB_NODELIST '$SLURM_JOB_NODELIST' names no node" >&2; exit 2; }
store="$(bash deploy/node_address.sh "$first"):$((port + 2 * learners))" || exit 2
mkdir -p "$run_dir"
echo "irvic-dp: SLURM job $SLURM_JOB_ID: $learners learners x $actors actors, rendezvous at $store, metrics in $(run_rank "$run_dir" 0)"
# srun forwards scancel's SIGTERM to every task; each launch.sh stops its learner.
IRVIC_DP_TASK=1 IRVIC_DP_STORE="$store" srun --ntasks="$learners" --label \
  bash "$root/deploy/slurm/irvic_data_parallel.sbatch" "${args[@]}"
