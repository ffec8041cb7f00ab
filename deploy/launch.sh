#!/usr/bin/env bash
# Starts a learner and N actor processes on this machine, all in one run dir:
#   deploy/launch.sh CONFIG --actors N [--run-dir DIR] [--url URL] [--curve KEYDIR] [--slurm] [--set field=value]...
# The run dir holds the config, the learner's log and metrics, checkpoints and
# actors/actor-K.log. An actor that dies is restarted, unless the run cannot use
# it (exit 3: refused by the learner, or rollouts over the message limit) or it
# failed 5 times in a row at once (before joining the run, or a crash within
# 10 s of starting; a kill after joining never counts); with no actor left the
# learner is stopped and launch.sh exits 3. Ctrl-C stops everything (the
# learner checkpoints first). Exits with the learner's status; a failing
# learner's last log lines are printed. Starting on an existing run dir resumes it.
# --curve KEYDIR: CURVE authentication (for a --url other hosts can reach); keys
# are made on first use: KEYDIR/learner.{key,pub}, KEYDIR/local.{key,pub} for
# these actors, and KEYDIR/allowed/*.pub, the actor keys the learner lets in.
# --slurm: inside a SLURM allocation (deploy/slurm/irvic.sbatch): the learner on
# this, the first, node, bound to its address; the N actors with srun on the
# other nodes (round-robin; on this one when it is the only node); CURVE on,
# keys in RUN_DIR/keys unless --curve says otherwise. The run dir must be on a
# filesystem every node sees.
set -uo pipefail

usage() { sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${IRVIC_BIN:-$root/build/bin}"  # IRVIC_BIN: another build's binaries

config="" actors=1 run_dir="" url="" curve_dir="" slurm=0 sets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --actors) actors="$2"; shift 2 ;;
    --run-dir) run_dir="$2"; shift 2 ;;
    --url) url="$2"; shift 2 ;;
    --curve) curve_dir="$2"; shift 2 ;;
    --slurm) slurm=1; shift ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    -h|--help) usage ;;
    -*) echo "launch.sh: unknown option $1" >&2; usage ;;
    *) if [ -z "$config" ]; then config="$1"; shift; else echo "launch.sh: unexpected argument $1" >&2; usage; fi ;;
  esac
done
[ -n "$config" ] || usage
[ -f "$config" ] || { echo "launch.sh: no such config: $config" >&2; exit 2; }
[[ "$actors" =~ ^[0-9]+$ ]] || { echo "launch.sh: --actors needs a number, got '$actors'" >&2; exit 2; }
if [ ! -x "$bin/irvic-learner" ] || [ ! -x "$bin/irvic-actor" ] || [ ! -x "$bin/irvic-keygen" ]; then
  echo "launch.sh: building irvic first" >&2
  bash "$root/deploy/build.sh" >&2 || exit 1
fi
if [ -z "$run_dir" ]; then
  run_dir="$root/runs/$(basename "$config" .pbtxt)-$(date +%Y%m%d-%H%M%S)"
fi
source "$root/tools/rundir.sh"
endpoint_file="$(run_file "$run_dir" endpoint)" learner_log="$(run_file "$run_dir" learner_log)"
actor_logs="$(run_file "$run_dir" actor_logs)" metrics_csv="$(run_file "$run_dir" metrics_csv)"
mkdir -p "$actor_logs"

actor_nodes=()
if [ "$slurm" = 1 ]; then
  [ -n "${SLURM_JOB_ID:-}" ] || { echo "launch.sh: --slurm runs inside a SLURM allocation (sbatch deploy/slurm/irvic.sbatch CONFIG ...)" >&2; exit 2; }
  command -v srun > /dev/null || { echo "launch.sh: --slurm needs srun on the PATH" >&2; exit 2; }
  mapfile -t nodes < <(scontrol show hostnames "$SLURM_JOB_NODELIST")
  [ "${#nodes[@]}" -ge 1 ] || { echo "launch.sh: SLURM_JOB_NODELIST '$SLURM_JOB_NODELIST' names no node" >&2; exit 2; }
  actor_nodes=("${nodes[@]:1}")
  [ "${#actor_nodes[@]}" -ge 1 ] || actor_nodes=("${nodes[0]}")
  if [ -z "$url" ]; then
    # ZeroMQ binds to an address, not a host name: this node's, as the other
    # nodes resolve it.
    address="$(bash "$root/deploy/node_address.sh" "${nodes[0]}")" || exit 2
    url="tcp://$address:*"
  fi
  [ -n "$curve_dir" ] || curve_dir="$(run_file "$run_dir" keys)"
  echo "launch: SLURM job $SLURM_JOB_ID: learner on ${nodes[0]}, actors on ${actor_nodes[*]}"
