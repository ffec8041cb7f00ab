#!/usr/bin/env bash
# Multi-host for real: the learner in one network namespace and two actors
# in another, joined by a veth pair, CURVE on, all traffic over the veth
# addresses. Mid-run the actors' link goes down for 10 s; where the kernel
# has netem, a phase of 200 ms delay and 5% loss follows (without netem, 5%
# loss alone, from iptables' statistic match). The run must
# finish with every update applied once (versions 1..N, one metrics row
# each, 320 env steps apart), and an actor whose key is not on the allow
# list must be refused. The namespaces are held by two `unshare --net`
# processes and entered with `nsenter --net` (no mounts, so it also runs in a
# chroot). Needs root and network namespaces: exits 77 (skipped) without.
#   netns_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
bin="${1:?usage: netns_test.sh BIN_DIR SOURCE_DIR}"
src="${2:?usage: netns_test.sh BIN_DIR SOURCE_DIR}"
skip() { echo "SKIPPED: $*"; exit 77; }
fail() { echo "FAILED: $*"; [ -f "$dir/run/learner.log" ] && tail -n 20 "$dir/run/learner.log"; exit 1; }

[ "$(id -u)" = 0 ] || skip "needs root (network namespaces)"
for b in ip unshare nsenter; do command -v "$b" > /dev/null || skip "needs $b (iproute2, util-linux)"; done
tag="irv$$"
dir="$(mktemp -d)"
pids=() holders=()
cleanup() {
  for p in "${pids[@]}" "${holders[@]}"; do  # the namespaces go with their holders
    kill -KILL "$p" 2> /dev/null
    wait "$p" 2> /dev/null
  done
  rm -rf "$dir"
}
trap cleanup EXIT
for side in learner actors; do
  unshare --net sleep 100000 &
  holders+=("$!")
done
sleep 0.2
in_ns() { local ns="$1"; shift; nsenter --net="/proc/$ns/ns/net" "$@"; }
L="${holders[0]}" A="${holders[1]}"
in_ns "$L" ip link set lo up 2> /dev/null || skip "cannot create or enter network namespaces here"
in_ns "$A" ip link set lo up || fail "cannot enter the second namespace"
# The subnet from the pid, so that tests running at once do not collide.
net="10.$((100 + $$ % 100)).$(($$ / 100 % 250))"
ip link add "$tag-vl" type veth peer name "$tag-va" || skip "cannot create veth pairs here"
ip link set "$tag-vl" netns "$L" && ip link set "$tag-va" netns "$A" || fail "cannot move the veth ends"
in_ns "$L" ip addr add "$net.1/24" dev "$tag-vl" && in_ns "$A" ip addr add "$net.2/24" dev "$tag-va" || fail "addresses"
in_ns "$L" ip link set "$tag-vl" up && in_ns "$A" ip link set "$tag-va" up || fail "links up"

mkdir -p "$dir/keys/allowed" "$dir/run"
for k in learner actor stranger; do "$bin/irvic-keygen" "$dir/keys/$k" > /dev/null || fail "irvic-keygen $k"; done
cp "$dir/keys/actor.pub" "$dir/keys/allowed/"

total_env_steps=400000
( cd "$src" && exec nsenter --net="/proc/$L/ns/net" "$bin/irvic-learner" --config configs/goal_multiroom_n2s4.pbtxt \
    --run-dir "$dir/run" --set "runtime.learner_url=tcp://$net.1:*" --set runtime.min_actors=2 \
    --set "runtime.total_env_steps=$total_env_steps" --curve-key "$dir/keys/learner.key" \
    --curve-allow "$dir/keys/allowed" --quiet > "$dir/run/learner.log" 2>&1 ) &
learner=$!
pids+=("$learner")
for _ in $(seq 1 300); do [ -s "$dir/run/endpoint" ] && break; sleep 0.1; done
endpoint="$(head -n 1 "$dir/run/endpoint" 2> /dev/null)"
case "$endpoint" in tcp://"$net".1:*) ;; *) fail "the learner did not bind on the veth address (endpoint '$endpoint')" ;; esac
echo "learner at $endpoint (namespace of pid $L), actors in the namespace of pid $A"

for id in 0 1; do
  in_ns "$A" "$bin/irvic-actor" --learner "$endpoint" --actor-id "$id" --curve-key "$dir/keys/actor.key" \
    --learner-key "$dir/keys/learner.pub" > "$dir/actor-$id.log" 2>&1 &
  pids+=("$!")
