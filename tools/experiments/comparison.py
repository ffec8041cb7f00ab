"""Comparison studies (configs/experiments/comparisons.pbtxt): one config in
variants over seeds, a job per (variant, seed) in runs/comparisons/NAME/
VARIANT-sSEED, archived (with its metrics, compressed) in
results/jobs/comparisons/. Per study, results/comparisons/NAME.md: per run,
when the success rate first held 0.95 (mean over 50 updates), its mean over
the last 20% of updates, the lowest 50-update mean over the second half (a
collapse after solving shows there), the mean policy lag and the learner's
time; and NAME.png: the metric's learning curves, each run thin, each
variant's median thick."""
import math
import os
import re
import socket
import statistics

from experiments import jobs
from experiments.common import (ROOT, StudyError, at_root, cpu_model, load_manifest, moving_average, named_studies,
                                pyplot, rundir, run_all)

MANIFEST = "configs/experiments/comparisons.pbtxt"
RUNS = os.path.join(ROOT, "runs", "comparisons")
ARCHIVED = jobs.ARCHIVED_FILES + ("metrics_jsonl_xz",)
SMOOTH_UPDATES = 50
GRID_POINTS = 200


def run_dir(study, variant, seed):
    return os.path.join(RUNS, study["name"], f"{variant['name']}-s{seed}")


