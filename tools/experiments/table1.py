"""Table 1: every method's bonus on every transfer env over seeds 1..N, at
the manifest's budgets, kappas and encoders; writes <results>/table1.md and
.csv and the validation curves <results>/curves/<env>.png."""
import csv
import json
import math
import os
import subprocess

from experiments import jobs, significance
from experiments.common import (StudyError, at_root, irvic_tool, mean_se, parse_seeds, pyplot, rundir, run_all,
                                seeds_text)
from experiments.transfer import Transfer, freeze_commit, job_dir

# The rows' order in the tables.
ORDER = ["infobot", "count", "diayn", "random", "heuristic", "irvic", "none"]


def final_test_rooms_reached(d, e):
    """Rooms reached by the final parameters on the test layouts: from
    evaluation.json, or for runs that predate the measure from irvic-evaluate
    on the run's last checkpoint (the same evaluation, same seed), cached in
    the run dir."""
    if "rooms_reached" in e["final"]["test"]:
        return e["final"]["test"]["rooms_reached"]
    cache = rundir.path(d, "final_test_rooms_reached")
    if not os.path.exists(cache):
        out = subprocess.run([irvic_tool("irvic-evaluate"), "--run-dir", d], check=True,
                             capture_output=True, text=True).stdout
        with open(cache, "w") as f:
            f.write(f"{json.loads(out)['rooms_reached']}\n")
    with open(cache) as f:
        return float(f.read())


def held_out(d):
    """(the final parameters' success on the layouts drawn after the freeze, the
    freeze commit they derive from), (nan, "") where not scored."""
    if not rundir.exists(d, "held_out_json"):
        return math.nan, ""
    with open(rundir.path(d, "held_out_json")) as f:
        scored = json.load(f)
    return scored["success_rate"], scored.get("freeze_commit", "")


def collect(root, envs, methods, seeds):
    """One row per finished job of these cells (in the run root or its archive)."""
    rows = []
    for env in envs:
        for method in methods:
            for seed in seeds:
                jobs.archive_if_missing(job_dir(root, env, method, seed))
                d = jobs.result_dir(job_dir(root, env, method, seed))
                if not d:
                    continue
                e = jobs.evaluation(d)
                wall = jobs.wall_s(d)
                best = e.get("best", e["final"])
                hist = jobs.validation_successes(d)
                validation = [s for _, s in hist]
                after, dips = jobs.dips_after_solving(hist)
                rows.append({"env": env, "method": method, "seed": seed, "env_steps": e["env_steps"],
                             "best_rule": e.get("best", {}).get("rule", "validation return"),
                             "final_test_success": e["final"]["test"]["success_rate"],
                             "final_test_return": e["final"]["test"]["average_return"],
                             "best_validation_version": best["version"],
                             "best_validation_test_success": best["test"]["success_rate"],
                             "best_validation_test_return": best["test"]["average_return"],
                             "final_test_rooms_reached": final_test_rooms_reached(d, e),
                             "running_best_validation_success": max(validation) if validation else math.nan,
                             "validations_after_solving": after, "dips_after_solving": dips,
                             "validation_success_mean": (sum(validation) / len(validation) if validation
                                                         else math.nan),
                             "learner_elapsed_s": e["elapsed_s"], "wall_s": wall, "cpu": jobs.job_cpu(d),
                             "commit": jobs.job_commit(d), "resumes": jobs.resumes(d),
                             **dict(zip(("held_out_test_success", "freeze_commit"), held_out(d)))})
    return rows


def cell(rows, env, method, key, scale=100.0, digits=1):
    xs = [scale * r[key] for r in rows if r["env"] == env and r["method"] == method and math.isfinite(r[key])]
    if not xs:
        return "not run"
    m, se = mean_se(xs)
    se_text = f" ± {se:.{digits}f}" if math.isfinite(se) else ""
    return f"{m:.{digits}f}{se_text} (n={len(xs)})"


def values(rows, env, method, key, scale=100.0):
    return [scale * r[key] for r in rows if r["env"] == env and r["method"] == method and math.isfinite(r[key])]


