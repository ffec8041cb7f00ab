#!/usr/bin/env bash
# Regenerates the option-discovery results (results/README.md): pretraining
# runs on FourRooms and the maze (IR-VIC beta 1e-3, beta 1, DIAYN) and on
# MultiRoom N2S6 / N2S10 (the transfer artifacts: IR-VIC, DIAYN and InfoBot's),
# then the heatmaps of the option runs.
#   tools/run_option_results.sh [RUN_ROOT=runs/options] [NAME...]
# NAME may also be multiroom-n2s10-irvic-b<BETA> for any beta (the sweep).
# Each run is `irvic-learner --embedded-actors 2` on its committed config
# (reproducible from the seed: max_policy_lag 0, min_actors 2); a finished run
# (its final checkpoint at the step budget exists) is not run again.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
out="${1:-runs/options}"
shift || true
only=("$@")
mkdir -p "$out" results/heatmaps

runs=(
  "fourrooms-irvic-b1e-3|configs/irvic_fourrooms.pbtxt|"
  "fourrooms-diayn|configs/irvic_fourrooms.pbtxt|--set method.options.objective=DIAYN"
  "fourrooms-irvic-b1|configs/irvic_fourrooms.pbtxt|--set method.options.beta=1"
  "multiroom-n2s6-irvic-b1e-2|configs/irvic_multiroom_n2s6.pbtxt|"
  "multiroom-n2s6-diayn|configs/irvic_multiroom_n2s6.pbtxt|--set method.options.objective=DIAYN"
  "multiroom-n2s10-irvic-b1e-2|configs/irvic_multiroom_n2s10.pbtxt|"
  "multiroom-n2s6-irvic-b1e-2-orth|configs/irvic_multiroom_n2s6.pbtxt|--set networks.gru_init=ORTHOGONAL"
  "infobot-multiroom-n2s6|configs/infobot_multiroom_n2s6.pbtxt|"
  "infobot-multiroom-n2s10|configs/infobot_multiroom_n2s10.pbtxt|"
  "multiroom-n2s10-diayn|configs/irvic_multiroom_n2s10.pbtxt|--set method.options.objective=DIAYN"
  "multiroom-n2s10-irvic-b1e-2-h128-orth|configs/irvic_multiroom_n2s10.pbtxt|--set method.options.hidden=128 --set method.options.z_dim=128 --set networks.gru_init=ORTHOGONAL --set runtime.total_env_steps=48000000"
  "maze-irvic-b1e-3|configs/irvic_maze.pbtxt|"
  "maze-diayn|configs/irvic_maze.pbtxt|--set method.options.objective=DIAYN"
  "maze-irvic-b1|configs/irvic_maze.pbtxt|--set method.options.beta=1"
)
# The N6S25 beta sweep's encoders: any requested multiroom-n2s10-irvic-b<BETA>
# not listed above is the N2S10 config at that beta (b0 is VIC).
for name in "${only[@]}"; do
  [[ "$name" =~ ^multiroom-n2s10-irvic-b(.+)$ ]] || continue
  beta="${BASH_REMATCH[1]}"
  if [[ ! " ${runs[*]} " =~ " $name|" ]]; then
    runs+=("$name|configs/irvic_multiroom_n2s10.pbtxt|--set method.options.beta=$beta")
  fi
done
for entry in "${runs[@]}"; do
  IFS='|' read -r name config extra <<< "$entry"
  if [ ${#only[@]} -gt 0 ] && [[ ! " ${only[*]} " =~ " $name " ]]; then continue; fi
  dir="$out/$name"
  # done.json marks a finished run (runs from before it: the log's last words).
  if [ -f "$dir/done.json" ] || grep -q "the step budget is reached" "$dir/learner.log" 2>/dev/null; then
    echo "== $name: done before, skipped"
  else
    echo "== $name: training ($config $extra)"
    start=$(date +%s)
    # shellcheck disable=SC2086
    build/bin/irvic-learner --config "$config" --run-dir "$dir" --embedded-actors 2 \
      --set "runtime.learner_url=inproc://$name" --set runtime.min_actors=2 --quiet $extra \
      >> "$dir.log" 2>&1 || { echo "$name failed, see $dir.log"; exit 1; }
    cp "$dir.log" "$dir/learner.log"
    echo "   $(( $(date +%s) - start )) s"
  fi
  [[ "$name" == infobot-* ]] && continue  # InfoBot has no options to map
  # DIAYN's map steps all K options per episode (its information is a mixture
  # over them): a quarter of the default episodes keeps it to minutes.
  episodes=()
  [[ "$name" == *-diayn ]] && episodes=(--episodes 65536)
  build/bin/irvic-heatmap --run-dir "$dir" "${episodes[@]}"
  /usr/bin/python3 tools/plot_heatmap.py "$dir/heatmap.json" "results/heatmaps/$name.png"
done
