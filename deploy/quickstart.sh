#!/usr/bin/env bash
# The main job on this machine: installs dependencies if missing, builds, then
# trains the goal-conditioned policy on MultiRoom-N2-S4 (3x3 view) with a
# learner and 2 actors embedded in one process, about 20 s on 2 cores.
# Extra arguments go to irvic-learner (e.g. --set runtime.total_env_steps=1000000).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
bash deploy/build.sh
run_dir="runs/quickstart-$(date +%Y%m%d-%H%M%S)"
build/bin/irvic-learner --config configs/goal_multiroom_n2s4.pbtxt --run-dir "$run_dir" \
  --set runtime.learner_url=inproc://quickstart --set runtime.total_env_steps=500000 \
  --set runtime.progress_interval_s=2 --embedded-actors 2 "$@"
echo "quickstart: metrics in $run_dir/metrics.csv, checkpoints in $run_dir/checkpoints"
