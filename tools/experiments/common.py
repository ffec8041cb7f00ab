"""What every study needs: the repository, the build's tools, manifests (read
through irvic-experiment), the CPU, mean and standard error, plots, and a pool
that runs jobs a few at a time with an ETA."""
import concurrent.futures
import json
import lzma
import math
import os
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import rundir  # noqa: E402,F401  (re-exported: the one owner of paths inside a run)


class StudyError(Exception):
    """A study that cannot go on: the message says what was wrong and what to do."""


def at_root(path):
    """A path from the repository root (absolute ones unchanged)."""
    return path if os.path.isabs(path) else os.path.join(ROOT, path)


def irvic_tool(name):
    """A binary of the build the runner uses ($IRVIC_BIN, default build/bin)."""
    return os.path.join(os.environ.get("IRVIC_BIN", os.path.join(ROOT, "build", "bin")), name)


def load_manifest(path):
    """The manifest at path (on its base), checked by irvic-experiment, as a dict
    with the proto's field names (unset fields absent, 64-bit integers strings)."""
    tool = irvic_tool("irvic-experiment")
    if not os.path.exists(tool):
        raise StudyError(f"{tool} is missing: build first (deploy/build.sh)")
    r = subprocess.run([tool, "--manifest", at_root(path), "--root", ROOT, "--json"], capture_output=True, text=True)
    if r.returncode != 0:
        raise StudyError(r.stderr.strip() or f"{tool} failed on {path}")
    return json.loads(r.stdout)


def parse_seeds(text, default_count):
    """Seeds from a --seeds argument: N for 1..N, FIRST-LAST, or a list like 201,203;
    None for seeds 1..default_count."""
    if text is None:
        return list(range(1, default_count + 1))
    try:
        if "," in text:
            return [int(x) for x in text.split(",") if x]
        if "-" in text:
            first, last = (int(x) for x in text.split("-"))
            if last < first:
                raise ValueError
            return list(range(first, last + 1))
        return list(range(1, int(text) + 1))
    except ValueError:
        raise StudyError(f"--seeds takes N (seeds 1..N), FIRST-LAST or a list like 201,203; got {text!r}")


def seeds_text(seeds):
    """What parse_seeds reads back: FIRST-LAST for consecutive seeds (more than two), else a list."""
    seeds = sorted(seeds)
    if len(seeds) > 2 and seeds[-1] - seeds[0] == len(seeds) - 1:
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(map(str, seeds))


# The code whose change moves a run: a commit with changes there is marked "+changes".
CODE_PATHS = ["common", "learner", "actor", "proto", "configs", "tools/heatmap", "tools/evaluate"]


def code_commit():
    """The commit of the binaries: $IRVIC_COMMIT where $IRVIC_BIN holds another build's, else HEAD
    (with "+changes" when the code differs from it)."""
    if os.environ.get("IRVIC_COMMIT"):
        return os.environ["IRVIC_COMMIT"]
    head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                          cwd=ROOT).stdout.strip()
    changed = subprocess.run(["git", "diff", "--quiet", "HEAD", "--", *CODE_PATHS], cwd=ROOT).returncode != 0
    return head + ("+changes" if changed else "")


def named_studies(studies, names, kind):
    """The studies NAMES of a manifest's list (all when none is named); an unknown name is an error."""
    known = {s["name"]: s for s in studies}
    for n in names:
        if n not in known:
            raise StudyError(f"no {kind} {n!r} (the manifest has: {', '.join(known)})")
    return [known[n] for n in names] if names else studies


def keep_metrics_compressed(run, kept):
    """Copies run's metrics.jsonl to kept/metrics.jsonl.xz, as results/ archives them."""
    with open(rundir.path(run, "metrics_jsonl"), "rb") as src, \
            lzma.open(rundir.path(kept, "metrics_jsonl_xz"), "wb", preset=9) as dst:
        shutil.copyfileobj(src, dst)


