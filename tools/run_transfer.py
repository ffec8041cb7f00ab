#!/usr/bin/python3
"""Transfer experiments of the paper (shared/design/algorithm.md section 4):
goal-driven A2C on MultiRoom with each method's exploration bonus, then Table 1
and learning curves from the runs' held-out evaluations.

    tools/run_transfer.py                        # Table 1: every method, N3S4 / N5S4 / N6S25, 10 seeds
    tools/run_transfer.py [--envs n3s4,n5s4,n6s25] [--methods irvic,count,...] [--seeds 10]
                          [--scale 1.0] [--jobs 2] [--root runs/transfer] [--results DIR]
    tools/run_transfer.py --report-only          # tables and plots from finished runs
    tools/run_transfer.py --beta-sweep 0,1e-6,1e-4,1e-3,1e-2 --seeds 3   # N6S25 success vs beta
    tools/run_transfer.py --beta-sweep ... --sweep-kappa matched         # kappa per encoder: the same mean bonus

Every job is `deploy/launch.sh` (a learner and 2 actor processes over TCP) on
its env's config with the method's bonus, kappa and encoder, as the experiment
manifest configs/experiments/paper.pbtxt says (checked and read through
build/bin/irvic-experiment). A
finished job's results (done.json, evaluation.json and .csv, wall_s, config.pbtxt) are
copied to results/jobs/ (mirroring runs/), which is committed: a job whose
done.json is in its run dir or there is not run again, so the table can
be filled over several sessions or machines; an interrupted one resumes from
its checkpoint. Missing pretraining artifacts (IR-VIC, DIAYN)
are made first with tools/run_option_results.sh. `--scale` multiplies the step
budgets and validation intervals (quick checks; such runs go to their own
root). `--set FIELD=VALUE` overrides a config field in every job. Writes
<results>/table1.csv, table1.md and curves/<env>.png; the beta sweep pretrains
an N2S10 encoder per beta (tools/run_option_results.sh
multiroom-n2s10-irvic-h128-b<BETA>; beta 1e-2 is Table 1's encoder and cell) and
writes beta_sweep.csv and .png (beta_sweep_matched_bonus.* with --sweep-kappa matched).
"""
import argparse
import concurrent.futures
import csv
import functools
import json
import math
import os
import shutil
import subprocess
import sys
import time

import rundir

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The experiments are data: configs/experiments/paper.pbtxt holds the envs
# (config, step budget, validation interval), each method's bonus, kappa and
# encoder per env (with the evidence that picked them), the paper's figures
# and the beta sweep. irvic-experiment checks it and prints it as JSON.
EXPERIMENT = os.path.join(ROOT, "configs", "experiments", "paper.pbtxt")


def irvic_tool(name):
    """A binary of the build the runner uses ($IRVIC_BIN, default build/bin)."""
    return os.path.join(os.environ.get("IRVIC_BIN", os.path.join(ROOT, "build", "bin")), name)


def experiment_tool():
    return irvic_tool("irvic-experiment")


