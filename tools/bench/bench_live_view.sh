#!/usr/bin/env bash
# What the live view costs: end-to-end env steps/s of the learner with its 2
# embedded actors (the quick start's process shape, lag 0) with the live view
# off, against on with a client that polls it every second as the page does
# (runs, new metrics rows, live numbers, /metrics) while 20 connections sit
# idle (half sent a request and never read the answer; each is opened again
# when the server drops it). Alternating, ROUNDS runs each; median and spread
# per condition and the cost in %. Steady state: env steps between 20% of the
# budget and its end, over the learner's elapsed time in between (metrics.csv).
#   tools/bench/bench_live_view.sh [--rounds 5] [--steps 3000000] [--json] [CONFIG]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
source "$root/tools/rundir.sh"
bin="${IRVIC_BIN:-$root/build/bin}"
rounds=5 steps=3000000 json=0 config="$root/configs/irvic_fourrooms.pbtxt"
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --json) json=1; shift ;;
    -*) echo "bench_live_view: unknown option $1 (see the header of $0)" >&2; exit 2 ;;
    *) config="$1"; shift ;;
  esac
done
tmp="$(mktemp -d)"
client=""
trap '[ -n "$client" ] && kill "$client" 2> /dev/null; rm -rf "$tmp"' EXIT
rate() {  # env steps/s between 20% of the run's env steps and its end
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    { s[NR] = $col["env_steps"]; t[NR] = $col["elapsed_s"]; n = NR }
    END { from = s[n] / 5; for (i = 2; i <= n; i++) if (s[i] >= from) { k = i; break }
          printf "%.1f", (s[n] - s[k]) / (t[n] - t[k]) }' "$(run_file "$1" metrics_csv)"
}
on=() off=() polls=()
for ((r = 0; r < rounds; r++)); do
  for cond in off on; do
    dir="$tmp/$cond-$r"
    "$bin/irvic-learner" --config "$config" --run-dir "$dir" --embedded-actors 2 --quiet \
      --set runtime.min_actors=2 --set "runtime.learner_url=inproc://bench-live" \
      --set "runtime.total_env_steps=$steps" --set "runtime.live_view.enabled=$([ "$cond" = on ] && echo true || echo false)" \
      > "$dir.log" 2>&1 &
    learner=$!
    if [ "$cond" = on ]; then
      for _ in $(seq 300); do [ -s "$(run_file "$dir" live_view)" ] && break; sleep 0.1; done
      /usr/bin/python3 - "$(cat "$(run_file "$dir" live_view)")" > "$dir.client" 2>&1 <<'PY' &
import json, socket, sys, time, urllib.request
url = sys.argv[1]
host, port = url[len("http://"):].rstrip("/").rsplit(":", 1)
idle = [None] * 20
def reopen(i):
    s = socket.create_connection((host, int(port)))
    if i % 2 == 0:
        s.sendall(b"GET /chart.js HTTP/1.1\r\nHost: x\r\n\r\n")
    s.setblocking(False)
    return s
def closed(s):
    try:
        return s.recv(1, socket.MSG_PEEK) == b""
    except BlockingIOError:
        return False
    except OSError:
        return True
since, polls = 0, 0
while True:
    for i, s in enumerate(idle):
        if s is None or (i % 2 == 1 and closed(s)):
            if s is not None: s.close()
            idle[i] = reopen(i)
    try:
        urllib.request.urlopen(url + "api/runs", timeout=5).read()
        j = json.loads(urllib.request.urlopen(url + f"api/runs/0/metrics?since={since}", timeout=5).read())
        since = j["last_version"]
        urllib.request.urlopen(url + "api/runs/0/live", timeout=5).read()
        urllib.request.urlopen(url + "metrics", timeout=5).read()
        polls += 1
        print(polls, flush=True)
    except Exception as e:  # the run ended
        print("stopped:", e, flush=True)
    time.sleep(1)
PY
      client=$!
    fi
    wait "$learner" || { echo "bench_live_view: the $cond run failed:" >&2; tail "$dir.log" >&2; exit 1; }
    if [ -n "$client" ]; then
      kill "$client" 2> /dev/null || true
      wait "$client" 2> /dev/null || true
      client=""
      polls+=("$(grep -c '^[0-9]' "$dir.client" || true)")
    fi
    x=$(rate "$dir")
    if [ "$cond" = on ]; then on+=("$x"); else off+=("$x"); fi
    rm -rf "$dir"
  done
done
cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -n 1)
/usr/bin/python3 - "$json" "$cpu" "$(basename "$config" .pbtxt)" "$steps" "${on[*]}" "${off[*]}" "${polls[*]}" <<'PY'
import json, statistics, sys
as_json, cpu, name, steps = sys.argv[1] == "1", sys.argv[2], sys.argv[3], int(sys.argv[4])
on, off = [float(x) for x in sys.argv[5].split()], [float(x) for x in sys.argv[6].split()]
polls = [int(x) for x in sys.argv[7].split()]
m_on, m_off = statistics.median(on), statistics.median(off)
d = {"cpu": cpu, "config": name, "env_steps": steps, "steps_per_s_polled_with_20_idle": on, "steps_per_s_off": off,
     "client_polls_per_run": polls, "median_polled": m_on, "median_off": m_off,
     "cost_percent": round(100 * (1 - m_on / m_off), 2)}
if as_json:
    print(json.dumps(d))
else:
    print(f"CPU: {cpu}\n{name}, {steps} env steps, {len(on)} runs each: {m_on:.0f} env steps/s with the live view "
          f"polled every second and 20 idle connections (range {min(on):.0f}-{max(on):.0f}), {m_off:.0f} with it off "
          f"({min(off):.0f}-{max(off):.0f}): cost {d['cost_percent']}%")
PY
