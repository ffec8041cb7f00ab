#!/usr/bin/env bash
# The main job on this machine: installs dependencies if missing, builds, then
# trains IR-VIC (beta 1e-3) on FourRooms with a learner and 2 actors embedded
# in one process (the first 16M env steps of configs/irvic_fourrooms.pbtxt,
# about 8 min on 2 cores; the results run trains 32M) and draws the heatmap of
# necessary option information as a PNG.
# Extra arguments go to irvic-learner; for a 20 s version in a 7x7 room:
#   deploy/quickstart.sh --config configs/irvic_room_quickstart.pbtxt
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
bash deploy/build.sh
config=configs/irvic_fourrooms.pbtxt
budget=(--set runtime.total_env_steps=16000000)
# Where the default run lands on most seeds (README, quick start); the last
# line says whether this one did.
expect=(--expect 'K>=8' --expect 'empowerment>=1.5' --expect 'doorway_ratio>=2')
if [ "${1:-}" = "--config" ]; then config="$2"; budget=(); expect=(); shift 2; fi
run_dir="runs/quickstart-$(date +%Y%m%d-%H%M%S)"
build/bin/irvic-learner --config "$config" --run-dir "$run_dir" \
  --set runtime.learner_url=inproc://quickstart --set runtime.min_actors=2 --set runtime.progress_interval_s=5 \
  --embedded-actors 2 "${budget[@]}" "$@"
build/bin/irvic-heatmap --run-dir "$run_dir" --episodes 65536 "${expect[@]}" | tee "$run_dir/heatmap.txt"
/usr/bin/python3 tools/plot_heatmap.py "$run_dir/heatmap.json" "$run_dir/heatmap.png"
echo "quickstart: heatmap in $run_dir/heatmap.png; metrics in $run_dir/metrics.csv; transfer artifact in $run_dir/artifact"
if [ ${#expect[@]} -gt 0 ]; then
  verdict=$(tail -n 1 "$run_dir/heatmap.txt")
  case "$verdict" in
    "in the expected range"*) echo "quickstart: $verdict, where this run lands on most seeds" ;;
    *) echo "quickstart: $verdict; most seeds land in it (README): run again with another seed (--set seed=2) or train the config's full 32M steps (--set runtime.total_env_steps=32000000)" ;;
  esac
fi
