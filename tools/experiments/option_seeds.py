"""Option discovery over seeds, the way the quick start runs it (learner + 2
embedded actors, max_policy_lag 0, so each run is a function of its seed on
one CPU model), one run at a time, each followed by its heatmap of the final
parameters (irvic-heatmap's 262,144 episodes) with, on FourRooms, the quick
start's verdict (tools/option_verdict.sh) and the plot of its decoder
confusion (configs/experiments/option_seeds.pbtxt). Each row of
results/option_seeds/NAME/seeds.tsv (commit, CPU, figures, verdict, training
time) is written as its run finishes, beside seed-S/ (metrics.jsonl.xz,
heatmap.json/.png, confusion.png, artifact.json); run dirs in runs/seeds/NAME.
The report, NAME/summary.md: per CPU the count in range with its
Clopper-Pearson 95% interval and the median training time, and per seed its
figures, restarts and curriculum path."""
import csv
import math
import os
import shutil
import statistics
import subprocess
import time

from experiments.common import (ROOT, StudyError, at_root, code_commit, cpu_model, irvic_tool,
                                keep_metrics_compressed, load_manifest, named_studies, rundir)

MANIFEST = "configs/experiments/option_seeds.pbtxt"
RUNS = os.path.join(ROOT, "runs", "seeds")
ARCHIVE = os.path.join(ROOT, "results", "option_seeds")
COLUMNS = ["seed", "commit", "cpu", "K", "options_reached", "empowerment", "doorway_ratio", "doorway_percentile",
           "doorway_auc", "auc_low", "auc_high", "in_range", "training_s", "args"]


def clopper_pearson(k, n, alpha=0.05):
    """[B(alpha/2; k, n-k+1), B(1-alpha/2; k+1, n-k)], by bisection on the binomial CDF."""
    def cdf(j, p):
        return sum(math.comb(n, i) * p**i * (1 - p) ** (n - i) for i in range(j + 1))

    def solve(f, target):  # p in [0, 1] with f(p) = target, f decreasing in p
        lo, hi = 0.0, 1.0
        for _ in range(100):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if f(mid) > target else (lo, mid)
        return (lo + hi) / 2
    low = 0.0 if k == 0 else solve(lambda p: cdf(k - 1, p), 1 - alpha / 2)
    high = 1.0 if k == n else solve(lambda p: cdf(k, p), alpha / 2)
    return low, high


def verdict_flags():
    """(the parameters the quick start maps, its verdict's --expect flags), from tools/option_verdict.sh."""
    script = ('source tools/option_verdict.sh; printf "%s\\n" "${option_map[@]}"; echo ---; '
              'printf "%s\\n" "${option_verdict[@]}"')
    out = subprocess.run(["bash", "-c", script], capture_output=True, text=True, check=True, cwd=ROOT).stdout
    mapped, flags = out.split("---\n")
    return mapped.split(), flags.split()


def read_table(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f, delimiter="\t"))


def append_row(path, row):
    new = not os.path.exists(path)
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, delimiter="\t", lineterminator="\n")
        if new:
            w.writeheader()
        w.writerow(row)


def claim_seed(name, seed):
    """Takes seed S of study NAME for this process (runs/seeds/NAME/seed-S.claim holds its pid), unless a
    live process holds it: the claim's path, or None. A dead runner's claim is taken over."""
    path = os.path.join(RUNS, name, f"seed-{seed}.claim")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    for _ in range(2):
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            try:
                with open(path) as f:
                    os.kill(int(f.read().strip() or 0), 0)
                return None  # its process lives
            except (ProcessLookupError, ValueError):
                pass  # its process is gone: take the seed over
            except FileNotFoundError:
                continue  # released meanwhile
            try:
                os.remove(path)
            except FileNotFoundError:
                pass
            continue
        with os.fdopen(fd, "w") as f:
            f.write(f"{os.getpid()}\n")
        return path
    return None


