#!/usr/bin/env bash
# The live view with real clients: a short learner run (the 7x7-room IR-VIC
# config, 2 embedded actors) is scraped by Debian's Prometheus, whose query
# API must show a rising env-steps counter; headless Chromium opens the page
# and must find a chart of >= 10 points and one row per actor (its screenshot
# is kept in ARTIFACT_DIR); 20 connections that never read must not slow the
# updates; irvic-dashboard must serve the same run from its folder.
#   live_view_test.sh BIN_DIR SOURCE_DIR ARTIFACT_DIR
set -euo pipefail
bin="$1" src="$2" artifacts="$3"
for tool in prometheus chromium; do
  command -v "$tool" > /dev/null || { echo "live_view_test: $tool is not installed: run deploy/setup.sh" >&2; exit 1; }
done
mkdir -p "$artifacts"
artifacts=$(cd "$artifacts" && pwd) bin=$(cd "$bin" && pwd)
cd "$src"  # the config names its map relative to the checkout
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "live_view_test: $*" >&2
  tail -n 20 "$tmp/learner.log" >&2 || true
  exit 1
}
free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
# GET a URL; prints the body, fails on a status >= 400.
get() { curl -sS --max-time 10 --fail "$1"; }

"$bin/irvic-learner" --config "$src/configs/irvic_room_quickstart.pbtxt" --run-dir "$tmp/runs/room" \
  --embedded-actors 2 --set runtime.min_actors=2 --set runtime.learner_url=inproc://live-view-test \
  --set runtime.total_env_steps=1000000000 --quiet > "$tmp/learner.log" 2>&1 &
learner=$!
pids+=("$learner")
for _ in $(seq 300); do [ -s "$tmp/runs/room/live_view" ] || ! kill -0 "$learner" 2> /dev/null && break; sleep 0.1; done
[ -s "$tmp/runs/room/live_view" ] || fail "the learner wrote no live_view file in its run dir"
url=$(cat "$tmp/runs/room/live_view")
echo "live_view_test: the learner's live view at $url"
grep -q "live view of run irvic-room-quickstart: $url" "$tmp/learner.log" || fail "the learner did not print its address"
for _ in $(seq 100); do get "${url}metrics" > /dev/null 2>&1 && break; sleep 0.2; done

