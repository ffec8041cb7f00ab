#!/usr/bin/env bash
# The main job on this machine: installs dependencies if missing, builds, then
# trains IR-VIC (beta 1e-3) on FourRooms with a learner and 2 actors embedded
# in one process (configs/irvic_fourrooms.pbtxt, 32M env steps, about 6 min
# on 2 cores) and draws the heatmap of necessary option information as a PNG.
# Extra arguments go to irvic-learner; for a 20 s version in a 7x7 room:
#   deploy/quickstart.sh --config configs/irvic_room_quickstart.pbtxt
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
bash deploy/build.sh
config=configs/irvic_fourrooms.pbtxt
# The verdict of a run that found the doorways: the last line says whether this one did.
source tools/option_verdict.sh
expect=("${option_verdict[@]}")
if [ "${1:-}" = "--config" ]; then config="$2"; expect=(); shift 2; fi
run_dir="runs/quickstart-$(date +%Y%m%d-%H%M%S)"
if [ ${#expect[@]} -gt 0 ]; then
  echo "quickstart: training 32M env steps, about 6 min on 2 cores (AMD EPYC, 2026-12-22), then about 1 min for the heatmap; the progress line gives the ETA every 5 s"
fi
build/bin/irvic-learner --config "$config" --run-dir "$run_dir" \
  --set runtime.learner_url=inproc://quickstart --set runtime.min_actors=2 --set runtime.progress_interval_s=5 \
  --embedded-actors 2 "$@"
build/bin/irvic-heatmap --run-dir "$run_dir" "${expect[@]}" | tee "$run_dir/heatmap.txt"
/usr/bin/python3 tools/plot_heatmap.py "$run_dir/heatmap.json" "$run_dir/heatmap.png"
echo "quickstart: heatmap in $run_dir/heatmap.png; metrics in $run_dir/metrics.csv; transfer artifact in $run_dir/artifact"
if [ ${#expect[@]} -gt 0 ]; then
  verdict=$(tail -n 1 "$run_dir/heatmap.txt")
  case "$verdict" in
    "in the expected range"*) echo "quickstart: the run found the doorways: $verdict" ;;
    *) echo "quickstart: the run did not find the doorways: $verdict; the committed config lands on a minority of seeds (README): try the best remedies under tuning, 7 of 10 tuning seeds in range in 24M steps (results/README.md, \"Tuning round 1\", tuning-L): deploy/quickstart.sh --set method.options.merged_option_threshold=0.5 --set method.options.stratified_options=true --set method.options.entropy_loss_after_gate=0.006 --set method.options.curriculum_when_all_reached=true --set method.options.curriculum_reached_slack=1 --set method.options.disagreement_bonus=10 --set method.options.merged_option_moves_at_ceiling=4 --set runtime.total_env_steps=24000000" ;;
  esac
fi