done
in_ns "$A" timeout 30 "$bin/irvic-actor" --learner "$endpoint" --curve-key "$dir/keys/stranger.key" \
  --learner-key "$dir/keys/learner.pub" --give-up-after 5 > "$dir/stranger.log" 2>&1
stranger_rc=$?
[ "$stranger_rc" -ne 0 ] || fail "an actor whose key is not allowed joined (exit 0)"

rows() { [ -f "$dir/run/metrics.csv" ] && echo $(($(wc -l < "$dir/run/metrics.csv") - 1)) || echo 0; }
wait_rows() {  # until metrics.csv has $1 rows, at most $2 s
  for _ in $(seq 1 $(($2 * 10))); do [ "$(rows)" -ge "$1" ] && return 0; sleep 0.1; done
  fail "metrics.csv stuck at $(rows) rows (wanted $1)"
}
wait_rows 100 120
before_outage=$(rows)
in_ns "$A" ip link set "$tag-va" down
sleep 10
in_ns "$A" ip link set "$tag-va" up
echo "link down 10 s at $before_outage updates"
wait_rows $((before_outage + 20)) 120
netem="not available in this kernel, nor iptables"
if in_ns "$A" tc qdisc add dev "$tag-va" root netem delay 200ms loss 5% 2> /dev/null; then
  start=$(rows)
  wait_rows $((start + 10)) 120
  in_ns "$A" tc qdisc del dev "$tag-va" root
  netem="10 updates under it"
elif in_ns "$A" iptables -A INPUT -i "$tag-va" -m statistic --mode random --probability 0.05 -j DROP 2> /dev/null &&
     in_ns "$A" iptables -A OUTPUT -o "$tag-va" -m statistic --mode random --probability 0.05 -j DROP; then
  # No netem: the 5% loss at least, both ways, from netfilter's statistic
  # match (the rules live in the actors' namespace and go with it).
  start=$(rows)
  wait_rows $((start + 100)) 120
  dropped=$(in_ns "$A" iptables -L -v -n -x | awk '$3 == "DROP" { n += $1 } END { print n + 0 }')
  in_ns "$A" iptables -F INPUT && in_ns "$A" iptables -F OUTPUT
  [ "$dropped" -gt 0 ] || fail "the 5% loss rules dropped no packet"
  netem="no netem in this kernel; 5% loss both ways instead (iptables), 100 updates under it, $dropped packets dropped, no delay"
fi
echo "netem delay 200 ms + 5% loss: $netem"

for _ in $(seq 1 3000); do kill -0 "$learner" 2> /dev/null || break; sleep 0.1; done
kill -0 "$learner" 2> /dev/null && fail "the run did not finish within 300 s of the faults"
wait "$learner"
rc=$?
[ "$rc" -eq 0 ] || fail "the learner exited $rc"
[ -f "$dir/run/done.json" ] || fail "no done.json"
# Every update applied once: versions 1..N in order, env steps 320 apart.
/usr/bin/env python3 - "$dir/run/metrics.csv" "$total_env_steps" "$before_outage" << 'EOF' || fail "metrics.csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
versions = [int(r["version"]) for r in rows]
steps = [int(r["env_steps"]) for r in rows]
assert versions == list(range(1, len(rows) + 1)), "versions are not 1..N, each once"
assert all(b - a == 320 for a, b in zip(steps, steps[1:])), "env steps are not 320 apart"
assert steps[-1] >= int(sys.argv[2]), f"stopped at {steps[-1]} env steps"
assert len(rows) > int(sys.argv[3]) + 20, "the faults came after the run's end"
print(f"{len(rows)} updates, each applied once, {steps[-1]} env steps")
EOF
grep -q "unauthorized_key\|refused" "$dir/run/learner.log" "$dir/stranger.log" ||
  fail "the stranger's refusal is not reported ($(tail -n 2 "$dir/stranger.log"))"
echo "stranger: $(tail -n 1 "$dir/stranger.log")"
echo "learner log: $(grep -c 'joined from' "$dir/run/learner.log") actor joins, $(grep -ci 'reclaim\|timed out\|silent' "$dir/run/learner.log") reclaim / timeout lines"
echo "PASSED: stranger refused (exit $stranger_rc), run finished across the outage"
