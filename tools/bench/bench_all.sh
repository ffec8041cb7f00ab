#!/usr/bin/env bash
# The runtime's throughput in one command: the learner bound and one actor's
# sampling (irvic-bench-runtime), then end to end over TCP at 1/2/4/8 actor
# processes at max_policy_lag 0 (bench_e2e.sh), with one learner and with two
# data-parallel learners (2/4/8 actors, split between them), on one config;
# with --json one JSON object holding all, plus the CPU model (rates differ
# between CPUs). --workloads adds the real jobs (bench_workloads.sh, about 15
# minutes on 2 cores).
#   tools/bench/bench_all.sh [--json] [--workloads] [--steps N] [--actors "1 2 4 8"] [CONFIG]
# IRVIC_BIN picks another build's binaries (default build/bin).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bin="${IRVIC_BIN:-$root/build/bin}"
json=0 workloads=0 steps=600000 actors="1 2 4 8" config="$root/configs/goal_multiroom_n2s4.pbtxt"
while [ $# -gt 0 ]; do
  case "$1" in
    --json) json=1; shift ;;
    --workloads) workloads=1; shift ;;
    --steps) steps="$2"; shift 2 ;;
    --actors) actors="$2"; shift 2 ;;
    -*) echo "bench_all: unknown option $1 (see the header of $0)" >&2; exit 2 ;;
    *) config="$1"; shift ;;
  esac
done
# Two learners take the even actor counts, one half each.
actors2="$(for n in $actors; do if [ $((n % 2)) -eq 0 ]; then printf '%s ' "$n"; fi; done)"
cpu="$(lscpu | sed -n 's/^Model name: *//p' | head -n 1)"
if [ "$json" = 1 ]; then
  parts="$("$bin/irvic-bench-runtime" --config "$config" --json)"
  e2e="$(IRVIC_BIN="$bin" "$root/tools/bench/bench_e2e.sh" --json --steps "$steps" --actors "$actors" "$config")"
  e2e2="$(IRVIC_BIN="$bin" "$root/tools/bench/bench_e2e.sh" --json --steps "$steps" --actors "$actors2" --learners 2 \
    "$config")"
  real="null"
  [ "$workloads" = 1 ] && real="$(IRVIC_BIN="$bin" "$root/tools/bench/bench_workloads.sh" --json)"
  printf '{"cpu": "%s", "parts": %s, "end_to_end": %s, "end_to_end_2_learners": %s, "workloads": %s}\n' "$cpu" "$parts" \
    "$e2e" "$e2e2" "$real"
else
  echo "CPU: $cpu"
  "$bin/irvic-bench-runtime" --config "$config"
  IRVIC_BIN="$bin" "$root/tools/bench/bench_e2e.sh" --steps "$steps" --actors "$actors" "$config"
  IRVIC_BIN="$bin" "$root/tools/bench/bench_e2e.sh" --steps "$steps" --actors "$actors2" --learners 2 "$config"
  if [ "$workloads" = 1 ]; then IRVIC_BIN="$bin" "$root/tools/bench/bench_workloads.sh"; fi
fi
