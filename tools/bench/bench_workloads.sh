#!/usr/bin/env bash
# The jobs behind the paper's results, each for a fixed number of env steps as
# its study runs it, one at a time: the N6S25 transfer job for every bonus
# (deploy/launch.sh, a learner and 2 actor processes over TCP, with its
# validations), the N3S4 job, the N2S10 pretraining run of the IR-VIC
# encoder and the quick start's run (learner + 2 embedded actors). Reports
# per workload env steps/s end to end, the learner's median update and wait
# per update (metrics.csv), and its parts from irvic-bench-runtime (one core:
# the actors' time per env step in env step, policy forward, bonus, recording,
# encoding and messaging, and the bonus cache's hit rate). With --json one object with
# the CPU model.
#   tools/bench/bench_workloads.sh [--json] [--scale X] [--only "NAME ..."] [--set KEY=VALUE ...]
# --scale multiplies every workload's env steps (default 1); --set overrides a
# config field in every workload (e.g. evaluation.interval_env_steps=0). The transfer jobs'
# configs are those archived in results/jobs/transfer/ (seed 1), their frozen
# models those of results/encoders/. IRVIC_BIN picks another build's binaries.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
source "$root/tools/rundir.sh"
bin="${IRVIC_BIN:-$root/build/bin}"
json=0 scale=1 only="" extra_sets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --json) json=1; shift ;;
    --scale) scale="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --set) extra_sets+=(--set "$2"); shift 2 ;;
    *) echo "bench_workloads: unknown argument $1 (see the header of $0)" >&2; exit 2 ;;
  esac
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cpu="$(lscpu | sed -n 's/^Model name: *//p' | head -n 1)"

# name | kind (transfer: launch.sh; options: embedded actors) | config, or an archived run whose config | env steps | --set overrides
workloads=(
  "n6s25-irvic|transfer|results/jobs/transfer/n6s25/irvic/seed-1|2000000|"
  "n6s25-diayn|transfer|results/jobs/transfer/n6s25/diayn/seed-1|2000000|"
  "n6s25-random|transfer|results/jobs/transfer/n6s25/random/seed-1|2000000|"
  "n6s25-infobot|transfer|results/jobs/transfer/n6s25/infobot/seed-1|2000000|"
  "n6s25-count|transfer|results/jobs/transfer/n6s25/count/seed-1|2000000|"
  "n6s25-heuristic|transfer|results/jobs/transfer/n6s25/heuristic/seed-1|2000000|"
  "n6s25-none|transfer|results/jobs/transfer/n6s25/none/seed-1|2000000|"
  "n3s4-irvic|transfer|results/jobs/transfer/n3s4/irvic/seed-1|500000|"
  "n2s10-irvic-pretraining|options|configs/irvic_multiroom_n2s10.pbtxt|4000000|method.options.hidden=128 method.options.z_dim=128 networks.gru_init=ORTHOGONAL"
  "quickstart|options|configs/irvic_fourrooms.pbtxt|4000000|"
)

medians() {  # env steps/s, median update_ms and wait_ms over the run's rows (metrics.csv)
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    { u[NR - 1] = $col["update_ms"]; w[NR - 1] = $col["wait_ms"]; s = $col["env_steps"]; t = $col["elapsed_s"]; n = NR - 1 }
    function median(a, n,   i, j, x) { for (i = 2; i <= n; i++) { x = a[i]; for (j = i - 1; j >= 1 && a[j] > x; j--) a[j + 1] = a[j]; a[j + 1] = x }
      return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2 }
    END { printf "%.0f %.2f %.2f", s / t, median(u, n), median(w, n) }' "$(run_file "$1" metrics_csv)"
}

rows=()
for w in "${workloads[@]}"; do
  IFS='|' read -r name kind config steps sets <<< "$w"
  if [ -n "$only" ] && ! [[ " $only " == *" $name "* ]]; then continue; fi
  steps=$(awk -v s="$steps" -v k="$scale" 'BEGIN { printf "%d", s * k }')
  cfg="$tmp/$name.pbtxt"
  [ -d "$root/$config" ] && config="$(run_file "$config" config)"
  # Archived transfer configs name their frozen model's run where it trained; results/encoders/ keeps it.
  sed -E 's#pretrained_run: "[^"]*/(runs/options|results/encoders)/([^"/]+)"#pretrained_run: "'"$root"'/results/encoders/\2"#' \
    "$root/$config" > "$cfg"
  set_args=(--set "runtime.total_env_steps=$steps")
  for s in $sets; do set_args+=(--set "$s"); done
  set_args+=("${extra_sets[@]}")
  dir="$tmp/$name"
  start=$(date +%s.%N)
  if [ "$kind" = transfer ]; then
    "$root/deploy/launch.sh" "$cfg" --actors 2 --run-dir "$dir" --url "ipc://$tmp/$name.sock" "${set_args[@]}" \
      > "$dir.log" 2>&1 || { echo "bench_workloads: $name failed:" >&2; tail "$dir.log" >&2; exit 1; }
  else
    "$bin/irvic-learner" --config "$cfg" --run-dir "$dir" --embedded-actors 2 --quiet --set runtime.min_actors=2 \
      --set "runtime.learner_url=inproc://bench-$name" "${set_args[@]}" > "$dir.log" 2>&1 ||
      { echo "bench_workloads: $name failed:" >&2; tail "$dir.log" >&2; exit 1; }
  fi
  wall_s=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  read -r rate update_ms wait_ms <<< "$(medians "$dir")"
  # The JSON is the last line (a model may log before it).
  parts="$("$bin/irvic-bench-runtime" --config "$cfg" "${set_args[@]}" --seconds 3 --json | tail -n 1)"
  rows+=("{\"workload\": \"$name\", \"env_steps\": $steps, \"wall_s\": $wall_s, \"env_steps_per_s\": $rate, \"update_ms_median\": $update_ms, \"wait_ms_median\": $wait_ms, \"parts\": $parts}")
  if [ "$json" = 0 ]; then
    printf '%-24s %9d steps %7.1f s wall %7d env steps/s  update %6.2f ms  wait %6.2f ms\n' \
      "$name" "$steps" "$wall_s" "$rate" "$update_ms" "$wait_ms"
    printf '%-24s %s\n' "" "$(/usr/bin/python3 - "$parts" <<'PY'
import json, sys
p = json.loads(sys.argv[1])
a, h = p.get("actor_us_per_step"), p.get("bonus_cache_hit_rate")
line = "actor alone %.0f env steps/s" % p["actor_sampling_steps_per_s"]
if a:  # builds before the split report only the rate
    line += ", per env step: env %.2f us, policy %.2f us, bonus %.2f us, encoding %.2f us, messaging %s us" % (
        a["env_step"], a["policy_forward"], a["bonus"], a["encoding"],
        "%.2f" % a["messaging"] if "messaging" in a else "n/a")
print(line + ("" if h is None else ", bonus cache hits %.4f" % h))
PY
)"
  fi
  rm -rf "$dir"
done
if [ "$json" = 1 ]; then
  printf '{"cpu": "%s", "workloads": [%s]}\n' "$cpu" "$(IFS=,; echo "${rows[*]}")"
fi
