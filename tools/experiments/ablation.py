"""The ablation of the transfer setup, ours against the authors'
(shared/design/transfer_gap.md; configs/experiments/ablation.pbtxt): one row
per difference on its own, one per cumulative step, the authors' setup and
the authors' but one, each a set of transfer jobs. --set with --tag T runs
a variant of each row as row "ROW+T" (its overrides kept in the row's
sets.txt). Writes <results>/<env>-<method>.md and .csv: per row, test success
of the best-by-validation and of the final parameters, the running best of
validation success (the authors' protocol, transfer_gap.md D7), rooms
reached, wall time; with --plot the validation curves of every seed."""
import csv
import math
import os

from experiments import jobs
from experiments.common import StudyError, at_root, mean_se, parse_seeds, pyplot, run_all
from experiments.transfer import Transfer

MANIFEST = "configs/experiments/ablation.pbtxt"


class Ablation:
    def __init__(self, transfer):
        if "ablation" not in transfer.manifest:
            raise StudyError(f"{transfer.manifest_path} has no ablation")
        self.spec = transfer.manifest["ablation"]
        self.differences = {d["key"]: d for d in self.spec["difference"]}
        self.order = [d["key"] for d in self.spec["difference"]]  # transfer_gap.md's ranking

    def rows(self):
        """name -> (description, set of differences taken from the authors)."""
        d, order = self.differences, self.order
        r = {"ours": ("our setup before the ablation (every difference ours)", set())}
        for k in order:
            r[f"only-{k}"] = (f"ours + {k} ({d[k]['what']})", {k})
        for i in range(1, len(order) + 1):
            r[f"upto-{order[i - 1]}"] = ("ours + " + " + ".join(order[:i]), set(order[:i]))
        r["authors"] = ("the authors' setup (every difference theirs)", set(order))
        for k in order:
            r[f"authors-minus-{k}"] = (f"the authors' setup but {k} ours: {d[k]['ours_what']}", set(order) - {k})
        return r

    def settings(self, env, taken):
        """Every difference's overrides on env: the authors' side for those taken, ours for the rest."""
        out = []
        for k in self.order:
            side = self.differences[k]["theirs" if k in taken else "ours"]
            general = [o for o in side if not o.get("env")]
            chosen = next((o for o in side if o.get("env") == env), general[0] if general else {})
            out += chosen.get("set", [])
        return out


def describe(name, described, root, env, method):
    """What a row is, a variant row ("ROW+TAG") included."""
    base, _, tag = name.partition("+")
    if not tag:
        return described[base][0]
    sets = [tag]
    for d in jobs.listed_dirs(os.path.join(root, env, method, name)):
        if os.path.exists(os.path.join(d, "sets.txt")):
            sets = open(os.path.join(d, "sets.txt")).read().split()
    return f"{described[base][0]}, with {' '.join(sets)}"


def job(root, env, method, row, seed):
    return os.path.join(root, env, method, row, f"seed-{seed}")


def collect(root, env, method, names, seeds):
    out = []
    for row in names:
        for s in seeds:
            jobs.archive_if_missing(job(root, env, method, row, s))
            d = jobs.result_dir(job(root, env, method, row, s))
            if not d:
                continue
            e = jobs.evaluation(d)
            best = e.get("best", e["final"])
            hist = jobs.validation_successes(d)
            after, dips = jobs.dips_after_solving(hist)
            wall = jobs.wall_s(d)
            out.append({"row": row, "seed": s,
                        "best_validation_test_success": best["test"]["success_rate"],
                        "final_test_success": e["final"]["test"]["success_rate"],
                        "running_best_validation_success": max((v for _, v in hist), default=math.nan),
                        "final_test_rooms_reached": e["final"]["test"].get("rooms_reached", math.nan),
                        "first_validation_ge_half_steps": next((st for st, v in hist if v >= 0.5), ""),
                        "validations_after_solving": after, "dips_after_solving": dips,
                        "wall_s": wall})
    return out


