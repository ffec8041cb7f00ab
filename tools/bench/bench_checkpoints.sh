#!/usr/bin/env bash
# What the periodic checkpoints cost: updates/s of the learner with its 2
# embedded actors (the quick start's process shape, lag 0) with checkpoints
# every 5 s (the default) against none until the end, alternating, ROUNDS
# runs each, on each config; median and spread per condition, the cost in %.
#   tools/bench/bench_checkpoints.sh [--rounds 5] [--steps N] [--json] [CONFIG ...]
# Default configs: the N2S4 goal job and the N6S25 transfer job's model (no
# bonus, no evaluation). Steady state: updates between 20% of the budget and
# its end, over the learner's elapsed time in between (metrics.csv).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
source "$root/tools/rundir.sh"
bin="${IRVIC_BIN:-$root/build/bin}"
rounds=5 steps="" json=0 configs=()
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --json) json=1; shift ;;
    *) configs+=("$1"); shift ;;
  esac
done
[ ${#configs[@]} -gt 0 ] || configs=("$root/configs/goal_multiroom_n2s4.pbtxt" "$root/configs/transfer/multiroom_n6s25.pbtxt")
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
rate() {  # updates/s between 20% of the run's env steps and its end
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    { v[NR] = $col["version"]; s[NR] = $col["env_steps"]; t[NR] = $col["elapsed_s"]; n = NR }
    END { from = s[n] / 5; for (i = 2; i <= n; i++) if (s[i] >= from) { k = i; break }
          printf "%.3f", (v[n] - v[k]) / (t[n] - t[k]) }' "$(run_file "$1" metrics_csv)"
}
out=()
for config in "${configs[@]}"; do
  name="$(basename "$config" .pbtxt)"
  budget="$steps"
  [ -n "$budget" ] || case "$name" in multiroom_n6s25) budget=1600000 ;; *) budget=3000000 ;; esac
  on=() off=()
  for ((r = 0; r < rounds; r++)); do
    for cond in on off; do
      interval=5
      [ "$cond" = off ] && interval=1e9
      dir="$tmp/$name-$cond-$r"
      "$bin/irvic-learner" --config "$config" --run-dir "$dir" --embedded-actors 2 --quiet \
        --set runtime.min_actors=2 --set "runtime.learner_url=inproc://bench-ckpt" \
        --set "runtime.total_env_steps=$budget" --set "runtime.checkpoint_interval_s=$interval" \
        --set evaluation.interval_env_steps=0 > "$dir.log" 2>&1 ||
        { echo "bench_checkpoints: $name ($cond) failed:" >&2; tail "$dir.log" >&2; exit 1; }
      x=$(rate "$dir")
      if [ "$cond" = on ]; then on+=("$x"); else off+=("$x"); fi
      rm -rf "$dir"
    done
  done
  out+=("$(/usr/bin/python3 - "$name" "$budget" "${on[*]}" "${off[*]}" <<'PY'
import json, statistics, sys
name, budget, on, off = sys.argv[1], int(sys.argv[2]), [float(x) for x in sys.argv[3].split()], [float(x) for x in sys.argv[4].split()]
m_on, m_off = statistics.median(on), statistics.median(off)
print(json.dumps({"config": name, "env_steps": budget, "updates_per_s_every_5s": on, "updates_per_s_off": off,
                  "median_every_5s": m_on, "median_off": m_off, "cost_percent": round(100 * (1 - m_on / m_off), 2)}))
PY
)")
done
cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -n 1)
if [ "$json" = 1 ]; then
  printf '{"cpu": "%s", "date": "%s", "runs": [%s]}\n' "$cpu" "$(date -u +%F)" "$(IFS=,; echo "${out[*]}")"
else
  echo "CPU: $cpu"
  for o in "${out[@]}"; do
    /usr/bin/python3 -c 'import json, sys
d = json.loads(sys.argv[1])
print("%s: %.2f updates/s with checkpoints every 5 s, %.2f without: cost %s%%" %
      (d["config"], d["median_every_5s"], d["median_off"], d["cost_percent"]))' "$o"
  done
fi