def job(study, variant, seed):
    """(env steps, the job) of one run: deploy/launch.sh, or with several
    learners deploy/launch_data_parallel.sh (rank 0's run dir holds the
    metrics and done.json: the job's run dir is a link to it)."""
    d = run_dir(study, variant, seed)
    sets = study.get("set", []) + variant.get("set", []) + [f"seed={seed}"]
    learners, actors = variant["learners"], variant["actors"]

    def run():
        if learners == 1:
            return jobs.launch(d, jobs.launch_command(study["config"], d, sets, actors), ARCHIVED)
        ranks = os.path.join(RUNS, study["name"], "ranks", os.path.basename(d))
        if not jobs.result_dir(d) and not os.path.islink(d):
            os.makedirs(os.path.dirname(d), exist_ok=True)
            os.makedirs(rundir.rank(ranks, 0), exist_ok=True)
            os.symlink(os.path.relpath(rundir.rank(ranks, 0), os.path.dirname(d)), d)
        cmd = [os.path.join(ROOT, "deploy/launch_data_parallel.sh"), os.path.join(ROOT, study["config"]),
               "--learners", str(learners), "--actors", str(actors // learners), "--run-dir", ranks,
               "--port", str(_free_port_block(2 * learners + 1))]
        for s in sets:
            cmd += ["--set", s]
        return jobs.launch(d, cmd, ARCHIVED)
    return _steps(study), run


def _free_port_block(n):
    """A base port P with P..P+n-1 free on loopback now (launch_data_parallel.sh takes fixed ports)."""
    for base in range(20000, 60000, 97):
        socks = []
        try:
            for p in range(base, base + n):
                s = socket.socket()
                s.bind(("127.0.0.1", p))
                socks.append(s)
            return base
        except OSError:
            continue
        finally:
            for s in socks:
                s.close()
    raise StudyError("no block of free ports on 127.0.0.1 between 20000 and 60000")


def _steps(study):
    """A job's env steps (for the ETA): its override, else the config's total_env_steps."""
    for s in study.get("set", []):
        if s.startswith("runtime.total_env_steps="):
            return int(float(s.split("=", 1)[1]))
    with open(at_root(study["config"])) as f:
        found = re.search(r"total_env_steps:\s*([0-9.e+]+)", f.read())
    return int(float(found.group(1))) if found else 1


def _series(d, metric):
    """(env steps, values) of a run's metric where it has a value."""
    rows = [r for r in rundir.metrics_rows(d) if r.get(metric) is not None]
    if not rows:
        raise StudyError(f"{d} has no metric {metric!r} with values")
    return [float(r["env_steps"]) for r in rows], [float(r[metric]) for r in rows], rows


def _moving_means(xs, n):
    return [sum(xs[i - n:i]) / n for i in range(n, len(xs) + 1)]


def summarize(d, metric):
    steps, values, rows = _series(d, metric)
    means = _moving_means(values, SMOOTH_UPDATES)  # means[k] ends at values[k + n - 1]
    held = next((steps[k + SMOOTH_UPDATES - 1] for k, m in enumerate(means) if m >= 0.95), None)
    second_half = means[max(0, len(values) // 2 - SMOOTH_UPDATES):]
    return {"held_0.95_at": held,
            "last_20pct_mean": statistics.mean(values[int(len(values) * 0.8):]),
            "second_half_min": min(second_half) if second_half else math.nan,
            "mean_lag": statistics.mean(float(r.get("policy_lag") or 0) for r in rows),
            "elapsed_s": float(rows[-1]["elapsed_s"]), "cpu": jobs.job_cpu(d)}


def finished_runs(study, variant):
    """[(seed, result dir)] of a variant's finished runs."""
    out = []
    for seed in study["seed"]:
        d = jobs.result_dir(run_dir(study, variant, seed))
        if d:
            out.append((seed, d))
    return out


def write_report(study, results):
    metric = study["metric"]
    lines = [f"# {study['title']}", "",
             f"Regenerated by `tools/run_experiment.py comparison --report-only {study['name']}` from the jobs in "
             f"results/jobs/comparisons/{study['name']}/ (config `{study['config']}` "
             f"{' '.join(study.get('set', []))}). Per run: when the 50-update mean of `{metric}` first held 0.95, "
             "its mean over the last 20% of updates, the lowest 50-update mean over the second half, the mean "
             "policy lag and the learner's time.", "",
             "| variant | seed | 0.95 held at (k steps) | last 20% | second-half min | lag | learner time | CPU |",
             "|---|---|---|---|---|---|---|---|"]
    held_counts = []
    for v in study["variant"]:
        runs = finished_runs(study, v)
        held = 0
        for seed, d in runs:
            s = summarize(d, metric)
            held += s["held_0.95_at"] is not None
            at = f"{s['held_0.95_at'] / 1e3:.0f}" if s["held_0.95_at"] else "never"
            lines.append(f"| {v['label']} | {seed} | {at} | {s['last_20pct_mean']:.3f} | {s['second_half_min']:.2f} | "
                         f"{s['mean_lag']:.2f} | {s['elapsed_s']:.0f} s | {s['cpu']} |")
        held_counts.append(f"{v['label']}: {held} of {len(runs)}")
    lines += ["", "Runs that held 0.95: " + "; ".join(held_counts) + ".", ""]
    os.makedirs(results, exist_ok=True)
    path = os.path.join(results, f"{study['name']}.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {path}")


def plot(study, results):
    plt = pyplot()
    if plt is None:
        return
    metric = study["metric"]
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for colour, v in zip(plt.rcParams["axes.prop_cycle"].by_key()["color"], study["variant"]):
        curves = []
        for _, d in finished_runs(study, v):
            steps, values, _ = _series(d, metric)
            curves.append((steps, moving_average(values, SMOOTH_UPDATES)))
            ax.plot(steps, curves[-1][1], color=colour, alpha=0.25, linewidth=0.8)
        if not curves:
            continue
        end = min(steps[-1] for steps, _ in curves)
        grid = [end * (i + 1) / GRID_POINTS for i in range(GRID_POINTS)]

        def value_at(steps, values, x):
            return values[next((k for k, s in enumerate(steps) if s >= x), len(steps) - 1)]
        median = [statistics.median(value_at(s, vals, x) for s, vals in curves) for x in grid]
        ax.plot(grid, median, color=colour, linewidth=2, label=f"{v['label']} (median of {len(curves)})")
    ax.set_title(study["title"], fontsize=9)
    ax.ticklabel_format(axis="x", style="sci", scilimits=(0, 0))
    ax.set_xlabel("env steps")
    ax.set_ylabel(f"{metric} (mean over {SMOOTH_UPDATES} updates)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    os.makedirs(results, exist_ok=True)
    path = os.path.join(results, f"{study['name']}.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def add_arguments(p):
    p.add_argument("names", nargs="*", metavar="NAME", help="studies of the manifest (default: all)")
    p.add_argument("--jobs", type=int, default=1, help="jobs at once (each is a learner and its actors)")
    p.add_argument("--report-only", action="store_true", help="the reports from finished jobs only")
    p.add_argument("--results", default="results/comparisons", help="where the reports go")


def main(a):
    chosen = named_studies(load_manifest(a.manifest or MANIFEST).get("comparison", []), a.names, "comparison")
    if not a.report_only:
        print(f"comparisons on {cpu_model()}", flush=True)
        run_all([job(s, v, seed) for s in chosen for seed in s["seed"] for v in s["variant"]], a.jobs)
    for s in chosen:
        write_report(s, at_root(a.results))
        plot(s, at_root(a.results))
