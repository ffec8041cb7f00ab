#!/usr/bin/env bash
# Regenerates the option-discovery results (results/log.md): pretraining
# runs on FourRooms and the maze (IR-VIC beta 1e-3, beta 1, DIAYN) and on
# MultiRoom N2S6 / N2S10 (the transfer artifacts: IR-VIC, DIAYN and InfoBot's),
# then the heatmaps of the option runs.
#   tools/run_option_results.sh [RUN_ROOT=runs/options] [NAME...]
# NAME may also be multiroom-n2s10-irvic-h128-b<BETA> for any beta (the sweep).
# IRVIC_BIN picks another build's binaries (default build/bin).
# Each run is `irvic-learner --embedded-actors 2` on its committed config
# (reproducible from the seed: max_policy_lag 0, min_actors 2); a finished run
# (its final checkpoint at the step budget exists) is not run again.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
source tools/rundir.sh
out="${1:-runs/options}"
shift || true
only=("$@")
mkdir -p "$out" results/heatmaps

# The runs are the manifest's (configs/experiments/paper.pbtxt), checked by
# irvic-experiment, which also knows the beta sweep's
# multiroom-n2s10-irvic-h128-b<BETA> names and refuses unknown ones.
bin="${IRVIC_BIN:-build/bin}"
listing="$("$bin/irvic-experiment" --manifest configs/experiments/paper.pbtxt --pretraining "${only[@]}")"
mapfile -t entries <<< "$listing"
for entry in "${entries[@]}"; do
  IFS=$'\t' read -r name config heatmap_episodes sets <<< "$entry"
  extra=()
  for s in $sets; do extra+=(--set "$s"); done
  dir="$out/$name"
  if run_finished "$dir"; then
    echo "== $name: done before, skipped"
  else
    echo "== $name: training ($config ${extra[*]})"
    start=$(date +%s)
    "$bin/irvic-learner" --config "$config" --run-dir "$dir" --embedded-actors 2 \
      --set "runtime.learner_url=inproc://$name" --set runtime.min_actors=2 --quiet "${extra[@]}" \
      >> "$dir.log" 2>&1 || { echo "$name failed, see $dir.log"; exit 1; }
    cp "$dir.log" "$(run_file "$dir" learner_log)"
    echo "   $(( $(date +%s) - start )) s"
  fi
  [ "$heatmap_episodes" -lt 0 ] && continue  # no options to map (InfoBot)
  episodes=()
  [ "$heatmap_episodes" -gt 0 ] && episodes=(--episodes "$heatmap_episodes")
  "$bin/irvic-heatmap" --run-dir "$dir" "${episodes[@]}"
  /usr/bin/python3 tools/plot_heatmap.py "$(run_file "$dir" heatmap_json)" "results/heatmaps/$name.png"
done