def run_seed(study, seed, mapped, flags):
    """Trains and maps one seed, appends its row and archives it; returns the row."""
    name = study["name"]
    d = os.path.join(RUNS, name, f"seed-{seed}")
    log = f"{d}.log"
    bin_dir = os.path.dirname(irvic_tool("irvic-learner"))
    sets = study.get("set", [])
    training_s = ""
    if not rundir.finished(d):
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(os.path.dirname(d), exist_ok=True)
        cmd = [os.path.join(bin_dir, "irvic-learner"), "--config", study["config"], "--run-dir", d,
               "--embedded-actors", "2", "--set", "runtime.min_actors=2", "--set",
               f"runtime.learner_url=inproc://seed-{seed}", "--set", f"seed={seed}", "--quiet"]
        for s in sets:
            cmd += ["--set", s]
        start = time.time()
        with open(log, "w") as f:
            if subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, cwd=ROOT).returncode != 0:
                raise StudyError(f"seed {seed}: the run failed, see {log}")
        training_s = str(round(time.time() - start))
    with open(rundir.path(d, "config")) as f:
        on_fourrooms = 'name: "FourRooms' in f.read()  # the verdict is FourRooms' (its doorway statistics)
    heatmap_log = f"{d}.heatmap.log"
    with open(heatmap_log, "w") as f:
        cmd = [os.path.join(bin_dir, "irvic-heatmap"), "--run-dir", d, *mapped, *(flags if on_fourrooms else [])]
        if subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, cwd=ROOT).returncode != 0:
            raise StudyError(f"seed {seed}: the heatmap failed, see {heatmap_log}")
    for script, out in (("plot_heatmap.py", "heatmap_png"), ("plot_confusion.py", "confusion_png")):
        source = rundir.path(d, "heatmap_json") if script == "plot_heatmap.py" else d
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", script), source, rundir.path(d, out)],
                       check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
    with open(heatmap_log) as f:
        lines = f.read().splitlines()
    verdict = lines[-1] if lines else ""
    in_range = ("yes" if verdict.startswith("in the expected range") else "no") if on_fourrooms else "n/a"
    h = rundir.read_json(d, "heatmap_json")

    def fmt(key, digits=3):
        return "" if h.get(key) is None else f"{h[key]:.{digits}f}"
    row = {"seed": seed, "commit": code_commit(), "cpu": cpu_model(), "K": h["K"],
           "options_reached": fmt("options_reached", 0), "empowerment": fmt("empowerment"),
           "doorway_ratio": fmt("doorway_ratio", 2), "doorway_percentile": fmt("doorway_percentile", 2),
           "doorway_auc": fmt("doorway_auc"), "auc_low": fmt("doorway_auc_low"), "auc_high": fmt("doorway_auc_high"),
           "in_range": in_range, "training_s": training_s,
           "args": " ".join(f"--set {s}" for s in sets)}
    archive = os.path.join(ARCHIVE, name)
    kept = os.path.join(archive, f"seed-{seed}")
    os.makedirs(kept, exist_ok=True)
    keep_metrics_compressed(d, kept)
    for f in ("heatmap_json", "heatmap_png", "confusion_png", "artifact_description"):
        shutil.copyfile(rundir.path(d, f), os.path.join(kept, os.path.basename(rundir.path(d, f))))
    append_row(os.path.join(archive, "seeds.tsv"), row)
    print(f"seed {seed} ({training_s or 'done before'} s): {lines[0] if lines else ''}; {verdict}", flush=True)
    return row


def curriculum_path(rows):
    """(growths [(K before, K after, update, options reached before)], moves per K, restarts, last row)."""
    growths, moves, prev, restarts = [], {}, None, 0
    for r in rows:
        if prev is not None and r["K"] != prev["K"]:
            growths.append((prev["K"], r["K"], r["version"], int(prev["options_reached"])))
        moved = r.get("option_moved")
        if isinstance(moved, (int, float)) and moved == moved:  # NaN and null: no move at this update
            moves[r["K"]] = moves.get(r["K"], 0) + 1
        restarts = max(restarts, int(r.get("option_restarts") or 0))
        prev = r
    return growths, moves, restarts, prev


def path_text(run):
    """A run's curriculum path in a line, from its metrics (a run dir or an archived seed dir)."""
    try:
        growths, moves, restarts, last = curriculum_path(rundir.metrics_rows(run))
    except FileNotFoundError:
        return "", "no metrics kept"
    if last is None:
        return "", "no metrics yet"
    steps = ", ".join(f"K {a}->{b} at {u} ({n} of {a} reached)" for a, b, u, n in growths)
    moved = ", ".join(f"{n} at K {k}" for k, n in sorted(moves.items())) or "none"
    return str(restarts), f"{steps or 'no growth'}; moves: {moved}"