def load_experiment(path=EXPERIMENT):
    """The manifest at path, checked by irvic-experiment ($IRVIC_BIN, default build/bin)."""
    tool = experiment_tool()
    if not os.path.exists(tool):
        sys.exit(f"{tool} is missing: build first (deploy/build.sh)")
    r = subprocess.run([tool, "--manifest", path, "--root", ROOT, "--json"], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(r.stderr.strip() or f"{tool} failed on {path}")
    return json.loads(r.stdout)


_EXPERIMENT = load_experiment()
# env -> (config, step budget, validation interval)
ENVS = {e["key"]: (e["config"], e["total_env_steps"], e["validation_interval_env_steps"])
        for e in _EXPERIMENT["transfer_env"]}
# method -> env -> the pretraining run that serves its bonus (tools/run_option_results.sh names)
PRETRAINED = {m["key"]: {o["env"]: o["encoder"] for o in m["env"]}
              for m in _EXPERIMENT["transfer_method"] if all("encoder" in o for o in m["env"])}
# method -> (bonus kind, kappa per env)
METHODS = {m["key"]: (m["bonus"], {o["env"]: o["kappa"] for o in m["env"]}) for m in _EXPERIMENT["transfer_method"]}
LABELS = {m["key"]: m["label"] for m in _EXPERIMENT["transfer_method"]}
# The paper's Table 1 (success %, mean over 10 seeds), where it has a figure.
PAPER = {m["key"]: {o["env"]: o["paper_success_percent"] for o in m["env"] if "paper_success_percent" in o}
         for m in _EXPERIMENT["transfer_method"]}
PAPER = {m: cells for m, cells in PAPER.items() if cells}
SEEDS = _EXPERIMENT["seeds"]
BETA_SWEEP = _EXPERIMENT.get("beta_sweep")


# A finished job's small outputs are also kept under results/jobs/ (mirroring
# runs/), committed, so that a later session or machine skips the job and the
# tables still count it when runs/ is gone.
ARCHIVE = os.path.join(ROOT, "results", "jobs")
ARCHIVED_FILES = ("done", "evaluation_json", "evaluation_csv", "wall_s", "config", "cpu")  # rundir names


def finished(d):
    """Whether run dir d reached its step budget (its done.json)."""
    return rundir.finished(d)


def cpu_model():
    """This machine's CPU model (lscpu's "Model name"): floats, and so a seed's result, differ between CPUs."""
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return "unknown"


def job_cpu(d):
    """The CPU a finished job ran on, or "not recorded" for jobs that predate the record."""
    path = rundir.path(d, "cpu")
    if not os.path.exists(path):
        return "not recorded"
    with open(path) as f:
        return f.read().strip()


def archive_dir(d):
    """Where the results of run dir d are kept, or None for a run dir outside runs/."""
    rel = os.path.relpath(os.path.abspath(d), os.path.join(ROOT, "runs"))
    return None if rel.startswith("..") else os.path.join(ARCHIVE, rel)


def archive_if_missing(d):
    """Archives a finished run dir's results unless they already are."""
    a = archive_dir(d)
    if a and finished(d) and not finished(a):
        archive(d)


def result_dir(d):
    """The directory holding a finished job's results (the run dir, else its archive), or None."""
    for c in (d, archive_dir(d)):
        if c and finished(c):
            return c
    return None


def archive(d):
    a = archive_dir(d)
    if not a:
        return
    os.makedirs(a, exist_ok=True)
    for name in ARCHIVED_FILES:
        if rundir.exists(d, name):
            shutil.copyfile(rundir.path(d, name), rundir.path(a, name))


def job_dir(root, env, method, seed):
    return os.path.join(root, env, method, f"seed-{seed}")


def ensure_pretrained(methods, envs):
    needed = sorted({PRETRAINED[m][e] for m in methods if m in PRETRAINED for e in envs})
    pretrain(needed)


def pretrain(names):
    missing = pretraining_missing(names)
    if missing:
        print(f"pretraining first: {' '.join(missing)}", flush=True)
        subprocess.run([os.path.join(ROOT, "tools/run_option_results.sh"), "runs/options", *missing], check=True,
                       cwd=ROOT)
    for name in names:
        archive_encoder(name)


# The frozen models behind the transfer bonuses are kept under results/encoders/
# (the run's config.pbtxt and artifact/: 2.8 MB for hidden 128, less for 64), committed:
# every later seed, session and machine then transfers from the same encoder
# instead of one pretrained again, whose K and bonus differ by CPU.
ENCODER_ARCHIVE = os.path.join(ROOT, "results", "encoders")


def pretraining_finished(d):
    """A pretraining run that reached its budget (its done.json; older runs: tools/rundir.py migrate)."""
    return rundir.finished(d)


def encoder_run(name):
    """The finished pretraining run dir serving as encoder NAME (runs/options, else its archive), or None."""
    run, kept = os.path.join(ROOT, "runs/options", name), os.path.join(ENCODER_ARCHIVE, name)
    if pretraining_finished(run) and rundir.exists(run, "artifact_description"):
        return run
    if rundir.exists(kept, "artifact_description"):  # archived only when finished
        return kept
    return None


def archive_encoder(name):
    """Copies runs/options/NAME's config and artifact to results/encoders/NAME unless already there."""
    src, dst = os.path.join(ROOT, "runs/options", name), os.path.join(ENCODER_ARCHIVE, name)
    if rundir.exists(dst, "artifact_description") or not pretraining_finished(src):
        return
    os.makedirs(dst, exist_ok=True)
    for name in ("config", "done"):
        shutil.copyfile(rundir.path(src, name), rundir.path(dst, name))
    shutil.copytree(rundir.path(src, "artifact"), rundir.path(dst, "artifact"))
    with open(rundir.path(dst, "cpu"), "w") as f:
        f.write(cpu_model() + "\n")


@functools.lru_cache(maxsize=None)
def sweep_encoder(beta):
    """The pretraining run behind one point of the beta sweep (b0 is VIC): the
    sweep's name at that beta, or the listed run that trains the same config
    (irvic-experiment says which; beta 1e-2 is Table 1's N6S25 encoder)."""
    name = f"{BETA_SWEEP['name_prefix']}{beta}"
    r = subprocess.run([experiment_tool(), "--manifest", EXPERIMENT, "--root", ROOT, "--pretraining", name],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(r.stderr.strip() or f"irvic-experiment failed on {name}")
    return r.stdout.split("\t", 1)[0]


def sweep_dir(root, beta, seed, overrides, kappa_rule):
    """A sweep job's run dir: the Table 1 cell's job where the point is that
    cell (its encoder, no extra overrides: the same config), else its own."""
    env, method = BETA_SWEEP["transfer_env"], BETA_SWEEP["method"]
    if not overrides and sweep_encoder(beta) == PRETRAINED.get(method, {}).get(env):
        return job_dir(root, env, method, seed)
    return os.path.join(sweep_root(root, kappa_rule), f"b{beta}", f"seed-{seed}")


def sweep_root(root, kappa_rule):
    suffix = "" if kappa_rule == "fixed" else "-matched-bonus"
    return os.path.join(root, f"{BETA_SWEEP['transfer_env']}-beta-sweep{suffix}")


def mean_bonus(encoder):
    """The mean frozen-model bonus b of an IR-VIC encoder over every standable
    state of 64 validation layouts of the sweep's env (irvic-bonus-map), kept
    beside the archived encoder so it is measured once."""
    cache = os.path.join(ENCODER_ARCHIVE, encoder, "bonus_map.json")
    if not os.path.exists(cache):
        run = encoder_run(encoder)
        if run is None:
            sys.exit(f"run_transfer.py: encoder {encoder} is not pretrained")
        cmd = [irvic_tool("irvic-bonus-map"), "--config", os.path.join(ROOT, ENVS[BETA_SWEEP["transfer_env"]][0]),
               "--set", "method.goal.bonus.kind=IRVIC", "--set", f"method.goal.bonus.pretrained_run={run}",
               "--layouts", "64"]
        r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
        if r.returncode != 0:
            sys.exit(f"run_transfer.py: {' '.join(cmd)} failed: {r.stderr.strip()}")
        measured = json.loads(r.stdout.strip().splitlines()[-1])
        os.makedirs(os.path.dirname(cache), exist_ok=True)
        with open(cache, "w") as f:
            json.dump(measured, f)
            f.write("\n")
    with open(cache) as f:
        return json.load(f)["mean_b"]


def sweep_kappa(beta, kappa_rule):
    """Kappa for one sweep point: the method's (fixed), or scaled so that the
    encoder's mean bonus times kappa is the Table 1 encoder's (matched): the
    KL to N(0, I) grows as beta falls (mean b 1.6 at 1e-2, 166 at 0 on N6S25),
    and the matched sweep compares where the bonus is, not how large."""
    env, method = BETA_SWEEP["transfer_env"], BETA_SWEEP["method"]
    kappa = METHODS[method][1][env]
    table, encoder = PRETRAINED[method][env], sweep_encoder(beta)
    if kappa_rule == "fixed" or encoder == table:
        return kappa
    return float(f"{kappa * mean_bonus(table) / mean_bonus(encoder):.3g}")


def pretraining_missing(names):
    return [n for n in names if encoder_run(n) is None]


def run_job(root, env, method, seed, scale, overrides, encoder=None, d=None):
    d = d or job_dir(root, env, method, seed)
    if result_dir(d):
        archive_if_missing(d)
        return d, "done before", 0.0
    config, budget, interval = ENVS[env]
    kind, kappas = METHODS[method]
    sets = [f"seed={seed}", f"name=transfer-{env}-{method}-seed{seed}",
            f"method.goal.bonus.kind={kind}", f"method.goal.bonus.kappa={kappas[env]}",
            f"runtime.total_env_steps={max(1, int(budget * scale))}",
            f"evaluation.interval_env_steps={max(1, int(interval * scale))}"]
    sets += overrides
    encoder = encoder or PRETRAINED.get(method, {}).get(env)
    if encoder:
        run = encoder_run(encoder)
        if run is None:
            raise RuntimeError(f"encoder {encoder} is not pretrained: run tools/run_option_results.sh runs/options "
                               f"{encoder} (tools/run_transfer.py does it first for the table's methods)")
        sets.append(f"method.goal.bonus.pretrained_run={run}")
    os.makedirs(d, exist_ok=True)
    with open(rundir.path(d, "cpu"), "w") as f:
        f.write(cpu_model() + "\n")
    cmd = [os.path.join(ROOT, "deploy/launch.sh"), os.path.join(ROOT, config), "--actors", "2", "--run-dir", d,
           "--url", "tcp://127.0.0.1:*"]
    for s in sets:
        cmd += ["--set", s]
    start = time.time()
    with open(rundir.path(d, "launch_log"), "a") as log:
        rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT).returncode
    wall = time.time() - start
    if rc != 0 or not finished(d):
        raise RuntimeError(f"{d} failed (exit {rc}); see {rundir.path(d, 'launch_log')} and {rundir.path(d, 'learner_log')}")
    with open(rundir.path(d, "wall_s"), "w") as f:
        f.write(f"{wall:.1f}\n")
    archive(d)
    return d, "ran", wall


def mean_se(xs):
    if not xs:
        return math.nan, math.nan
    m = sum(xs) / len(xs)
    if len(xs) < 2:
        return m, math.nan
    var = sum((x - m) ** 2 for x in xs) / (len(xs) - 1)
    return m, math.sqrt(var / len(xs))


def final_test_rooms_reached(d, e):
    """Rooms reached by the final parameters on the test layouts: from
    evaluation.json, or for runs that predate the measure from irvic-evaluate
    on the run's last checkpoint (the same evaluation, same seed), cached in
    the run dir."""
    if "rooms_reached" in e["final"]["test"]:
        return e["final"]["test"]["rooms_reached"]
    cache = rundir.path(d, "final_test_rooms_reached")
    if not os.path.exists(cache):
        out = subprocess.run([os.path.join(ROOT, "build/bin/irvic-evaluate"), "--run-dir", d], check=True,
                             capture_output=True, text=True).stdout
        with open(cache, "w") as f:
            f.write(f"{json.loads(out)['rooms_reached']}\n")
    with open(cache) as f:
        return float(f.read())


def collect(root, envs, methods, seeds):
    rows = []
    for env in envs:
        for method in methods:
            for seed in seeds:
                archive_if_missing(job_dir(root, env, method, seed))
                d = result_dir(job_dir(root, env, method, seed))
                if not d:
                    continue
                with open(rundir.path(d, "evaluation_json")) as f:
                    e = json.load(f)
                wall = math.nan
                if rundir.exists(d, "wall_s"):
                    with open(rundir.path(d, "wall_s")) as f:
                        wall = float(f.read())
                best = e.get("best", e["final"])
                hist = validation_successes(d)
                validation = [s for _, s in hist]
                after, dips = dips_after_solving(hist)
                rows.append({"env": env, "method": method, "seed": seed, "env_steps": e["env_steps"],
                             "final_test_success": e["final"]["test"]["success_rate"],
                             "final_test_return": e["final"]["test"]["average_return"],
                             "best_validation_version": best["version"],
                             "best_validation_test_success": best["test"]["success_rate"],
                             "best_validation_test_return": best["test"]["average_return"],
                             "final_test_rooms_reached": final_test_rooms_reached(d, e),
                             "running_best_validation_success": max(validation) if validation else math.nan,
                             "validations_after_solving": after, "dips_after_solving": dips,
                             "learner_elapsed_s": e["elapsed_s"], "wall_s": wall, "cpu": job_cpu(d)})
    return rows


def validation_successes(d):
    """[(env steps, success)] of a job's validation evaluations, in order."""
    out = []
    with open(rundir.path(d, "evaluation_csv")) as f:
        for r in csv.DictReader(f):
            if r["split"] == "validation":
                out.append((int(r["env_steps"]), float(r["success_rate"])))
    return out


def dips_after_solving(hist, solved=0.9, dip=0.8):
    """(validations after the first one >= solved, how many of them fell under dip): collapse after solving."""
    first = next((i for i, (_, v) in enumerate(hist) if v >= solved), None)
    after = [] if first is None else [v for _, v in hist[first + 1:]]
    return len(after), sum(v < dip for v in after)


def cell(rows, env, method, key, scale=100.0, digits=1):
    xs = [scale * r[key] for r in rows if r["env"] == env and r["method"] == method and math.isfinite(r[key])]
    if not xs:
        return "not run"
    m, se = mean_se(xs)
    se_text = f" ± {se:.{digits}f}" if math.isfinite(se) else ""
    return f"{m:.{digits}f}{se_text} (n={len(xs)})"


def write_tables(rows, envs, methods, results, command):
    os.makedirs(results, exist_ok=True)
    with open(os.path.join(results, "table1.csv"), "w", newline="") as f:
        fields = ["env", "method", "seed", "env_steps", "final_test_success", "final_test_return",
                  "best_validation_version", "best_validation_test_success", "best_validation_test_return",
                  "final_test_rooms_reached", "running_best_validation_success", "validations_after_solving",
                  "dips_after_solving", "learner_elapsed_s", "wall_s", "cpu"]
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow(r)
    order = [m for m in ["infobot", "count", "diayn", "random", "heuristic", "irvic", "none"] if m in methods]
    lines = ["# Table 1: transfer success on held-out MultiRoom test layouts", "",
             f"Regenerated by `{command}` from the runs under the run root; "
             "success in % on 256 test episodes (sampled policy), mean ± standard error over seeds, "
             "the paper's number in brackets.", ""]
    for key, title in [("best_validation_test_success", "Parameters chosen on the validation layouts"),
                       ("final_test_success", "Final parameters"),
                       ("running_best_validation_success",
                        "The authors' protocol: running best of validation success (validation layouts, "
                        "transfer_gap.md D7)")]:
        lines += [f"## {title}", "", "| method | " + " | ".join(f"MR-{e.upper()}" for e in envs) + " |",
                  "|---|" + "---|" * len(envs)]
        for m in order:
            cells = []
            for e in envs:
                paper = PAPER.get(m, {}).get(e)
                cells.append(f"{cell(rows, e, m, key)} [{paper if paper is not None else 'n/a'}]")
            lines.append(f"| {LABELS[m]} | " + " | ".join(cells) + " |")
        lines.append("")
    def section(title, text, cell_text):
        """A table with a row per method and a column per env, cell_text(env, method) in each cell."""
        out = [f"## {title}", "", text, "", "| method | " + " | ".join(f"MR-{e.upper()}" for e in envs) + " |",
               "|---|" + "---|" * len(envs)]
        out += [f"| {LABELS[m]} | " + " | ".join(cell_text(e, m) for e in envs) + " |" for m in order]
        return out + [""]

    def collapse(env, method):
        rs = [r for r in rows if r["env"] == env and r["method"] == method]
        if not rs:
            return "not run"
        gap = sum(100 * (r["best_validation_test_success"] - r["final_test_success"]) for r in rs) / len(rs)
        return (f"{gap:+.1f}; {sum(r['dips_after_solving'] for r in rs)} of "
                f"{sum(r['validations_after_solving'] for r in rs)} (n={len(rs)})")

    lines += section("Rooms reached, final parameters",
                     "Mean number of rooms the agent entered per test episode (the start room counts; N of N is "
                     "the goal room): progress where success is 0.",
                     lambda e, m: cell(rows, e, m, "final_test_rooms_reached", scale=1.0, digits=2))
    lines += section("Collapse after solving",
                     "Per cell: the mean over seeds of best-by-validation minus final test success (points), and of "
                     "the validations after a seed's first one at 0.9 or more, how many fell under 0.8.", collapse)
    walls = [r["wall_s"] for r in rows if math.isfinite(r["wall_s"])]
    if walls:
        lines.append(f"{len(rows)} jobs; wall time per job {min(walls):.0f}-{max(walls):.0f} s, "
                     f"{sum(walls) / 60:.1f} min in all (2-core machine, learner + 2 actor processes per job).")
        lines.append("")
    cpus = {}
    for r in rows:
        cpus[r["cpu"]] = cpus.get(r["cpu"], 0) + 1
    lines.append("CPUs the jobs ran on (a seed's result differs between CPUs): " +
                 ", ".join(f"{c} ({n} jobs)" for c, n in sorted(cpus.items())) + ".")
    lines.append("")
    with open(os.path.join(results, "table1.md"), "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {results}/table1.csv and {results}/table1.md")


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


def validation_curve(d):
    hist = validation_successes(d)
    return [h[0] for h in hist], [h[1] for h in hist]


def plot_curves(root, envs, methods, seeds, results):
    plt = pyplot()
    if plt is None:
        return
    os.makedirs(os.path.join(results, "curves"), exist_ok=True)
    for env in envs:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        drawn = False
        for method in methods:
            found = [result_dir(job_dir(root, env, method, s)) for s in seeds]
            curves = [validation_curve(d) for d in found if d]
            if not curves:
                continue
            n = min(len(c[0]) for c in curves)
            xs = curves[0][0][:n]
            stats = [mean_se([c[1][i] for c in curves]) for i in range(n)]
            m = [s[0] for s in stats]
            se = [s[1] if math.isfinite(s[1]) else 0.0 for s in stats]
            ax.plot(xs, m, label=f"{LABELS[method]} ({len(curves)} seeds)")
            ax.fill_between(xs, [a - b for a, b in zip(m, se)], [a + b for a, b in zip(m, se)], alpha=0.2)
            drawn = True
        if not drawn:
            plt.close(fig)
            continue
        ax.set_xlabel("env steps")
        ax.set_ylabel("success (validation layouts, 256 episodes)")
        ax.set_title(f"Transfer to MultiRoom-{env.upper()}: mean ± standard error over seeds")
        ax.legend(fontsize=8)
        path = os.path.join(results, "curves", f"{env}.png")
        fig.savefig(path, dpi=110, bbox_inches="tight")
        plt.close(fig)
        print(f"wrote {path}")


def sweep_point(d):
    """(final validation success, test success of the best-by-validation parameters) of a finished job."""
    with open(rundir.path(d, "evaluation_json")) as f:
        e = json.load(f)
    return validation_successes(d)[-1][1], e.get("best", e["final"])["test"]["success_rate"]


def sweep_runs_known(root, kappa_rule, csv_path):
    """The betas that have a sweep run dir of this kappa rule (in the run root
    or its archive) or were in the sweep's last report (beta 1e-2's point is
    Table 1's cell, not a sweep dir), and the most seeds any of them has, so
    that a run naming only some betas or fewer seeds still reports them all."""
    betas, most_seeds = set(), 0
    if os.path.exists(csv_path):
        with open(csv_path, newline="") as f:
            for row in csv.DictReader(f):
                betas.add(row["beta"])
                most_seeds = max(most_seeds, int(row["seeds"]))
    runs = sweep_root(root, kappa_rule)
    for top in (runs, archive_dir(runs)):
        if not top or not os.path.isdir(top):
            continue
        for b in os.listdir(top):
            if not b.startswith("b"):
                continue
            betas.add(b[1:])
            most_seeds = max([most_seeds] + [int(s[5:]) for s in os.listdir(os.path.join(top, b))
                                             if s.startswith("seed-") and s[5:].isdigit()])
    return betas, most_seeds


def write_beta_sweep(root, betas, seeds, overrides, kappa_rule, results, command):
    stem = "beta_sweep" if kappa_rule == "fixed" else "beta_sweep_matched_bonus"
    known_betas, most_seeds = sweep_runs_known(root, kappa_rule, os.path.join(results, f"{stem}.csv"))
    betas = sorted(set(betas) | known_betas, key=float)
    seeds = list(range(1, max([most_seeds] + seeds) + 1))
    print(f"beta sweep ({kappa_rule} kappa): betas {', '.join(betas)}, seeds 1-{seeds[-1]}")
    points = []
    for beta in betas:
        done = [d for d in (result_dir(sweep_dir(root, beta, s, overrides, kappa_rule)) for s in seeds) if d]
        vals = [sweep_point(d) for d in done]
        points.append((beta, sweep_kappa(beta, kappa_rule), [v[0] for v in vals], [v[1] for v in vals]))
    os.makedirs(results, exist_ok=True)
    with open(os.path.join(results, f"{stem}.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["beta", "kappa", "seeds", "final_validation_success_mean", "final_validation_success_se",
                    "best_by_validation_test_success_mean", "best_by_validation_test_success_se"])
        for beta, kappa, succ, ret in points:
            w.writerow([beta, kappa, len(succ), *mean_se(succ), *mean_se(ret)])
    print(f"wrote {results}/{stem}.csv")
    finished_points = [(b, v) for b, _, v, _ in points if v]
    if finished_points:
        picked = max(finished_points, key=lambda p: mean_se(p[1])[0])
        print(f"beta picked on validation (final validation success): {picked[0]}")
    plt = pyplot()
    if plt is None:
        return
    drawn = [(b, k, r) for b, k, _, r in points if r]
    if not drawn:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    stats = [mean_se(r) for _, _, r in drawn]
    ax.errorbar(range(len(drawn)), [m for m, _ in stats], yerr=[se if math.isfinite(se) else 0.0 for _, se in stats],
                marker="o", capsize=4)
    ax.set_xticks(range(len(drawn)))
    ax.set_xticklabels([f"{b}\nkappa {k:g}\n(n={len(r)})" for b, k, r in drawn])
    ax.set_xlabel("beta of the N2-S10 IR-VIC encoder (0: VIC)")
    ax.set_ylabel("test success, best-by-validation parameters")
    ax.set_title("IR-VIC bonus on MultiRoom-N6-S25: beta sweep, " +
                 ("one kappa" if kappa_rule == "fixed" else "kappa matching the mean bonus"))
    path = os.path.join(results, f"{stem}.png")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path} ({command})")


