#!/usr/bin/python3
"""A soak run: one learner and many actors (deploy/launch.sh over TCP) trained
for a while under faults, then the figures that say whether the run survived.

    tools/soak/soak.py [--duration-s 600] [--actors 64] [--actor-kills 100]
                       [--learner-kills 10] [--json] [--run-dir DIR]

Faults, spread over the duration: actors killed with SIGKILL (launch.sh
restarts them), the learner killed with SIGKILL at a random moment of each
of --learner-kills equal slots (launch.sh then stops; the soak starts it again
on the same run dir, which resumes from its newest checkpoint), and a hello
flood (irvic-hello-flood, 40 sockets) at mid-run. The learner checkpoints at
its default interval (runtime.checkpoint_interval_s).
At the end the learner is stopped with SIGTERM (it checkpoints).

Figures: updates trained, duplicated and missing versions in metrics.csv
(a resume truncates the rows after its checkpoint, so both must be 0),
updates redone per learner kill (the work lost) and the seconds of training
they are at the update rate before the kill, unexpected exits (a learner
or launch.sh exit the soak did not cause), messages rejected by reason (summed
over the learner's incarnations), the peak resident memory of the learner
and of one actor, and env steps/s over the whole soak.
"""
import argparse
import csv
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import rundir  # noqa: E402


def processes(binary, run_marker):
    """pid -> cmdline of the running `binary` processes whose cmdline holds run_marker."""
    found = {}
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmd = f.read().split(b"\0")
        except OSError:
            continue
        if cmd and os.path.basename(cmd[0].decode(errors="replace")) == binary and \
                any(run_marker.encode() in c for c in cmd):
            found[int(pid)] = cmd
    return found


def resident_mb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return 0.0


def update_rate(rows, window_s=10.0):
    """Updates per second over the last window_s of training in the rows (elapsed_s runs on across resumes)."""
    if len(rows) < 2:
        return 0.0
    last_v, last_t = int(rows[-1]["version"]), float(rows[-1]["elapsed_s"])
    for r in reversed(rows[:-1]):
        v, t = int(r["version"]), float(r["elapsed_s"])
        if last_t - t >= window_s or r is rows[0]:
            return (last_v - v) / (last_t - t) if last_t > t else 0.0
    return 0.0


def metrics_rows(run_dir):
    if not rundir.exists(run_dir, "metrics_csv"):
        return []
    return [r for r in rundir.metrics_csv_rows(run_dir) if r.get("version")]