fi
# Requests wait for all N actors, so that (with max_policy_lag 0) a run is
# reproducible from its seed; a later --set runtime.min_actors=... overrides.
sets=(--set "runtime.min_actors=$actors" "${sets[@]}")
[ -n "$url" ] && sets+=(--set "runtime.learner_url=$url")
rm -f "$endpoint_file"

learner_auth=() actor_auth=()
if [ -n "$curve_dir" ]; then
  mkdir -p "$curve_dir/allowed"
  [ -f "$curve_dir/learner.key" ] || "$bin/irvic-keygen" "$curve_dir/learner" >&2 || exit 1
  if [ ! -f "$curve_dir/local.key" ]; then
    "$bin/irvic-keygen" "$curve_dir/local" >&2 || exit 1
    cp "$curve_dir/local.pub" "$curve_dir/allowed/local.pub"
  fi
  learner_auth=(--curve-key "$curve_dir/learner.key" --curve-allow "$curve_dir/allowed")
  actor_auth=(--curve-key "$curve_dir/local.key" --learner-key "$curve_dir/learner.pub")
fi

echo "launch: run dir $run_dir"
"$bin/irvic-learner" --config "$config" --run-dir "$run_dir" "${sets[@]}" "${learner_auth[@]}" \
  > >(tee -a "$learner_log") 2> >(tee -a "$learner_log" >&2) &
learner=$!