def cpu_times():
    """(busy, total) jiffies over all cores since boot (/proc/stat)."""
    with open("/proc/stat") as f:
        fields = [int(x) for x in f.readline().split()[1:]]
    idle = fields[3] + fields[4]  # idle + iowait
    return sum(fields) - idle, sum(fields)


def utilization(since):
    busy, total = cpu_times()
    return (busy - since[0]) / max(1, total - since[1])


def job_env_steps(job):
    """The env steps a run_job tuple asks for (root, env, method, seed, scale, ...)."""
    _, env, _, _, scale = job[:5]
    return max(1, int(ENVS[env][1] * scale))


def run_all(jobs, a):
    """Runs the jobs a.jobs at a time, printing each as it finishes with the
    study's ETA (the env steps left at the rate the jobs ran so far) and the
    cores' utilization since the start (all processes on the machine)."""
    started, cpu_at_start = time.time(), cpu_times()
    left = sum(job_env_steps(j) for j in jobs)
    ran_steps = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        futures = {pool.submit(run_job, *job): job for job in jobs}
        for i, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            d, what, wall = fut.result()
            steps = job_env_steps(futures[fut])
            left -= steps
            ran_steps += steps if what == "ran" else 0
            elapsed = time.time() - started
            eta = f", ETA {left * elapsed / ran_steps / 60:.0f} min" if ran_steps and left else ""
            print(f"[{i}/{len(jobs)}] {os.path.relpath(d, ROOT)}: {what}" + (f" in {wall:.0f} s" if wall else "") +
                  f"; cores {100 * utilization(cpu_at_start):.0f}% busy{eta}", flush=True)
    print(f"all jobs finished in {(time.time() - started) / 60:.1f} min, the {os.cpu_count()} cores "
          f"{100 * utilization(cpu_at_start):.0f}% busy")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--envs", default=",".join(ENVS))
    p.add_argument("--methods", default=",".join(METHODS))
    p.add_argument("--seeds", type=int, default=SEEDS, help=f"seeds 1..N (default: the manifest's {SEEDS})")
    p.add_argument("--scale", type=float, default=1.0, help="multiplies step budgets and validation intervals")
    p.add_argument("--jobs", type=int, default=2,
                   help="jobs at once (each is a learner and 2 actors); on 2 cores two N6S25 jobs at once took "
                        "339-343 s each against 235 s alone, 1.4x the throughput")
    p.add_argument("--root", default=None, help="run root (default runs/transfer, or runs/transfer-scale-S)")
    p.add_argument("--results", default=None,
                   help="where tables and plots go (default: results/ for runs/transfer, else <root>/results, "
                        "so a probe never overwrites the committed table)")
    p.add_argument("--report-only", action="store_true")
    p.add_argument("--beta-sweep", default=None, metavar="BETAS",
                   help="instead of the table: IR-VIC on N6S25 with an N2S10 encoder per beta, e.g. 0,1e-6,1e-4,1e-2; "
                        "writes <results>/beta_sweep.csv and .png with every beta and seed that has finished jobs or was "
                        "in the last report")
    p.add_argument("--sweep-kappa", choices=("fixed", "matched"), default="fixed",
                   help="the beta sweep's kappa: the method's for every beta (fixed), or scaled per encoder so its "
                        "mean N6S25 bonus (irvic-bonus-map) is the Table 1 encoder's (matched); "
                        "writes beta_sweep.* or beta_sweep_matched_bonus.*")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="config override for every job (repeatable; use a separate --root for such runs)")
    a = p.parse_args()
    envs = [e for e in a.envs.split(",") if e]
    methods = [m for m in a.methods.split(",") if m]
    for e in envs:
        if e not in ENVS:
            sys.exit(f"run_transfer.py: unknown env {e} (use {', '.join(ENVS)})")
    for m in methods:
        if m not in METHODS:
            sys.exit(f"run_transfer.py: unknown method {m} (use {', '.join(METHODS)})")
    root = a.root or ("runs/transfer" if a.scale == 1.0 else f"runs/transfer-scale-{a.scale:g}")
    root = os.path.join(ROOT, root) if not os.path.isabs(root) else root
    canonical_root = os.path.join(ROOT, "runs/transfer")
    results = a.results or ("results" if os.path.normpath(root) == canonical_root else os.path.join(root, "results"))
    results = os.path.join(ROOT, results) if not os.path.isabs(results) else results
    seeds = list(range(1, a.seeds + 1))
    command = "tools/run_transfer.py " + " ".join(sys.argv[1:])

    if a.beta_sweep is not None:
        if BETA_SWEEP is None:
            sys.exit(f"run_transfer.py: {EXPERIMENT} has no beta_sweep")
        betas = [b for b in a.beta_sweep.split(",") if b]
        for b in betas:
            try:
                float(b)
            except ValueError:
                sys.exit(f"run_transfer.py: --beta-sweep takes numbers, got {b!r}")
        if not a.report_only:
            pretrain([sweep_encoder(b) for b in betas])
            run_all([(root, BETA_SWEEP["transfer_env"], BETA_SWEEP["method"], s, a.scale,
                      a.set + [f"method.goal.bonus.kappa={sweep_kappa(b, a.sweep_kappa)}"],
                      sweep_encoder(b), sweep_dir(root, b, s, a.set, a.sweep_kappa))
                     for b in betas for s in seeds], a)
        write_beta_sweep(root, betas, seeds, a.set, a.sweep_kappa, results, command)
        return
    if not a.report_only:
        ensure_pretrained(methods, envs)
        run_all([(root, e, m, s, a.scale, a.set) for e in envs for m in methods for s in seeds], a)
    rows = collect(root, envs, methods, seeds)
    write_tables(rows, envs, methods, results, command)
    plot_curves(root, envs, methods, seeds, results)


if __name__ == "__main__":
    main()
