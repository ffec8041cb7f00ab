#!/usr/bin/env bash
# The main job on this machine: installs dependencies if missing, builds, then
# trains IR-VIC (beta 1e-3) on FourRooms with a learner and 2 actors embedded
# in one process (configs/irvic_fourrooms.pbtxt, 24M env steps, about 5 min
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
source tools/rundir.sh
expect=("${option_verdict[@]}")
if [ "${1:-}" = "--config" ]; then config="$2"; expect=(); shift 2; fi
run_dir="runs/quickstart-$(date +%Y%m%d-%H%M%S)"
if [ ${#expect[@]} -gt 0 ]; then
  echo "quickstart: training 24M env steps, about 5 min on 2 cores (AMD EPYC, 2026-12-22), then about 1 min for the heatmap; the progress line gives the ETA every 5 s"
fi
build/bin/irvic-learner --config "$config" --run-dir "$run_dir" \
  --set runtime.learner_url=inproc://quickstart --set runtime.min_actors=2 --set runtime.progress_interval_s=5 \
  --embedded-actors 2 "$@"
heatmap_png="$(run_file "$run_dir" heatmap_png)" verdict_file="$(run_file "$run_dir" heatmap_txt)"
build/bin/irvic-heatmap --run-dir "$run_dir" "${option_map[@]}" "${expect[@]}" | tee "$verdict_file"
/usr/bin/python3 tools/plot_heatmap.py "$(run_file "$run_dir" heatmap_json)" "$heatmap_png"
echo "quickstart: heatmap in $heatmap_png; metrics in $(run_file "$run_dir" metrics_csv); transfer artifact in $(run_file "$run_dir" artifact)"
if [ ${#expect[@]} -gt 0 ]; then
  verdict=$(tail -n 1 "$verdict_file")
  case "$verdict" in
    "in the expected range"*) echo "quickstart: the run found the doorways: $verdict" ;;
    *) echo "quickstart: the run did not find the doorways: $verdict; see README, \"How often it lands\", for this config's confirmed rate; try another seed: deploy/quickstart.sh --set seed=N" ;;
  esac
fi
