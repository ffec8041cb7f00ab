#!/usr/bin/env bash
# Two short deterministic runs to compare before and after a refactoring
# (tools/same_metrics.py): the quick start's IR-VIC on FourRooms and a count
# transfer run on N5S4 with validations, each with 2 embedded actors.
#   tools/same_metrics_runs.sh OUT_DIR   # writes OUT_DIR/{quickstart,transfer}
#   IRVIC_BIN=/other/build/bin tools/same_metrics_runs.sh OUT_DIR   # another build's binaries
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: tools/same_metrics_runs.sh OUT_DIR}"
rm -rf "$out/quickstart" "$out/transfer"
bin="${IRVIC_BIN:-build/bin}"
common=(--embedded-actors 2 --set runtime.min_actors=2 --set seed=3 --quiet)
"$bin/irvic-learner" --config configs/irvic_fourrooms.pbtxt --run-dir "$out/quickstart" \
  --set runtime.learner_url=inproc://same-quickstart --set runtime.total_env_steps=400000 "${common[@]}"
"$bin/irvic-learner" --config configs/transfer/multiroom_n5s4.pbtxt --run-dir "$out/transfer" \
  --set runtime.learner_url=inproc://same-transfer --set method.goal.bonus.kind=COUNT \
  --set runtime.total_env_steps=60000 --set evaluation.interval_env_steps=20000 "${common[@]}"
echo "same_metrics_runs: $out/quickstart and $out/transfer"