# Prometheus scrapes it every second; its query API must show the counter rising.
prom_port=$(free_port)
target=${url#http://}
target=${target%/}
cat > "$tmp/prometheus.yml" <<YAML
global:
  scrape_interval: 1s
scrape_configs:
  - job_name: irvic
    static_configs:
      - targets: ["$target"]
YAML
prometheus --config.file="$tmp/prometheus.yml" --storage.tsdb.path="$tmp/prometheus" \
  --web.listen-address="127.0.0.1:$prom_port" > "$tmp/prometheus.log" 2>&1 &
pids+=("$!")
query() {
  curl -sS --max-time 5 "http://127.0.0.1:$prom_port/api/v1/query" --data-urlencode "query=$1" 2> /dev/null |
    /usr/bin/python3 -c 'import json,sys; r=json.load(sys.stdin)["data"]["result"]; print(r[0]["value"][1] if r else "")' 2> /dev/null || true
}
first=""
for _ in $(seq 60); do first=$(query irvic_env_steps_total); [ -n "$first" ] && break; sleep 1; done
[ -n "$first" ] || { tail -n 5 "$tmp/prometheus.log" >&2; fail "Prometheus never had irvic_env_steps_total"; }
later="$first"
for _ in $(seq 30); do
  sleep 1
  later=$(query irvic_env_steps_total)
  /usr/bin/python3 -c "import sys; sys.exit(0 if float('$later') > float('$first') else 1)" && break
done
/usr/bin/python3 -c "import sys; sys.exit(0 if float('$later') > float('$first') else 1)" ||
  fail "Prometheus' irvic_env_steps_total did not rise ($first, then $later)"
up=$(query 'up{job="irvic"}')
[ "$up" = "1" ] || fail "Prometheus says the target is not up ($up)"
echo "live_view_test: Prometheus scraped env steps $first, then $later"

# Chromium opens the page: a chart with >= 10 points, one row per actor.
browse() {  # URL OUTFILE [screenshot]
  local flags=(--headless --no-sandbox --disable-gpu --disable-dev-shm-usage --hide-scrollbars
    --user-data-dir="$tmp/chromium" --window-size=1400,1800 --virtual-time-budget=12000)
  if [ "${3:-}" = screenshot ]; then
    chromium "${flags[@]}" --screenshot="$2" "$1" > "$tmp/chromium.log" 2>&1
  else
    chromium "${flags[@]}" --dump-dom "$1" > "$2" 2> "$tmp/chromium.log"
  fi
}
check_dom() {  # DOM_FILE ACTORS
  /usr/bin/python3 - "$1" "$2" <<'PY'
import re, sys
dom = open(sys.argv[1]).read()
actors = int(sys.argv[2])
points = {m.group(1): int(m.group(2)) for m in re.finditer(r'class="chart" data-metric="([a-z_A-Z]+)" data-points="(\d+)"', dom)}
rows = len(re.findall(r'<tr class="actor-row">', dom))
polls = re.search(r'data-polls="(\d+)"', dom)
print(f"live_view_test: the page has charts {points}, {rows} actor rows, {polls.group(1) if polls else 0} polls")
ok = "episode_return" in points and max(points.values()) >= 10 and (actors < 0 or rows == actors)
sys.exit(0 if ok else 1)
PY
}
sleep 3  # some rows first
browse "$url" "$tmp/page.html" || fail "chromium failed: $(tail -n 3 "$tmp/chromium.log")"
check_dom "$tmp/page.html" 2 || fail "the page lacks a chart of >= 10 points or a row per actor"
browse "$url" "$artifacts/live_view.png" screenshot || fail "chromium's screenshot failed"
[ -s "$artifacts/live_view.png" ] || fail "no screenshot"
echo "live_view_test: screenshot in $artifacts/live_view.png"

# 20 connections that never read do not slow the updates.
updates_per_s() {
  local a b
  a=$(get "${url}api/runs/0/live" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["updates"])')
  sleep 5
  b=$(get "${url}api/runs/0/live" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["updates"])')
  echo $(( (b - a) / 5 ))
}
before=$(updates_per_s)
/usr/bin/python3 - "$target" > "$tmp/stuck.log" 2>&1 <<'PY' &
import socket, sys, time
host, port = sys.argv[1].rsplit(":", 1)
socks = []
for i in range(20):
    s = socket.create_connection((host, int(port)))
    if i % 2 == 0:
        s.sendall(b"GET /chart.js HTTP/1.1\r\nHost: x\r\n\r\n")
    socks.append(s)
time.sleep(30)
PY
pids+=("$!")
sleep 1
during=$(updates_per_s)
echo "live_view_test: $before updates/s, $during with 20 connections that never read"
[ "$during" -ge $(( before / 2 )) ] || fail "20 idle connections slowed the updates from $before to $during per second"
# Bad requests: 4xx, and the learner still runs.
for path in "nothing" "api/runs/0/metrics?since=abc" "api/runs/5/metrics"; do
  status=$(curl -s -o /dev/null -w '%{http_code}' --max-time 10 "${url}${path}" || true)
  case "$status" in 4??) ;; *) fail "GET /$path answered $status, not a 4xx" ;; esac
done
status=$(/usr/bin/python3 - "$url" <<'PY'
import sys, urllib.error, urllib.request
try:
    print(urllib.request.urlopen(sys.argv[1] + "api/runs/0/metrics?since=" + "1" * (1 << 20), timeout=10).status)
except urllib.error.HTTPError as e:
    print(e.code)
except Exception as e:
    print(f"no answer ({e})")
PY
)
case "$status" in 4??) ;; *) fail "GET with a 1 MB query answered $status, not a 4xx" ;; esac
kill -0 "$learner" || fail "the learner died"

# irvic-dashboard serves the same run from its folder.
"$bin/irvic-dashboard" "$tmp/runs" > "$tmp/dashboard.log" 2>&1 &
pids+=("$!")
for _ in $(seq 50); do grep -q 'http://' "$tmp/dashboard.log" && break; sleep 0.1; done
dashboard=$(grep -o 'http://[^ ]*' "$tmp/dashboard.log" | head -n 1)
[ -n "$dashboard" ] || fail "irvic-dashboard printed no address: $(cat "$tmp/dashboard.log")"
get "${dashboard}api/runs" | grep -q '"name":"room"' || fail "irvic-dashboard does not list the run"
browse "$dashboard" "$tmp/dashboard.html" || fail "chromium failed on the dashboard"
check_dom "$tmp/dashboard.html" -1 || fail "the dashboard's page lacks a chart of >= 10 points"

kill -INT "$learner"
wait "$learner" || fail "the learner did not stop cleanly"
[ ! -e "$tmp/runs/room/live_view" ] || fail "the learner left its live_view file behind"
echo "live_view_test: passed"