class Soak:
    def __init__(self, a):
        self.a = a
        self.bin = a.bin
        self.run_dir = a.run_dir or tempfile.mkdtemp(prefix="irvic-soak-")
        os.makedirs(self.run_dir, exist_ok=True)
        self.launch = None
        self.launches = 0
        self.unexpected_exits = []
        self.rejected = {}
        self.peak_learner_mb = 0.0
        self.peak_actor_mb = 0.0
        self.redone = []
        self.redone_s = []

    def start(self):
        cmd = [os.path.join(ROOT, "deploy/launch.sh"), os.path.join(ROOT, self.a.config), "--actors",
               str(self.a.actors), "--run-dir", self.run_dir, "--url", "tcp://127.0.0.1:*",
               "--set", "runtime.total_env_steps=100000000000",
               "--set", f"runtime.max_actors={max(1024, 2 * self.a.actors)}"]
        env = dict(os.environ, IRVIC_BIN=self.bin)
        log = open(rundir.path(self.run_dir, "soak_launch_log"), "a")
        self.launch = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=ROOT)
        self.launches += 1
        for _ in range(600):
            if self.endpoint():
                return
            time.sleep(0.1)
        raise RuntimeError(f"the learner did not start: see {rundir.path(self.run_dir, 'learner_log')}")

    def endpoint(self):
        try:
            with open(rundir.path(self.run_dir, "endpoint")) as f:
                return f.readline().strip()
        except OSError:
            return ""

    def learner_pid(self):
        pids = processes("irvic-learner", self.run_dir)
        return next(iter(pids), None)

    def poll_stats(self):
        ep = self.endpoint()
        if not ep:
            return None
        try:
            out = subprocess.run([os.path.join(self.bin, "irvic-stats"), ep, "--json", "--once"], capture_output=True,
                                 text=True, timeout=10)
            return json.loads(out.stdout.splitlines()[0]) if out.returncode == 0 and out.stdout else None
        except (subprocess.TimeoutExpired, json.JSONDecodeError, IndexError):
            return None

    def sample_memory(self):
        lp = self.learner_pid()
        if lp:
            self.peak_learner_mb = max(self.peak_learner_mb, resident_mb(lp))
        ep = self.endpoint()
        if ep:
            for pid in processes("irvic-actor", ep):
                self.peak_actor_mb = max(self.peak_actor_mb, resident_mb(pid))

    def kill_actor(self):
        ep = self.endpoint()
        pids = list(processes("irvic-actor", ep)) if ep else []
        if pids:
            os.kill(random.choice(pids), signal.SIGKILL)

    def kill_learner(self):
        stats = self.poll_stats()
        if stats:
            for k, v in stats.get("rejected", {}).items():
                self.rejected[k] = self.rejected.get(k, 0) + v
        rows = metrics_rows(self.run_dir)
        version_at_kill = max(int(rows[-1]["version"]) if rows else 0, stats["version"] if stats else 0)
        rate = update_rate(rows)
        lp = self.learner_pid()
        if not lp:
            return
        resumes_before = len(self.resumed_versions())
        os.kill(lp, signal.SIGKILL)
        self.launch.wait(timeout=60)
        self.start()
        for _ in range(600):
            resumed = self.resumed_versions()
            if len(resumed) > resumes_before:
                self.redone.append(max(0, version_at_kill - resumed[-1]))
                self.redone_s.append(round(self.redone[-1] / rate, 2) if rate > 0 else None)
                return
            time.sleep(0.1)
        self.unexpected_exits.append("the restarted learner did not log its resume")

    def resumed_versions(self):
        """The version each start of the learner resumed at ("resumed from PATH: version N, ...")."""
        out = []
        try:
            with open(rundir.path(self.run_dir, "learner_log"), errors="replace") as f:
                for line in f:
                    i = line.find("resumed from ")
                    j = line.find(": version ", i)
                    if i >= 0 and j >= 0:
                        out.append(int(line[j + len(": version "):].split(",")[0]))
        except OSError:
            pass
        return out

    def flood(self):
        ep = self.endpoint()
        lp = self.learner_pid()
        if ep and lp:
            subprocess.run([os.path.join(self.bin, "irvic-hello-flood"), ep, "--sockets", "40", "--hellos", "70",
                            "--hold-s", "5"], capture_output=True, timeout=120)

    def run(self):
        a = self.a
        self.start()
        t0 = time.time()
        events = [(a.duration_s * (i + 0.5) / a.actor_kills, "actor") for i in range(a.actor_kills)]
        events += [(a.duration_s * (i + random.random()) / a.learner_kills, "learner") for i in range(a.learner_kills)]
        events.append((a.duration_s * 0.5 + 1.0, "flood"))
        events.sort()
        for at, what in events + [(a.duration_s, "end")]:
            while time.time() - t0 < at:
                if self.launch.poll() is not None:
                    self.unexpected_exits.append(f"launch.sh exited {self.launch.returncode} at "
                                                 f"{time.time() - t0:.0f} s")
                    self.start()
                self.sample_memory()
                time.sleep(0.5)
            if what == "actor":
                self.kill_actor()
            elif what == "learner":
                self.kill_learner()
            elif what == "flood":
                self.flood()
        stats = self.poll_stats()
        if stats:
            for k, v in stats.get("rejected", {}).items():
                self.rejected[k] = self.rejected.get(k, 0) + v
        lp = self.learner_pid()
        if lp:
            os.kill(lp, signal.SIGTERM)
        rc = self.launch.wait(timeout=120)
        if rc not in (0, 130, 143, -15):
            self.unexpected_exits.append(f"launch.sh exited {rc} at the end")
        elapsed = time.time() - t0
        rows = metrics_rows(self.run_dir)
        versions = [int(r["version"]) for r in rows]
        env_steps = int(rows[-1]["env_steps"]) if rows else 0
        return {
            "cpu": cpu_model(), "duration_s": round(elapsed, 1), "actors": a.actors, "actor_kills": a.actor_kills,
            "learner_kills": a.learner_kills, "learner_starts": self.launches, "updates": len(versions),
            "duplicated_versions": len(versions) - len(set(versions)),
            "missing_versions": (max(versions) - len(set(versions))) if versions else 0,
            "updates_redone_per_learner_kill": self.redone, "seconds_redone_per_learner_kill": self.redone_s,
            "unexpected_exits": self.unexpected_exits,
            "rejected": self.rejected, "peak_learner_rss_mb": round(self.peak_learner_mb),
            "peak_actor_rss_mb": round(self.peak_actor_mb), "env_steps": env_steps,
            "env_steps_per_s": round(env_steps / elapsed) if elapsed > 0 else 0, "run_dir": self.run_dir,
        }


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--duration-s", type=float, default=600)
    p.add_argument("--actors", type=int, default=64)
    p.add_argument("--actor-kills", type=int, default=100)
    p.add_argument("--learner-kills", type=int, default=10)
    p.add_argument("--config", default="configs/goal_multiroom_n2s4.pbtxt")
    p.add_argument("--run-dir", default="", help="default: a new temporary directory")
    p.add_argument("--bin", default=os.environ.get("IRVIC_BIN", os.path.join(ROOT, "build/bin")))
    p.add_argument("--json", action="store_true", help="one JSON object instead of lines")
    p.add_argument("--seed", type=int, default=0, help="the kills' moments and victims")
    a = p.parse_args()
    random.seed(a.seed)
    if a.duration_s <= 0 or a.actors < 1 or a.actor_kills < 0 or a.learner_kills < 0:
        p.error("--duration-s and --actors must be positive, the kill counts not negative")
    figures = Soak(a).run()
    if a.json:
        print(json.dumps(figures))
    else:
        for k, v in figures.items():
            print(f"{k}: {v}")
    ok = figures["duplicated_versions"] == 0 and figures["missing_versions"] == 0 and not figures["unexpected_exits"]
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
