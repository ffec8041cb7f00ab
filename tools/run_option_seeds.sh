#!/usr/bin/env bash
# One option-discovery config over seeds, the way the quick start runs it
# (learner + 2 embedded actors, max_policy_lag 0, so each run is a function of
# its seed on one machine), each followed by its heatmap (the tool's 262,144 episodes);
# one line per seed for the table in results/README.md.
#   tools/run_option_seeds.sh OUT_DIR CONFIG "SEEDS" [--set key=value ...]
# e.g. the quick start's config over seeds 1-5:
#   tools/run_option_seeds.sh runs/seeds/fourrooms configs/irvic_fourrooms.pbtxt "1 2 3 4 5"
# A seed whose run finished before (done.json) is only measured again.
# IRVIC_BIN picks another build's binaries (default build/bin).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 3 ]; then
  echo "usage: tools/run_option_seeds.sh OUT_DIR CONFIG \"SEEDS\" [--set key=value ...]" >&2
  exit 2
fi
out="$1" config="$2" seeds="$3"
shift 3
bin="${IRVIC_BIN:-build/bin}"
mkdir -p "$out"
for seed in $seeds; do
  dir="$out/seed-$seed"
  wall="done before"
  if [ ! -f "$dir/done.json" ]; then
    rm -rf "$dir"
    start=$(date +%s)
    "$bin/irvic-learner" --config "$config" --run-dir "$dir" --embedded-actors 2 --set runtime.min_actors=2 \
      --set "runtime.learner_url=inproc://seed-$seed" --set "seed=$seed" --quiet "$@" > "$dir.log" 2>&1 ||
      { echo "seed $seed: the run failed, see $dir.log" >&2; exit 1; }
    wall="$(( $(date +%s) - start )) s"
  fi
  "$bin/irvic-heatmap" --run-dir "$dir" > "$dir.heatmap.log" 2>&1 ||
    { echo "seed $seed: the heatmap failed, see $dir.heatmap.log" >&2; exit 1; }
  reached=$(grep -o '"options_reached": [0-9.]*' "$dir/artifact/artifact.json" | grep -o '[0-9.]*$')
  echo "seed $seed ($wall): $(head -n 1 "$dir.heatmap.log"), artifact options reached $reached"
done
