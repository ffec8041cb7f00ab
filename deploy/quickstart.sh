#!/usr/bin/env bash
# The main job on this machine: installs dependencies if missing, builds, then
# trains IR-VIC (beta 1e-3) in a 7x7 room with a learner and 2 actors embedded
# in one process (configs/irvic_room_quickstart.pbtxt, about 20 s on 2 cores)
# and draws the heatmap of necessary option information as a PNG.
# Extra arguments go to irvic-learner (e.g. --set runtime.total_env_steps=1600000).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
bash deploy/build.sh
run_dir="runs/quickstart-$(date +%Y%m%d-%H%M%S)"
build/bin/irvic-learner --config configs/irvic_room_quickstart.pbtxt --run-dir "$run_dir" \
  --set runtime.learner_url=inproc://quickstart --set runtime.progress_interval_s=2 --embedded-actors 2 "$@"
build/bin/irvic-heatmap --run-dir "$run_dir" --episodes 1024
/usr/bin/python3 tools/plot_heatmap.py "$run_dir/heatmap.json" "$run_dir/heatmap.png"
echo "quickstart: heatmap in $run_dir/heatmap.png; metrics in $run_dir/metrics.csv, the artifact in $run_dir/artifact"
