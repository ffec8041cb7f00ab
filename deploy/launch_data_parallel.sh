#!/usr/bin/env bash
# Starts L data-parallel learners on this machine as one run, each with its own
# N actor processes (deploy/launch.sh per rank, Gloo between the learners):
#   deploy/launch_data_parallel.sh CONFIG --learners L --actors N [--run-dir DIR] [--port P] [--set field=value]...
# Rank R's run dir is DIR/rank-R; rank 0's holds the metrics, checkpoints and
# done.json. Rank R's learner listens on tcp://127.0.0.1:(P + 2R) (P + 2R + 1
# too), the rendezvous on 127.0.0.1:(P + 2L); P defaults to 5555. The config's
# a2c.batch_envs (or a --set of it) is the whole update's: each rank takes
# batch_envs / L, so that the update is the one a single learner makes.
# Ctrl-C stops every rank (rank 0 checkpoints first). Starting on an existing
# DIR resumes the run from rank 0's newest checkpoint. Exits with the first
# failing rank's status, 0 when every rank finished. Across hosts, run
# deploy/launch.sh on each with the runtime.data_parallel settings (docs/runtime.md).
set -uo pipefail

usage() { sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
root="$(cd "$(dirname "$0")/.." && pwd)"
source "$root/tools/rundir.sh"

config="" learners="" actors="" run_dir="" port=5555 sets=() batch_envs=""
while [ $# -gt 0 ]; do
  case "$1" in
    --learners) learners="$2"; shift 2 ;;
    --actors) actors="$2"; shift 2 ;;
    --run-dir) run_dir="$2"; shift 2 ;;
    --port) port="$2"; shift 2 ;;
    --set)
      case "$2" in a2c.batch_envs=*) batch_envs="${2#a2c.batch_envs=}" ;; *) sets+=(--set "$2") ;; esac
      shift 2 ;;
    -h|--help) usage ;;
    -*) echo "launch_data_parallel.sh: unknown option $1" >&2; usage ;;
    *) if [ -z "$config" ]; then config="$1"; shift; else echo "launch_data_parallel.sh: unexpected argument $1" >&2; usage; fi ;;
  esac
done
[ -n "$config" ] || usage
[ -f "$config" ] || { echo "launch_data_parallel.sh: no such config: $config" >&2; exit 2; }
[[ "$learners" =~ ^[0-9]+$ ]] && [ "$learners" -ge 2 ] ||
  { echo "launch_data_parallel.sh: --learners needs a number >= 2, got '$learners' (one learner: deploy/launch.sh)" >&2; exit 2; }
[[ "$actors" =~ ^[0-9]+$ ]] && [ "$actors" -ge 1 ] ||
  { echo "launch_data_parallel.sh: --actors (per learner) needs a number >= 1, got '$actors'" >&2; exit 2; }
[[ "$port" =~ ^[0-9]+$ ]] && [ $((port + 2 * learners)) -le 65535 ] ||
  { echo "launch_data_parallel.sh: --port $port leaves no room for $learners learners" >&2; exit 2; }
if [ -z "$batch_envs" ]; then
  batch_envs="$(sed -n 's/^ *batch_envs: *\([0-9]*\).*/\1/p' "$config" | head -n 1)"
  batch_envs="${batch_envs:-64}"  # config.proto's default
fi
if ! [[ "$batch_envs" =~ ^[0-9]+$ ]] || [ $((batch_envs % learners)) -ne 0 ]; then
  echo "launch_data_parallel.sh: a2c.batch_envs $batch_envs does not split into $learners equal parts" >&2
  exit 2
fi
[ -n "$run_dir" ] || run_dir="$root/runs/$(basename "$config" .pbtxt)-dp$learners-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$run_dir"

pids=()
on_interrupt() {
  echo "launch_data_parallel: stopping every rank" >&2
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null; done
}
trap on_interrupt INT TERM
for ((r = 0; r < learners; r++)); do
  bash "$root/deploy/launch.sh" "$config" --actors "$actors" --run-dir "$(run_rank "$run_dir" "$r")" \
    --url "tcp://127.0.0.1:$((port + 2 * r))" "${sets[@]}" --set "a2c.batch_envs=$((batch_envs / learners))" \
    --set "runtime.data_parallel.world_size=$learners" --set "runtime.data_parallel.rank=$r" \
    --set "runtime.data_parallel.store_address=127.0.0.1:$((port + 2 * learners))" \
    > >(sed -u "s/^/[rank $r] /") 2>&1 &
  pids+=($!)
done
echo "launch_data_parallel: $learners learners x $actors actors in $run_dir (metrics in $(run_rank "$run_dir" 0))"
rc=0
for r in "${!pids[@]}"; do
  # A wait cut short by Ctrl-C is waited for again: the ranks are stopping.
  while true; do
    wait "${pids[$r]}"; status=$?
    kill -0 "${pids[$r]}" 2>/dev/null || break
  done
  [ "$rc" -eq 0 ] && [ "$status" -ne 0 ] && rc=$status
done
exit "$rc"
