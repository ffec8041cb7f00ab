#!/usr/bin/env bash
# One option-discovery config over seeds, the way the quick start runs it
# (learner + 2 embedded actors, max_policy_lag 0, so each run is a function of
# its seed on one machine), one run at a time, each followed by its heatmap
# of the final parameters (the tool's 262,144 episodes) with, on FourRooms, the quick start's verdict
# (tools/option_verdict.sh), and the plot of its decoder confusion. Appends
# one row per seed to OUT_DIR/seeds.tsv (commit, CPU, figures, verdict,
# training time) and archives what the row rests on under ARCHIVE_DIR/seed-S
# (default: none): metrics.jsonl.xz, heatmap.json/.png, confusion.png, artifact.json.
#   tools/run_option_seeds.sh OUT_DIR CONFIG "SEEDS" [--set key=value ...]
# e.g. the quick start's config over the tuning seeds:
#   ARCHIVE_DIR=results/option_seeds/tuning tools/run_option_seeds.sh runs/seeds/tuning configs/irvic_fourrooms.pbtxt "1 2 3"
# A seed whose run finished before (tools/rundir.py finished) is only measured again.
# IRVIC_BIN picks another build's binaries (default build/bin), IRVIC_COMMIT names their commit.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 3 ]; then
  echo "usage: tools/run_option_seeds.sh OUT_DIR CONFIG \"SEEDS\" [--set key=value ...]" >&2
  exit 2
fi
out="$1" config="$2" seeds="$3"
shift 3
bin="${IRVIC_BIN:-build/bin}"
archive="${ARCHIVE_DIR:-}"
source tools/option_verdict.sh
source tools/rundir.sh
mkdir -p "$out"
# The commit of the binaries: IRVIC_COMMIT where IRVIC_BIN holds another build's.
commit="${IRVIC_COMMIT:-$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- common learner actor proto configs tools/heatmap || echo "+changes")}"
cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -n 1)
table="$out/seeds.tsv"
[ -f "$table" ] || printf 'seed\tcommit\tcpu\tK\toptions_reached\tempowerment\tdoorway_ratio\tdoorway_percentile\tdoorway_auc\tauc_low\tauc_high\tin_range\ttraining_s\targs\n' > "$table"
for seed in $seeds; do
  dir="$out/seed-$seed"
  training_s=""
  if ! run_finished "$dir"; then
    rm -rf "$dir"
    start=$(date +%s)
    "$bin/irvic-learner" --config "$config" --run-dir "$dir" --embedded-actors 2 --set runtime.min_actors=2 \
      --set "runtime.learner_url=inproc://seed-$seed" --set "seed=$seed" --quiet "$@" > "$dir.log" 2>&1 ||
      { echo "seed $seed: the run failed, see $dir.log" >&2; exit 1; }
    training_s=$(( $(date +%s) - start ))
  fi
  # The verdict is FourRooms' (its doorway statistics); other envs report their figures only.
  verdict_flags=()
  grep -q 'name: *"FourRooms' "$(run_file "$dir" config)" && verdict_flags=("${option_verdict[@]}")
  "$bin/irvic-heatmap" --run-dir "$dir" "${option_map[@]}" "${verdict_flags[@]}" > "$dir.heatmap.log" 2>&1 ||
    { echo "seed $seed: the heatmap failed, see $dir.heatmap.log" >&2; exit 1; }
  heatmap_json="$(run_file "$dir" heatmap_json)" heatmap_png="$(run_file "$dir" heatmap_png)"
  confusion_png="$(run_file "$dir" confusion_png)"
  /usr/bin/python3 tools/plot_heatmap.py "$heatmap_json" "$heatmap_png" > /dev/null
  /usr/bin/python3 tools/plot_confusion.py "$dir" "$confusion_png" > /dev/null
  verdict=$(tail -n 1 "$dir.heatmap.log")
  in_range=n/a
  if [ ${#verdict_flags[@]} -gt 0 ]; then
    in_range=no
    case "$verdict" in "in the expected range"*) in_range=yes ;; esac
  fi
  row=$(/usr/bin/python3 -c '
import json, sys
h = json.load(open(sys.argv[1]))
f = lambda k, d=3: "" if h.get(k) is None else f"{h[k]:.{d}f}"
print("\t".join([str(h["K"]), f("options_reached", 0), f("empowerment"), f("doorway_ratio", 2),
                 f("doorway_percentile", 2), f("doorway_auc"), f("doorway_auc_low"), f("doorway_auc_high")]))' "$heatmap_json")
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$seed" "$commit" "$cpu" "$row" "$in_range" "$training_s" "$*" >> "$table"
  if [ -n "$archive" ]; then
    mkdir -p "$archive/seed-$seed"
    xz -9 -c "$(run_file "$dir" metrics_jsonl)" > "$(run_file "$archive/seed-$seed" metrics_jsonl_xz)"
    cp "$heatmap_json" "$heatmap_png" "$confusion_png" "$(run_file "$dir" artifact_description)" "$archive/seed-$seed/"
    # Appended, not copied: two loops over one archive each add their own rows.
    [ -f "$archive/seeds.tsv" ] || head -n 1 "$table" > "$archive/seeds.tsv"
    tail -n 1 "$table" >> "$archive/seeds.tsv"
  fi
  echo "seed $seed (${training_s:-done before} s): $(head -n 1 "$dir.heatmap.log"); $verdict"
done
