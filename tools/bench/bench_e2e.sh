#!/usr/bin/env bash
# End-to-end env steps/s of learner + actors on this machine, via deploy/launch.sh.
#   tools/bench/bench_e2e.sh [--json] [--steps N] [--actors "1 2 4"] [--learners L] [--url-scheme tcp|ipc] [--curve] [CONFIG]
# --curve: CURVE-encrypted and authenticated (launch.sh --curve, fresh keys).
# --learners L: L data-parallel learners (one launch.sh each, Gloo over
# loopback), the actors split evenly between them, and the config's
# a2c.batch_envs split too, so that each update is the one a single learner
# makes; actor counts that L does not divide are skipped.
# Steady-state rate: env steps between 20% of the budget and its end, over the
# learner's elapsed time in between (metrics.csv), so start-up is excluded.
# Beside it the CPU (user + system, every process of the run) per million env
# steps, which host load moves less than the rate.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
source "$root/tools/rundir.sh"
json=0 steps=600000 actors_list="1 2 4" learners=1 scheme=tcp curve=0 config="$root/configs/goal_multiroom_n2s4.pbtxt"
while [ $# -gt 0 ]; do
  case "$1" in
    --json) json=1; shift ;;
    --steps) steps="$2"; shift 2 ;;
    --actors) actors_list="$2"; shift 2 ;;
    --learners) learners="$2"; shift 2 ;;
    --url-scheme) scheme="$2"; shift 2 ;;
    --curve) curve=1; shift ;;
    *) config="$1"; shift ;;
  esac
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
results=() auth=()
[ "$curve" = 1 ] && auth=(--curve "$tmp/keys")
batch_envs="$(sed -n 's/^ *batch_envs: *\([0-9]*\).*/\1/p' "$config" | head -n 1)"
batch_envs="${batch_envs:-64}"
if [ "$learners" -gt 1 ] && [ $((batch_envs % learners)) -ne 0 ]; then
  echo "bench_e2e: $learners learners do not split a2c.batch_envs $batch_envs evenly" >&2
  exit 2
fi
for n in $actors_list; do
  if [ $((n % learners)) -ne 0 ]; then
    echo "bench_e2e: skipping $n actors: $learners learners do not split them evenly" >&2
    continue
  fi
  dir="$tmp/run-$n"
  pids=()
  for ((r = 0; r < learners; r++)); do
    rank_dir="$dir" data_parallel=()
    if [ "$learners" -gt 1 ]; then
      rank_dir="$(run_rank "$dir" "$r")"
      data_parallel=(--set "runtime.data_parallel.world_size=$learners" --set "runtime.data_parallel.rank=$r"
        --set "runtime.data_parallel.store_address=127.0.0.1:$((29600 + n))"
        --set "a2c.batch_envs=$((batch_envs / learners))")
    fi
    if [ "$scheme" = ipc ]; then url="ipc://$tmp/learner-$n-$r"; else url="tcp://127.0.0.1:$((5700 + 40 * r + 2 * n))"; fi
    # `times` after launch.sh: the CPU of every process of the run (launch.sh's
    # bash reaps its learner and actors, so theirs is in its children's).
    (
      rc=0
      bash "$root/deploy/launch.sh" "$config" --actors "$((n / learners))" --run-dir "$rank_dir" --url "$url" "${auth[@]}" \
        --set "runtime.total_env_steps=$steps" --set runtime.progress_interval_s=1000 "${data_parallel[@]}" \
        > "$tmp/launch-$n-$r.log" 2>&1 || rc=$?
      times > "$tmp/times-$n-$r"
      exit "$rc"
    ) &
    pids+=($!)
  done
  for r in "${!pids[@]}"; do
    wait "${pids[$r]}" || { echo "bench_e2e: run with $n actors failed (learner $r):" >&2; tail "$tmp/launch-$n-$r.log" >&2; exit 1; }
  done
  [ "$learners" -gt 1 ] && dir="$(run_rank "$dir" 0)"  # the one writer of metrics.csv
  rate=$(awk -F, -v from="$((steps / 5))" 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    { s = $col["env_steps"]; t = $col["elapsed_s"] }
    s >= from && !started { s0 = s; t0 = t; started = 1 }
    END { printf "%.0f", (s - s0) / (t - t0) }' "$(run_file "$dir" metrics_csv)")
  # User + system CPU seconds per million env steps, start-up included: steadier
  # than the rate on a shared host, and what more actors must not raise.
  cpu=$(cat "$tmp"/times-"$n"-* | awk -v steps="$steps" '
    function s(t) { split(t, p, "m"); return p[1] * 60 + substr(p[2], 1, length(p[2]) - 1) }
    NR % 2 == 0 { total += s($1) + s($2) }
    END { printf "%.1f", total / steps * 1e6 }')
  results+=("$n:$rate:$cpu")
done
if [ "$json" = 1 ]; then
  printf '{"config": "%s", "transport": "%s", "curve": %s, "learners": %s, "env_steps": %s, "steps_per_s": {' \
    "$(basename "$config")" "$scheme" "$([ "$curve" = 1 ] && echo true || echo false)" "$learners" "$steps"
  sep=""
  for r in "${results[@]}"; do IFS=: read -r n rate cpu <<< "$r"; printf '%s"%s": %s' "$sep" "$n" "$rate"; sep=", "; done
  printf '}, "cpu_s_per_million_steps": {'
  sep=""
  for r in "${results[@]}"; do IFS=: read -r n rate cpu <<< "$r"; printf '%s"%s": %s' "$sep" "$n" "$cpu"; sep=", "; done
  printf '}}\n'
else
  for r in "${results[@]}"; do
    IFS=: read -r n rate cpu <<< "$r"
    printf '%s actors: %s env steps/s, %s CPU s per million env steps (%s learner(s), %s%s)\n' "$n" "$rate" "$cpu" \
      "$learners" "$scheme" "$([ "$curve" = 1 ] && echo ", curve")"
  done
fi
