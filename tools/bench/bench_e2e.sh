#!/usr/bin/env bash
# End-to-end env steps/s of learner + actors on this machine, via deploy/launch.sh.
#   tools/bench/bench_e2e.sh [--json] [--steps N] [--actors "1 2 4"] [--url-scheme tcp|ipc] [--curve] [CONFIG]
# --curve: CURVE-encrypted and authenticated (launch.sh --curve, fresh keys).
# Steady-state rate: env steps between 20% of the budget and its end, over the
# learner's elapsed time in between (metrics.csv), so start-up is excluded.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
json=0 steps=600000 actors_list="1 2 4" scheme=tcp curve=0 config="$root/configs/goal_multiroom_n2s4.pbtxt"
while [ $# -gt 0 ]; do
  case "$1" in
    --json) json=1; shift ;;
    --steps) steps="$2"; shift 2 ;;
    --actors) actors_list="$2"; shift 2 ;;
    --url-scheme) scheme="$2"; shift 2 ;;
    --curve) curve=1; shift ;;
    *) config="$1"; shift ;;
  esac
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
results=() auth=()
[ "$curve" = 1 ] && auth=(--curve "$tmp/keys")
for n in $actors_list; do
  dir="$tmp/run-$n"
  if [ "$scheme" = ipc ]; then url="ipc://$tmp/learner-$n"; else url="tcp://127.0.0.1:$((5700 + 2 * n))"; fi
  bash "$root/deploy/launch.sh" "$config" --actors "$n" --run-dir "$dir" --url "$url" "${auth[@]}" \
    --set "runtime.total_env_steps=$steps" --set runtime.progress_interval_s=1000 > "$tmp/launch-$n.log" 2>&1 \
    || { echo "bench_e2e: run with $n actors failed:" >&2; tail "$tmp/launch-$n.log" >&2; exit 1; }
  rate=$(awk -F, -v from="$((steps / 5))" 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    { s = $col["env_steps"]; t = $col["elapsed_s"] }
    s >= from && !started { s0 = s; t0 = t; started = 1 }
    END { printf "%.0f", (s - s0) / (t - t0) }' "$dir/metrics.csv")
  results+=("$n:$rate")
done
if [ "$json" = 1 ]; then
  printf '{"config": "%s", "transport": "%s", "curve": %s, "env_steps": %s, "steps_per_s": {' "$(basename "$config")" \
    "$scheme" "$([ "$curve" = 1 ] && echo true || echo false)" "$steps"
  sep=""
  for r in "${results[@]}"; do printf '%s"%s": %s' "$sep" "${r%%:*}" "${r##*:}"; sep=", "; done
  printf '}}\n'
else
  for r in "${results[@]}"; do
    printf '%s actors: %s env steps/s (%s%s)\n' "${r%%:*}" "${r##*:}" "$scheme" "$([ "$curve" = 1 ] && echo ", curve")"
  done
fi
