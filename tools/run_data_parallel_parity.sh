#!/usr/bin/env bash
# Learning with one learner against two data-parallel learners, over seeds:
# one learner with 2 actor processes, against 2 learners with 1 actor each and
# half the config's a2c.batch_envs each (the same update size), all over TCP
# (deploy/launch.sh); then one summary line per run (tools/lag_parity_summary.py).
#   tools/run_data_parallel_parity.sh OUT_DIR CONFIG "SEEDS" [--set key=value ...]
# e.g. the goal A2C on N2S4 at 800k steps:
#   tools/run_data_parallel_parity.sh runs/dp-parity/n2s4 configs/goal_multiroom_n2s4.pbtxt "2 3 4 5 6" \
#       --set runtime.total_env_steps=800000
# Run dirs: OUT_DIR/one-learner-sS, OUT_DIR/two-learners-sS (rank 0, the one
# with the metrics) and OUT_DIR/rank1/two-learners-sS. A run that finished
# before (done.json) is kept. IRVIC_BIN picks another build.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 3 ]; then
  echo "usage: tools/run_data_parallel_parity.sh OUT_DIR CONFIG \"SEEDS\" [--set key=value ...]" >&2
  exit 2
fi
out="$1" config="$2" seeds="$3"
shift 3
batch_envs="$(sed -n 's/^ *batch_envs: *\([0-9]*\).*/\1/p' "$config" | head -n 1)"
batch_envs="${batch_envs:-64}"
[ $((batch_envs % 2)) -eq 0 ] || { echo "a2c.batch_envs $batch_envs does not split in two" >&2; exit 2; }
mkdir -p "$out/rank1"
port=5900
for seed in $seeds; do
  dir="$out/one-learner-s$seed"
  port=$((port + 6))
  if [ ! -f "$dir/done.json" ]; then
    rm -rf "$dir"
    bash deploy/launch.sh "$config" --actors 2 --run-dir "$dir" --url "tcp://127.0.0.1:$port" \
      --set "seed=$seed" "$@" > "$dir.log" 2>&1 || { echo "one learner, seed $seed: failed, see $dir.log" >&2; exit 1; }
  fi
  dir="$out/two-learners-s$seed"
  [ -f "$dir/done.json" ] && continue
  rm -rf "$dir" "$out/rank1/two-learners-s$seed"
  pids=()
  for r in 0 1; do
    rank_dir="$dir"
    [ "$r" = 1 ] && rank_dir="$out/rank1/two-learners-s$seed"
    bash deploy/launch.sh "$config" --actors 1 --run-dir "$rank_dir" --url "tcp://127.0.0.1:$((port + 2 + 2 * r))" \
      --set "seed=$seed" --set "a2c.batch_envs=$((batch_envs / 2))" --set runtime.data_parallel.world_size=2 \
      --set "runtime.data_parallel.rank=$r" --set "runtime.data_parallel.store_address=127.0.0.1:$((29500 + port))" \
      "$@" > "$rank_dir.log" 2>&1 &
    pids+=($!)
  done
  for r in 0 1; do
    wait "${pids[$r]}" || { echo "two learners, seed $seed: rank $r failed, see its log in $out" >&2; exit 1; }
  done
done
/usr/bin/env python3 tools/lag_parity_summary.py "$out"