def rate_lines(rows):
    """Per CPU model: k of n in range with its Clopper-Pearson 95% interval, the median training, the commits."""
    out = []
    for cpu in sorted({r["cpu"] for r in rows}):
        mine = [r for r in rows if r["cpu"] == cpu and r["in_range"] in ("yes", "no")]
        if not mine:
            continue
        n, k = len(mine), sum(r["in_range"] == "yes" for r in mine)
        low, high = clopper_pearson(k, n)
        times = [float(r["training_s"]) for r in mine if r["training_s"]]
        median = f"{statistics.median(times):.0f} s" if times else "n/a"
        out.append(f"{cpu}: {k} of {n} in range, Clopper-Pearson 95% [{low:.2f}, {high:.2f}]; median training "
                   f"{median}; commit {', '.join(sorted({r['commit'] for r in mine}))}")
    return out


def write_report(study, results):
    archive = os.path.join(ARCHIVE, study["name"])
    rows = read_table(os.path.join(archive, "seeds.tsv"))
    lines = [f"# Option seeds: {study['name']} ({study['role'].lower()})", "", study.get("what", ""), "",
             f"Regenerated by `tools/run_experiment.py option-seeds --report-only {study['name']}` from `seeds.tsv` "
             f"and each seed's archived metrics. Config `{study['config']}` "
             f"{' '.join(study.get('set', [])) or '(as committed)'}.", ""]
    lines += [f"- {line}" for line in rate_lines(rows)] or ["- no seed in range or out of it yet"]
    lines += ["", "| seed | K | reached | nats | ratio | percentile | AUC [95%] | in range | training | restarts | "
              "curriculum |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        restarts, path = path_text(os.path.join(archive, f"seed-{r['seed']}"))
        auc = f"{r['doorway_auc']} [{r['auc_low']}, {r['auc_high']}]" if r["doorway_auc"] else ""
        lines.append(f"| {r['seed']} | {r['K']} | {r['options_reached']} | {r['empowerment']} | {r['doorway_ratio']} | "
                     f"{r['doorway_percentile']} | {auc} | {r['in_range']} | "
                     f"{r['training_s'] + ' s' if r['training_s'] else ''} | {restarts} | {path} |")
    lines.append("")
    path = os.path.join(results, study["name"], "summary.md")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {path}")
    for line in rate_lines(rows):
        print(f"  {line}")


def add_arguments(p):
    p.add_argument("names", nargs="*", metavar="NAME", help="studies of the manifest (default: every one)")
    p.add_argument("--seeds", default=None,
                   help="only these of a study's seeds, in this order: FIRST-LAST or a list like 5,3")
    p.add_argument("--report-only", action="store_true", help="the summaries from the archived rows only")
    p.add_argument("--results", default="results/option_seeds", help="where NAME/summary.md go")


def main(a):
    chosen = named_studies(load_manifest(a.manifest or MANIFEST).get("option_seeds", []), a.names,
                           "option-seeds study")
    if not a.report_only:
        if not a.names:
            raise StudyError("name the studies to run (the manifest's are mostly finished rounds)")
        mapped, flags = verdict_flags()
        for s in chosen:
            wanted = [int(x) for x in s["seed"]]
            if a.seeds:
                if "-" in a.seeds:
                    first, last = (int(x) for x in a.seeds.split("-"))
                    only = list(range(first, last + 1))
                else:
                    only = [int(x) for x in a.seeds.split(",")]
                unknown = [x for x in only if x not in wanted]
                if unknown:
                    raise StudyError(f"seeds {unknown} are not in {s['name']}'s seed list: add them to the manifest")
                wanted = only
            for seed in wanted:
                # Read again before each seed: another runner may be filling the same study.
                done = {int(r["seed"]) for r in read_table(os.path.join(ARCHIVE, s["name"], "seeds.tsv"))}
                if seed in done:
                    print(f"seed {seed}: in {s['name']}/seeds.tsv already", flush=True)
                    continue
                claim = claim_seed(s["name"], seed)
                if claim is None:
                    print(f"seed {seed}: another runner has it", flush=True)
                    continue
                try:
                    run_seed(s, seed, mapped, flags)
                finally:
                    os.remove(claim)
    for s in chosen:
        write_report(s, at_root(a.results))
