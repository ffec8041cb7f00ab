#!/usr/bin/python3
"""What actor churn costs: one training budget run undisturbed and with an
actor killed (SIGKILL) every 3-5 s, alternated, over TCP with deploy/launch.sh
restarting the actors.

    tools/soak/churn.py [--actors 2] [--repeats 1] [--kill-every-s 3 5] [--json]

Figures per run: wall time, actor kills, the versions in metrics.csv (each
once) and the last success rate; then the median wall time of each mode and
their ratio (the churn cost).
"""
import argparse
import csv
import json
import os
import random
import signal
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from soak import ROOT, cpu_model, processes, rundir  # noqa: E402


def run_once(a, churn, seed):
    run_dir = tempfile.mkdtemp(prefix=f"irvic-churn-{'kills' if churn else 'calm'}-")
    cmd = [os.path.join(ROOT, "deploy/launch.sh"), os.path.join(ROOT, a.config), "--actors", str(a.actors),
           "--run-dir", run_dir, "--url", "tcp://127.0.0.1:*"]
    with open(rundir.path(run_dir, "churn_launch_log"), "w") as log:
        t0 = time.time()
        launch = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=dict(os.environ, IRVIC_BIN=a.bin),
                                  cwd=ROOT)
        kills = churn_until_done(a, launch, run_dir, churn, random.Random(seed), t0)
    wall = time.time() - t0
    rows = []
    if rundir.exists(run_dir, "metrics_csv"):
        rows = [r for r in rundir.metrics_csv_rows(run_dir) if r.get("version")]
    versions = [int(r["version"]) for r in rows]
    success = next((r.get("success_rate") for r in reversed(rows) if r.get("success_rate")), "")
    return {"mode": "churn" if churn else "undisturbed", "rc": launch.returncode, "wall_s": round(wall, 1),
            "actor_kills": kills, "updates": len(versions),
            "versions_each_once": versions == list(range(1, len(versions) + 1)),
            "env_steps": int(rows[-1]["env_steps"]) if rows else 0, "final_success_rate": success,
            "run_dir": run_dir}


def churn_until_done(a, launch, run_dir, churn, rng, t0):
    """Waits for launch.sh to end, killing a random actor every MIN-MAX s when churning; returns the kills."""
    kills = 0
    next_kill = t0 + rng.uniform(*a.kill_every_s)
    while launch.poll() is None:
        time.sleep(0.1)
        if churn and time.time() >= next_kill:
            try:
                with open(rundir.path(run_dir, "endpoint")) as f:
                    endpoint = f.readline().strip()
            except OSError:
                endpoint = ""
            pids = list(processes("irvic-actor", endpoint)) if endpoint else []
            if pids:
                try:
                    os.kill(rng.choice(pids), signal.SIGKILL)
                    kills += 1
                except ProcessLookupError:  # it exited on its own (the run ending)
                    pass
            next_kill = time.time() + rng.uniform(*a.kill_every_s)
    return kills


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--actors", type=int, default=2)
    p.add_argument("--repeats", type=int, default=1, help="pairs of (undisturbed, churn) runs, alternated")
    p.add_argument("--kill-every-s", type=float, nargs=2, default=[3.0, 5.0], metavar=("MIN", "MAX"))
    p.add_argument("--config", default="configs/goal_multiroom_n2s4.pbtxt")
    p.add_argument("--bin", default=os.environ.get("IRVIC_BIN", os.path.join(ROOT, "build/bin")))
    p.add_argument("--json", action="store_true")
    a = p.parse_args()
    if a.actors < 1 or a.repeats < 1 or not 0 < a.kill_every_s[0] <= a.kill_every_s[1]:
        p.error("--actors and --repeats must be positive, 0 < MIN <= MAX")
    runs = []
    for i in range(a.repeats):
        for churn in (False, True):
            runs.append(run_once(a, churn, seed=i))
            if not a.json:
                print(json.dumps(runs[-1]), flush=True)
    calm = statistics.median(r["wall_s"] for r in runs if r["mode"] == "undisturbed")
    kills = statistics.median(r["wall_s"] for r in runs if r["mode"] == "churn")
    summary = {"cpu": cpu_model(), "actors": a.actors, "config": a.config, "undisturbed_wall_s": calm,
               "churn_wall_s": kills, "churn_cost": round(kills / calm, 2), "runs": runs}
    print(json.dumps(summary) if a.json else
          f"undisturbed {calm} s, churn {kills} s: x{summary['churn_cost']} ({summary['cpu']})")
    ok = all(r["rc"] == 0 and r["versions_each_once"] for r in runs)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