def moving_average(xs, n):
    """The mean of the last n values at each point (nan ones left out)."""
    out, acc = [], []
    for x in xs:
        acc.append(x)
        if len(acc) > n:
            acc.pop(0)
        good = [a for a in acc if not math.isnan(a)]
        out.append(sum(good) / len(good) if good else math.nan)
    return out


def cpu_model():
    """This machine's CPU model (lscpu's "Model name"): floats, and so a seed's result, differ between CPUs."""
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return "unknown"


def mean_se(xs):
    """(mean, standard error) of xs; nan where undefined."""
    if not xs:
        return math.nan, math.nan
    m = sum(xs) / len(xs)
    if len(xs) < 2:
        return m, math.nan
    var = sum((x - m) ** 2 for x in xs) / (len(xs) - 1)
    return m, math.sqrt(var / len(xs))


def pyplot():
    """matplotlib's pyplot for PNG output, or None (with a message) when matplotlib is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is missing (apt-get install python3-matplotlib); no plots drawn", file=sys.stderr)
        return None
    return plt


def _cpu_times():
    """(busy, total) jiffies over all cores since boot (/proc/stat)."""
    with open("/proc/stat") as f:
        fields = [int(x) for x in f.readline().split()[1:]]
    idle = fields[3] + fields[4]  # idle + iowait
    return sum(fields) - idle, sum(fields)


def _utilization(since):
    busy, total = _cpu_times()
    return (busy - since[0]) / max(1, total - since[1])


def eta_seconds(left, walls, parallel):
    """Seconds until jobs of the env-step budgets `left` are done, `parallel`
    at a time: each takes the mean wall time of the finished jobs of its
    budget (by env steps from all of them when none of its budget has run);
    None when nothing ran or nothing is left."""
    ran = [w for ws in walls.values() for w in ws]
    if not left or not ran:
        return None
    per_step_s = sum(ran) / sum(steps * len(ws) for steps, ws in walls.items())
    total_s = sum(statistics.fmean(walls[s]) if s in walls else s * per_step_s for s in left)
    return total_s / max(1, min(parallel, len(left)))


def run_all(jobs, parallel):
    """Runs jobs, `parallel` at a time. A job is (env_steps, callable returning
    (run dir, "ran" or "done before", wall s)). Prints each as it finishes with
    the study's ETA (eta_seconds) and
    the cores' utilization since the start (all processes on the machine).
    A job that fails is said at once and the others go on; the study then
    ends with an error listing the failures."""
    started, cpu_at_start = time.time(), _cpu_times()
    left = [steps for steps, _ in jobs]
    walls = {}  # env steps -> wall times of the jobs of that budget that ran
    failures = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, parallel)) as pool:
        futures = {pool.submit(run): steps for steps, run in jobs}
        for i, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            steps = futures[fut]
            left.remove(steps)
            try:
                d, what, wall = fut.result()
            except StudyError as e:
                failures.append(str(e))
                print(f"[{i}/{len(jobs)}] FAILED: {e}", flush=True)
                continue
            if what == "ran":
                walls.setdefault(steps, []).append(wall)
            eta_s = eta_seconds(left, walls, parallel)
            eta = f", ETA {eta_s / 60:.0f} min" if eta_s is not None else ""
            print(f"[{i}/{len(jobs)}] {os.path.relpath(d, ROOT)}: {what}" + (f" in {wall:.0f} s" if wall else "") +
                  f"; cores {100 * _utilization(cpu_at_start):.0f}% busy{eta}", flush=True)
    if failures:
        raise StudyError(f"{len(failures)} of {len(jobs)} jobs failed (the others finished; rerunning the study "
                         "reruns only these):\n  " + "\n  ".join(failures))
    print(f"all jobs finished in {(time.time() - started) / 60:.1f} min, the {os.cpu_count()} cores "
          f"{100 * _utilization(cpu_at_start):.0f}% busy")
