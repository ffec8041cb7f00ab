#!/usr/bin/env bash
# Learning with one learner against two data-parallel learners, over seeds:
# one learner with 2 actor processes (deploy/launch.sh), against 2 learners
# with 1 actor each and half the config's a2c.batch_envs each, the same update
# size (deploy/launch_data_parallel.sh), all over TCP; then one summary line
# per run (tools/lag_parity_summary.py).
#   tools/run_data_parallel_parity.sh OUT_DIR CONFIG "SEEDS" [--set key=value ...]
# e.g. the goal A2C on N2S4 at 800k steps:
#   tools/run_data_parallel_parity.sh runs/dp-parity/n2s4 configs/goal_multiroom_n2s4.pbtxt "2 3 4 5 6" \
#       --set runtime.total_env_steps=800000
# Run dirs: OUT_DIR/one-learner-sS, OUT_DIR/ranks/two-learners-sS/rank-{0,1}
# and OUT_DIR/two-learners-sS, a link to rank 0's (the one with the metrics). A run that finished
# before (tools/rundir.py finished) is kept. IRVIC_BIN picks another build.
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/rundir.sh
if [ $# -lt 3 ]; then
  echo "usage: tools/run_data_parallel_parity.sh OUT_DIR CONFIG \"SEEDS\" [--set key=value ...]" >&2
  exit 2
fi
out="$1" config="$2" seeds="$3"
shift 3
mkdir -p "$out/ranks"
port=5900
for seed in $seeds; do
  dir="$out/one-learner-s$seed"
  port=$((port + 8))
  if ! run_finished "$dir"; then
    rm -rf "$dir"
    bash deploy/launch.sh "$config" --actors 2 --run-dir "$dir" --url "tcp://127.0.0.1:$port" \
      --set "seed=$seed" "$@" > "$dir.log" 2>&1 || { echo "one learner, seed $seed: failed, see $dir.log" >&2; exit 1; }
  fi
  dir="$out/two-learners-s$seed"
  run_finished "$dir" && continue
  rm -rf "$dir" "$out/ranks/two-learners-s$seed"
  bash deploy/launch_data_parallel.sh "$config" --learners 2 --actors 1 --run-dir "$out/ranks/two-learners-s$seed" \
    --port "$((port + 2))" --set "seed=$seed" "$@" > "$dir.log" 2>&1 ||
    { echo "two learners, seed $seed: failed, see $dir.log" >&2; exit 1; }
  ln -s "ranks/two-learners-s$seed/rank-0" "$dir"  # rank 0 holds the metrics
done
/usr/bin/env python3 tools/lag_parity_summary.py "$out"