def fmt(xs, scale=100.0, digits=1):
    xs = [scale * x for x in xs if not (isinstance(x, float) and math.isnan(x))]
    if not xs:
        return "-"
    m, se = mean_se(xs)
    return f"{m:.{digits}f}" + (f" ± {se:.{digits}f}" if math.isfinite(se) else "") + f" (n={len(xs)})"


def write(ablation, label, results, root, env, method, table, names, command):
    os.makedirs(results, exist_ok=True)
    base = os.path.join(results, f"{env}-{method}")
    fields = ["row", "seed", "best_validation_test_success", "final_test_success", "running_best_validation_success",
              "final_test_rooms_reached", "first_validation_ge_half_steps", "validations_after_solving",
              "dips_after_solving", "wall_s"]
    with open(base + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in table:
            w.writerow(r)
    described = ablation.rows()
    lines = [f"# Ablation: transfer to MultiRoom-{env.upper()}, {label} bonus", "",
             f"Regenerated by `{command}`. Success in % (mean ± standard error over seeds): test success "
             "(256 test layouts) of the best-by-validation and of the final parameters; the running best of "
             "validation success (the authors' protocol); rooms reached by the final parameters; dips: of the "
             "validations after the first one at 0.9 or more (all seeds), how many fell under 0.8.", "",
             "| row | what | test, best by validation | test, final | running best of validation | rooms reached | "
             "validation >= 0.5 first at (env steps, per seed) | dips after solving | wall per job |",
             "|---|---|---|---|---|---|---|---|---|"]
    for row in names:
        rs = [r for r in table if r["row"] == row]
        if not rs:
            continue
        walls = [r["wall_s"] for r in rs if math.isfinite(r["wall_s"])]
        firsts = ", ".join(str(r["first_validation_ge_half_steps"]) or "never" for r in rs)
        lines.append(f"| `{row}` | {describe(row, described, root, env, method)} | {fmt([r['best_validation_test_success'] for r in rs])} | "
                     f"{fmt([r['final_test_success'] for r in rs])} | "
                     f"{fmt([r['running_best_validation_success'] for r in rs])} | "
                     f"{fmt([r['final_test_rooms_reached'] for r in rs], 1.0, 2)} | {firsts} | "
                     f"{sum(r['dips_after_solving'] for r in rs)} of {sum(r['validations_after_solving'] for r in rs)} | "
                     + (f"{min(walls) / 60:.0f}-{max(walls) / 60:.0f} min" if walls else "-") + " |")
    lines.append("")
    with open(base + ".md", "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {base}.md and {base}.csv")


def plot(label, results, root, env, method, names):
    """Validation success vs env steps, one thin line per seed, one colour per row."""
    plt = pyplot()
    if plt is None:
        return
    fig, ax = plt.subplots(figsize=(8, 4.8))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, row in enumerate(names):
        base = os.path.join(root, env, method, row)
        found = [jobs.result_dir(os.path.join(base, s)) for s in jobs.entries(base) if s.startswith("seed-")]
        found = [d for d in found if d]
        for j, d in enumerate(found):
            hist = jobs.validation_successes(d)
            ax.plot([h[0] for h in hist], [h[1] for h in hist], color=colours[i % len(colours)], lw=1, alpha=0.8,
                    label=f"{row} ({len(found)} seeds)" if j == 0 else None)
    ax.set_xlabel("env steps")
    ax.set_ylabel("validation success (256 episodes)")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title(f"MultiRoom-{env.upper()}, {label} bonus: every seed")
    ax.legend(fontsize=8)
    path = os.path.join(results, f"{env}-{method}-curves.png")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")


def add_arguments(p):
    p.add_argument("--env", default=None, help="the transfer env (default: the manifest's)")
    p.add_argument("--method", default=None, help="the bonus (default: the manifest's)")
    p.add_argument("--rows", default="ours,authors",
                   help="comma-separated row names (--list shows them) or groups: all, single, cumulative, "
                        "leave-one-out")
    p.add_argument("--seeds", default=None,
                   help="N for seeds 1..N, FIRST-LAST, or a list like 4,5 (default: 1..the manifest's seeds)")
    p.add_argument("--jobs", type=int, default=1, help="jobs at once (each is a learner and 2 actors)")
    p.add_argument("--root", default="runs/ablation")
    p.add_argument("--results", default="results/ablation")
    p.add_argument("--report-only", action="store_true")
    p.add_argument("--list", action="store_true", help="the rows and the settings each one runs")
    p.add_argument("--plot", action="store_true", help="also <results>/<env>-<method>-curves.png (matplotlib)")
    p.add_argument("--rows-only", action="store_true", help="plot only the --rows given, not every finished row")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="extra override for every job (with --tag: a variant row)")
    p.add_argument("--tag", default="", help="name of the variant that --set makes: rows run as ROW+TAG")
    p.add_argument("--encoder", default=None,
                   help="the pretraining run (runs/options/NAME or results/encoders/NAME) that serves the bonus, "
                        "instead of the method's (needs --tag)")