stop_all() {
  for pid in "${actor_pids[@]:-}"; do [ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null; done
  sleep 1
  for pid in "${actor_pids[@]:-}"; do [ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null; done
}

interrupted=0
on_interrupt() {
  interrupted=1
  echo "launch: stopping (the learner writes a checkpoint first)" >&2
  kill -TERM "$learner" 2>/dev/null
}
trap on_interrupt INT TERM

# Wait until the learner has bound its endpoint (or failed). A data-parallel
# learner binds only once every rank has joined, which may take a while (it
# gives up by itself after runtime.data_parallel.timeout_s).
waited=0
while [ ! -s "$endpoint_file" ] && kill -0 "$learner" 2>/dev/null; do
  sleep 0.1
  waited=$((waited + 1))
  [ $((waited % 300)) -eq 0 ] && echo "launch: still waiting for the learner to bind ($((waited / 10)) s; a data-parallel learner waits for its other ranks)" >&2
done
if [ ! -s "$endpoint_file" ]; then
  wait "$learner"; rc=$?
  echo "launch: the learner failed to start (exit $rc); its log ends with:" >&2
  tail -n 5 "$learner_log" >&2
  exit $(( rc == 0 ? 1 : rc ))
fi
endpoint="$(head -n 1 "$endpoint_file")"
echo "launch: learner at $endpoint; watch it with: $bin/irvic-stats $endpoint ${actor_auth[*]}"
live_view_file="$(run_file "$run_dir" live_view)"
if [ -s "$live_view_file" ]; then
  live_view="$(head -n 1 "$live_view_file")"
  port="${live_view%/}" port="${port##*:}"
  echo "launch: live view at $live_view; from another machine: ssh -N -L $port:127.0.0.1:$port $(hostname), then open http://127.0.0.1:$port/"
fi

actor_pids=() actor_log_bytes=() actor_started_s=() quick_failures=() actors_given_up=0 no_actors_left=0
start_actor() {
  local on_node=()
  if [ "$slurm" = 1 ]; then
    on_node=(srun --nodes=1 --ntasks=1 --overlap --kill-on-bad-exit=0 --job-name="irvic-actor-$1"
             --nodelist="${actor_nodes[$(($1 % ${#actor_nodes[@]}))]}")
  fi
  actor_log_bytes[$1]=$(wc -c < "$actor_logs/actor-$1.log" 2>/dev/null || echo 0)
  "${on_node[@]}" "$bin/irvic-actor" --learner "$endpoint" --actor-id "$1" "${actor_auth[@]}" \
    >> "$actor_logs/actor-$1.log" 2>&1 &
  actor_pids[$1]=$!
  actor_started_s[$1]=$SECONDS
}
joined_since_start() {  # actor number: did this incarnation join the run (its log says so)?
  # Not a pipe: grep -q stops at the first match and tail's SIGPIPE would fail it under pipefail.
  grep -qF ": joined run " < <(tail -c +$((actor_log_bytes[$1] + 1)) "$actor_logs/actor-$1.log" 2>/dev/null)
}
give_up_actor() {  # actor number, why
  echo "launch: actor $1 $2; not restarting it. Its log ends with:" >&2
  tail -n 3 "$actor_logs/actor-$1.log" >&2
  actor_pids[$1]=""
  actors_given_up=$((actors_given_up + 1))
  if [ "$actors_given_up" -ge "$actors" ] && [ "$no_actors_left" = 0 ]; then
    no_actors_left=1
    echo "launch: no actor is left; stopping the learner" >&2
    kill -TERM "$learner" 2>/dev/null
  fi
}
for ((k = 0; k < actors; k++)); do start_actor "$k"; quick_failures[k]=0; done

while kill -0 "$learner" 2>/dev/null; do
  sleep 1
  [ "$interrupted" = 1 ] && continue
  for ((k = 0; k < actors; k++)); do
    pid="${actor_pids[$k]}"
    [ -n "$pid" ] || continue
    if ! kill -0 "$pid" 2>/dev/null; then
      wait "$pid" 2>/dev/null; arc=$?
      kill -0 "$learner" 2>/dev/null || break
      if [ "$arc" -eq 3 ]; then  # actor::kExitRefused: a restart would fail the same way
        give_up_actor "$k" "cannot be used by this run (exit 3)"
      elif [ "$arc" -ne 0 ]; then
        # A failure at once (never joined, or a crash soon after its start)
        # would happen again; one killed after it joined (kill -9, a node
        # lost, SIGTERM) is restarted however often.
        if ! joined_since_start "$k"; then
          quick_failures[k]=$((quick_failures[k] + 1))
        elif [ "$arc" -ne 137 ] && [ "$arc" -ne 143 ] && [ $((SECONDS - actor_started_s[k])) -lt 10 ]; then
          quick_failures[k]=$((quick_failures[k] + 1))
        else
          quick_failures[k]=0
        fi
        if [ "${quick_failures[k]}" -ge 5 ]; then
          give_up_actor "$k" "failed 5 times in a row at once (before joining the run or within 10 s of starting; last exit $arc)"
        else
          echo "launch: actor $k died (exit $arc); restarting it" >&2
          start_actor "$k"
        fi
      else
        actor_pids[k]=""
      fi
    fi
  done
done
wait "$learner"; rc=$?
stop_all
if [ "$rc" -ne 0 ] && [ "$interrupted" = 0 ]; then
  echo "launch: the learner failed (exit $rc); its log ends with:" >&2
  tail -n 5 "$learner_log" >&2
  exit "$rc"
fi
[ "$interrupted" = 1 ] && exit 130
if [ "$no_actors_left" = 1 ]; then
  echo "launch: stopped with no actor left (see the actors' logs above and in $actor_logs/)" >&2
  exit 3
fi
if [ -f "$metrics_csv" ]; then
  echo "launch: done; metrics in $metrics_csv"
else
  echo "launch: done; this learner writes no metrics (a data-parallel rank other than 0: see rank 0's run dir)"
fi
exit 0