def interval_cell(xs, level):
    """A success cell (%) as mean ± s.e. [interval cut at 0 and 100, where a
    rate can be]; all seeds equal: the value, not an interval."""
    if not xs:
        return "not run"
    if len(set(xs)) == 1:
        return f"{xs[0]:.1f} on all {len(xs)} seeds"
    m, se, low, high = significance.mean_interval(xs, level)
    return f"{m:.1f} ± {se:.1f} [{max(low, 0.0):.1f}, {min(high, 100.0):.1f}] (n={len(xs)})"


# The metrics Table 1's tests compare (TransferStatistics in proto/irvic/experiment.proto).
TESTED = [("best_validation_test_success", "primary: best-by-validation test success (%)"),
          ("validation_success_mean", "secondary: mean validation success over training (%)")]


def statistics_lines(transfer, rows, envs, order, heading="##"):
    """The manifest's tests fixed in advance: every cell's interval, then on its
    env its method against each other one, Welch with Holm's correction."""
    spec = transfer.manifest.get("statistics")
    if not spec:
        return []
    level, alpha, env, ref = float(spec["level"]), float(spec["alpha"]), spec["env"], spec["method"]
    lines = [f"{heading} Intervals and tests (fixed in configs/experiments/paper.pbtxt before the confirmatory run)", "",
             f"Best-by-validation test success (%) per cell: mean ± standard error [Student-t {level:.0%} interval, "
             "cut at 0 and 100].",
             "", "| method | " + " | ".join(f"MR-{e.upper()}" for e in envs) + " |", "|---|" + "---|" * len(envs)]
    for m in order:
        lines.append(f"| {transfer.labels[m]} | " +
                     " | ".join(interval_cell(values(rows, e, m, "best_validation_test_success"), level) for e in envs)
                     + " |")
    lines.append("")
    others = [m for m in order if m != ref and m not in transfer.supplementary]
    for key, title in TESTED if env in envs else []:
        ref_xs = values(rows, env, ref, key)
        tests = []
        for m in others:
            xs = values(rows, env, m, key)
            tests.append(significance.welch(ref_xs, xs) if len(ref_xs) >= 2 and len(xs) >= 2 else
                         (math.nan, math.nan, math.nan))
        adjusted = significance.holm([p for _, _, p in tests])
        lines += [f"MR-{env.upper()}, {title}: {transfer.labels[ref]} against each other method, Welch's t-test, "
                  f"Holm's correction over the {len(others)} pairs (family-wise alpha {alpha:g}).", "",
                  f"| against | {transfer.labels[ref]} | other | difference | t | df | p | Holm p | at alpha {alpha:g} |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for m, (t, df, p), q in zip(others, tests, adjusted):
            xs = values(rows, env, m, key)
            if not xs or not ref_xs:
                lines.append(f"| {transfer.labels[m]} | | not run | | | | | | |")
                continue
            diff = sum(ref_xs) / len(ref_xs) - sum(xs) / len(xs)
            verdict = "n/a" if math.isnan(q) else ("differs" if q < alpha else "not shown to differ")
            lines.append(f"| {transfer.labels[m]} | {sum(ref_xs) / len(ref_xs):.1f} | {sum(xs) / len(xs):.1f} | "
                         f"{diff:+.1f} | {t:.2f} | {df:.1f} | {p:.3g} | {q:.3g} | {verdict} |")
        lines.append("")
    mixed = sorted({(r["env"], r["method"]) for r in rows} - {
        (e, m) for e in envs for m in order
        if len({r["cpu"] for r in rows if r["env"] == e and r["method"] == m}) <= 1})
    if mixed:
        lines += ["Cells whose jobs ran on more than one CPU model (or where one is not recorded): " +
                  ", ".join(f"{e}/{m}" for e, m in mixed) + ".", ""]
    return lines


CSV_FIELDS = ["env", "method", "seed", "env_steps", "final_test_success", "final_test_return",
              "best_validation_version", "best_validation_test_success", "best_validation_test_return",
              "final_test_rooms_reached", "running_best_validation_success", "validations_after_solving",
              "dips_after_solving", "learner_elapsed_s", "wall_s", "cpu", "best_rule", "validation_success_mean",
              "commit", "resumes", "held_out_test_success", "freeze_commit"]


def table_lines(transfer, rows, envs, order, heading):
    """One set of seeds' tables, each a `heading` section: the cells, the
    collapse, the fixed tests, how the best parameters were chosen, resumes,
    wall time and CPUs."""
    lines = []
    held_out = [("held_out_test_success", "Final parameters on layouts drawn after the freeze (held out)")]
    for key, title in [("best_validation_test_success", "Parameters chosen on the validation layouts"),
                       ("final_test_success", "Final parameters"),
                       *(held_out if any(math.isfinite(r["held_out_test_success"]) for r in rows) else []),
                       ("running_best_validation_success",
                        "The authors' protocol: running best of validation success (validation layouts, "
                        "transfer_gap.md D7)")]:
        lines += [f"{heading} {title}", "", "| method | " + " | ".join(f"MR-{e.upper()}" for e in envs) + " |",
                  "|---|" + "---|" * len(envs)]
        for m in order:
            cells = []
            for e in envs:
                paper = transfer.paper.get(m, {}).get(e)
                cells.append(f"{cell(rows, e, m, key)} [{paper if paper is not None else 'n/a'}]")
            lines.append(f"| {transfer.labels[m]} | " + " | ".join(cells) + " |")
        lines.append("")

    def section(title, text, cell_text):
        """A table with a row per method and a column per env, cell_text(env, method) in each cell."""
        out = [f"{heading} {title}", "", text, "", "| method | " + " | ".join(f"MR-{e.upper()}" for e in envs) + " |",
               "|---|" + "---|" * len(envs)]
        out += [f"| {transfer.labels[m]} | " + " | ".join(cell_text(e, m) for e in envs) + " |" for m in order]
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
    lines += statistics_lines(transfer, rows, envs, order, heading)
    rules = sorted({r["best_rule"] for r in rows})
    lines += ["Best-by-validation parameters chosen by " + "; ".join(
        f"{rule} ({sum(r['best_rule'] == rule for r in rows)} jobs)" for rule in rules) +
        " (docs/transfer.md). Resumed jobs: " +
        (", ".join(f"{r['env']}/{r['method']}/seed-{r['seed']} ({r['resumes']})" for r in rows
                   if r["resumes"] not in ("none", "not recorded")) or "none seen") + ".", ""]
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
    return lines + [""]


def write_tables(transfer, parts, envs, methods, results, command):
    """table1.csv (every row, with the part it belongs to) and table1.md: per
    part (title, text, rows) its tables; one part: its tables at the top level."""
    os.makedirs(results, exist_ok=True)
    with open(os.path.join(results, "table1.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS + (["part"] if len(parts) > 1 else []))
        w.writeheader()
        for title, _, rows in parts:
            for r in rows:
                w.writerow({**r, **({"part": title} if len(parts) > 1 else {})})
    ran = {r["method"] for _, _, rows in parts for r in rows}
    order = [m for m in ORDER if m in methods] + [m for m in methods if m not in ORDER and m in ran]  # the paper's first
    lines = ["# Table 1: transfer success on held-out MultiRoom test layouts", "",
             f"Regenerated by `{command}` from the runs under the run root; "
             "success in % on 256 test episodes (sampled policy), mean ± standard error over seeds, "
             "the paper's number in brackets.", ""]
    for title, text, rows in parts:
        if len(parts) > 1:
            lines += [f"## {title}", "", text, ""]
        lines += table_lines(transfer, rows, envs, order, "###" if len(parts) > 1 else "##")
    with open(os.path.join(results, "table1.md"), "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {results}/table1.csv and {results}/table1.md")


def validation_curve(d):
    """(env steps, validation success) of a job."""
    hist = jobs.validation_successes(d)
    return [h[0] for h in hist], [h[1] for h in hist]


def test_curve(d):
    """(env steps, average test return) of each validation's parameters (test_curve.json), None if not scored."""
    if not rundir.exists(d, "test_curve_json"):
        return None
    with open(rundir.path(d, "test_curve_json")) as f:
        points = [json.loads(line) for line in f if line.strip()]
    return [p["env_steps"] for p in points], [p["average_return"] for p in points]


# The figures per env: (file under results/, curve of a job, y label, title).
FIGURES = [("curves/{env}.png", validation_curve, "success (validation layouts, 256 episodes)",
            "Transfer to MultiRoom-{ENV}: mean ± standard error over seeds {SEEDS}"),
           ("figure3_{env}.png", test_curve, "average return (test layouts, 256 episodes)",
            "Figure 3, MultiRoom-{ENV}: test return over training, mean ± s.e. over seeds {SEEDS}")]


def plot_curves(transfer, root, envs, methods, seeds, results):
    """Each figure of FIGURES for each env with curves: per method the mean over seeds with a s.e. band."""
    plt = pyplot()
    if plt is None:
        return
    os.makedirs(os.path.join(results, "curves"), exist_ok=True)
    for env in envs:
        for file, curve_of, ylabel, title in FIGURES:
            fig, ax = plt.subplots(figsize=(7, 4.5))
            drawn = False
            for method in methods:
                found = [jobs.result_dir(job_dir(root, env, method, s)) for s in seeds]
                curves = [c for c in (curve_of(d) for d in found if d) if c and c[0]]
                if not curves:
                    continue
                n = min(len(c[0]) for c in curves)
                xs = curves[0][0][:n]
                stats = [mean_se([c[1][i] for c in curves]) for i in range(n)]
                m = [st[0] for st in stats]
                se = [st[1] if math.isfinite(st[1]) else 0.0 for st in stats]
                ax.plot(xs, m, label=f"{transfer.labels[method]} ({len(curves)} seeds)")
                ax.fill_between(xs, [a - b for a, b in zip(m, se)], [a + b for a, b in zip(m, se)], alpha=0.2)
                drawn = True
            if not drawn:
                plt.close(fig)
                continue
            ax.set_xlabel("env steps")
            ax.set_ylabel(ylabel)
            ax.set_title(title.format(ENV=env.upper(), SEEDS=seeds_text(seeds)))
            ax.legend(fontsize=8)
            path = os.path.join(results, file.format(env=env))
            fig.savefig(path, dpi=110, bbox_inches="tight")
            plt.close(fig)
            print(f"wrote {path}")


def add_arguments(p, confirmatory=True):
    """Table 1's options (confirmatory=False: those the beta sweep shares)."""
    p.add_argument("--envs", default=None, help="comma-separated transfer env keys (default: the manifest's)")
    p.add_argument("--methods", default=None, help="comma-separated method keys (default: the manifest's)")
    p.add_argument("--seeds", default=None,
                   help="N for seeds 1..N, FIRST-LAST, or a list like 201,203 (default: 1..the manifest's seeds)")
    p.add_argument("--scale", type=float, default=1.0, help="multiplies step budgets and validation intervals")
    p.add_argument("--jobs", type=int, default=2,
                   help="jobs at once (each is a learner and 2 actors); on 2 cores two N6S25 jobs at once took "
                        "339-343 s each against 235 s alone, 1.4x the throughput")
    p.add_argument("--root", default=None, help="run root (default runs/transfer, or runs/transfer-scale-S)")
    p.add_argument("--results", default=None,
                   help="where tables and plots go (default: results/ for runs/transfer, else <root>/results, "
                        "so a probe never overwrites the committed table)")
    p.add_argument("--report-only", action="store_true", help="the tables and plots from finished jobs only")
    if confirmatory:
        p.add_argument("--confirmatory", action="store_true",
                       help="run the manifest's confirmatory_seed (once, after the freeze); the report shows that "
                            "table above the exploratory one")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="config override for every job (repeatable; use a separate --root for such runs)")


def roots(a):
    """(run root, results dir) of a transfer study's arguments."""
    root = at_root(a.root or ("runs/transfer" if a.scale == 1.0 else f"runs/transfer-scale-{a.scale:g}"))
    canonical = at_root("runs/transfer")
    results = a.results or ("results" if os.path.normpath(root) == canonical else os.path.join(root, "results"))
    return root, at_root(results)


def main(a):
    transfer = Transfer(a.manifest or "configs/experiments/paper.pbtxt")
    envs = [e for e in (a.envs or ",".join(transfer.envs)).split(",") if e]
    methods = [m for m in (a.methods or ",".join(transfer.methods)).split(",") if m]
    transfer.check(envs, methods)
    root, results = roots(a)
    exploratory, confirmatory = list(range(1, transfer.seeds + 1)), transfer.manifest.get("confirmatory_seed", [])
    if a.confirmatory and a.seeds:
        raise StudyError("--confirmatory runs the manifest's confirmatory_seed: give it or --seeds, not both")
    if a.confirmatory and not confirmatory:
        raise StudyError(f"{transfer.manifest_path} has no confirmatory_seed")
    seeds = confirmatory if a.confirmatory else parse_seeds(a.seeds, transfer.seeds)
    if a.confirmatory and not a.report_only:
        check_one_freeze(scored_freezes(root, envs, methods, seeds), freeze_commit(transfer.manifest_path))
    if not a.report_only:
        transfer.ensure_encoders(methods, envs)
        run_all([transfer.job(job_dir(root, e, m, s), e, m, s, a.scale, a.set)
                 for e in envs for m in methods if transfer.runs_on(m, e) for s in seeds], a.jobs)
    if a.seeds:  # what was asked for, alone
        parts = [(f"Seeds {', '.join(map(str, seeds))}", "", collect(root, envs, methods, seeds))]
    else:
        parts = [(f"Exploratory: seeds {seeds_text(exploratory)}", EXPLORATORY,
                  collect(root, envs, methods, exploratory))]
        confirmed = collect(root, envs, methods, confirmatory) if confirmatory else []
        if confirmed:
            parts.insert(0, (f"Confirmatory: seeds {seeds_text(confirmatory)}",
                             confirmatory_text(confirmed), confirmed))
    write_tables(transfer, parts, envs, methods, results, a.command)
    headline_seeds = sorted({r["seed"] for r in parts[0][2]}) or seeds  # the curves are of the table on top
    plot_curves(transfer, root, envs, methods, headline_seeds, results)
    if a.report_only and results == at_root("results") and not (a.envs or a.methods or a.seeds):
        for earlier in transfer.manifest.get("earlier_table1", []):
            report_earlier(transfer, earlier, methods, exploratory, a.command)


EXPLORATORY = ("The table the choices were made on: kappas, the entropy loss, the encoders and the authors' "
               "settings were picked partly on these seeds' test numbers (results/log.md), so it is not evidence "
               "for them.")


def scored_freezes(root, envs, methods, seeds):
    """The freeze commits that these cells' finished jobs were scored under (from held_out.json alone)."""
    dirs = (jobs.result_dir(job_dir(root, e, m, s)) for e in envs for m in methods for s in seeds)
    return [held_out(d)[1] for d in dirs if d]


def check_one_freeze(freezes, commit):
    """Refuses to go on with a confirmatory run whose finished jobs were scored
    under another freeze: the manifest changed after the run started, so its
    cells would mix manifests and held-out layouts."""
    others = sorted({c for c in freezes if c and c != commit})
    if others:
        raise StudyError(f"the confirmatory run started under the manifest of {', '.join(c[:10] for c in others)} "
                         f"but it was last changed in {commit[:10]}: go on from a checkout of that commit's "
                         "manifest (git worktree add), or start a new round on new seeds")


def confirmatory_text(rows):
    """What the confirmatory part rests on: the freeze and code commits its jobs name."""
    freezes = sorted({r["freeze_commit"] for r in rows if r["freeze_commit"]})
    commits = sorted({c for r in rows for c in r["commit"].split(";")})
    return ("Run once after the freeze, on seeds never tuned on, nothing changed after seeing a number. Manifest "
            f"frozen at {', '.join(c[:10] for c in freezes) or 'an unrecorded commit'} (the held-out layouts derive "
            f"from it); code at {', '.join(c[:10] for c in commits)}.")


def report_earlier(transfer, earlier, methods, seeds, command):
    """An earlier setup's Table 1 (the manifest's earlier_table1) in results/NAME
    from its archived jobs, each of which ran under its own kept config."""
    name, envs = earlier["name"], earlier["env"]
    root, results = at_root(os.path.join("runs", name)), at_root(os.path.join("results", name))
    rows = collect(root, envs, methods, seeds)
    if not rows:
        raise StudyError(f"earlier_table1 '{name}': no finished job under results/jobs/{name}")
    write_tables(transfer, [(name, "", rows)], envs, methods, results, command)
    plot_curves(transfer, root, envs, methods, seeds, results)