def main(a):
    transfer = Transfer(a.manifest or MANIFEST)
    ablation = Ablation(transfer)
    env, method = a.env or ablation.spec["env"], a.method or ablation.spec["method"]
    transfer.check([env], [method])
    described = ablation.rows()
    if a.list:
        for name, (what, taken) in described.items():
            print(f"{name}: {what}\n    {' '.join(ablation.settings(env, taken))}")
        return
    groups = {"all": list(described), "single": [r for r in described if r.startswith("only-")],
              "cumulative": [r for r in described if r.startswith("upto-")],
              "leave-one-out": [r for r in described if r.startswith("authors-minus-")]}
    names = []
    for r in (r for r in a.rows.split(",") if r):
        names += [g for g in groups.get(r, [r]) if g not in names]
    for r in names:
        if r not in described:
            raise StudyError(f"unknown row {r!r} (--list shows them)")
    if (a.set or a.encoder) and not a.tag:
        raise StudyError("--set and --encoder change what a row means: name the variant with --tag")
    seeds = parse_seeds(a.seeds, ablation.spec["seeds"])
    root, results = at_root(a.root), at_root(a.results)
    run_names = [f"{r}+{a.tag}" if a.tag else r for r in names]
    if not a.report_only:
        if a.encoder:
            transfer.pretraining.ensure([a.encoder])
        else:
            transfer.ensure_encoders([method], [env])
        for r in run_names:
            row_dir = os.path.join(root, env, method, r)
            for d in (row_dir, jobs.archive_dir(row_dir)):
                if d is None:
                    continue
                os.makedirs(d, exist_ok=True)
                if a.tag:
                    with open(os.path.join(d, "sets.txt"), "w") as f:
                        f.write(" ".join(a.set + ([f"encoder={a.encoder}"] if a.encoder else [])) + "\n")
        run_all([transfer.job(job(root, env, method, rn, s), env, method, s, 1.0,
                              ablation.settings(env, described[r][1]) + a.set, a.encoder, scored=False)
                 for r, rn in zip(names, run_names) for s in seeds], a.jobs)
    found = jobs.entries(os.path.join(root, env, method))
    order = list(described)
    all_rows = sorted((r for r in found if r.partition("+")[0] in described),
                      key=lambda r: (order.index(r.partition("+")[0]), r))
    label = transfer.labels[method]
    if a.plot:
        plot(label, results, root, env, method, [r for r in run_names if r in all_rows] if a.rows_only else all_rows)
    write(ablation, label, results, root, env, method, collect(root, env, method, all_rows, sorted(
        {int(s.split("-")[1]) for r in all_rows for s in jobs.entries(os.path.join(root, env, method, r))
         if s.startswith("seed-")})), all_rows, a.command)
