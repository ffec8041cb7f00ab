#!/usr/bin/env bash
# Learning at max_policy_lag 0 against lag 1 with each off-policy correction,
# over seeds: 2 actor processes over TCP (deploy/launch.sh), one run per
# (variant, seed), then one summary line per run (tools/lag_parity_summary.py).
#   tools/run_lag_parity.sh OUT_DIR CONFIG "SEEDS" [--set key=value ...]
# e.g. the goal A2C on N2S4 at 800k steps:
#   tools/run_lag_parity.sh runs/lag-parity/n2s4 configs/goal_multiroom_n2s4.pbtxt "2 3 4 5 6" \
#       --set runtime.total_env_steps=800000
# Variants: lag0 (TRUNCATED_IS, the default), lag1-vtrace, lag1-is. A run
# that finished before (tools/rundir.py finished) is kept. IRVIC_BIN picks another build.
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/rundir.sh
if [ $# -lt 3 ]; then
  echo "usage: tools/run_lag_parity.sh OUT_DIR CONFIG \"SEEDS\" [--set key=value ...]" >&2
  exit 2
fi
out="$1" config="$2" seeds="$3"
shift 3
mkdir -p "$out"
port=5800
for seed in $seeds; do
  for variant in lag0 lag1-vtrace lag1-is; do
    dir="$out/$variant-s$seed"
    port=$((port + 2))
    run_finished "$dir" && continue
    rm -rf "$dir"
    case "$variant" in
      lag0) extra=(--set runtime.max_policy_lag=0) ;;
      lag1-vtrace) extra=(--set runtime.max_policy_lag=1 --set a2c.off_policy_correction=VTRACE) ;;
      lag1-is) extra=(--set runtime.max_policy_lag=1 --set a2c.off_policy_correction=TRUNCATED_IS) ;;
    esac
    bash deploy/launch.sh "$config" --actors 2 --run-dir "$dir" --url "tcp://127.0.0.1:$port" \
      --set "seed=$seed" "$@" "${extra[@]}" > "$dir.log" 2>&1 ||
      { echo "$variant seed $seed: the run failed, see $dir.log" >&2; exit 1; }
  done
done
/usr/bin/env python3 tools/lag_parity_summary.py "$out"
