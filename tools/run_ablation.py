#!/usr/bin/python3
"""Ablation of the transfer setup, ours against the authors' (shared/design/transfer_gap.md
D1-D10): one row per change on its own and one per cumulative step, each a set of transfer
jobs (tools/run_transfer.py's run_job: deploy/launch.sh, learner + 2 actor processes).

    tools/run_ablation.py --rows all --seeds 3 --jobs 2    # every row, count bonus, N6S25 (the whole ablation)
    tools/run_ablation.py [--env n6s25] [--method count] [--rows ROW,ROW,...] [--seeds 3]
                          [--jobs 1] [--root runs/ablation] [--results results/ablation]
    tools/run_ablation.py --rows authors --set a2c.entropy_loss_coef=0.01 --tag ent0.01   # a variant row
    tools/run_ablation.py --list                 # the rows and the settings each one runs
    tools/run_ablation.py --report-only          # the table from finished jobs

Finished jobs are archived under results/jobs/ (tools/run_transfer.py). Every row spells out all ten settings (ours or the authors'), so a row means the same
whatever the committed config's defaults are. --set with --tag T runs a variant of each
row as row "ROW+T" (its overrides are kept in the row's sets.txt). Finished jobs (done.json present) are
not run again; an interrupted one resumes. Writes <results>/<env>-<method>.md and .csv: per
row, test success of the best-by-validation and of the final parameters, the running best
of validation success (the authors' protocol, transfer_gap.md D7), rooms reached, wall time.
"""
import argparse
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_transfer as rt  # noqa: E402
import rundir  # noqa: E402

# Our earlier N3S4 / N5S4 side of D4.
OURS_SMALL_ENVS_D4 = ["a2c.entropy_reward_alpha=3e-3", "a2c.entropy_loss_coef=0.01", "a2c.batch_envs=16",
                      "runtime.envs_per_actor=8"]
# Each difference: (what it is, ours, the authors'); env-dependent values are dicts by env.
DIFFERENCES = {
    "D1": ("advantages normalized per step",
           ["a2c.normalize_advantages=false"], ["a2c.normalize_advantages=true"]),
    "D2": ("flat one-hot input, no CNN",
           ["method.goal.input=CONV_TRUNK"], ["method.goal.input=FLAT"]),
    "D3": ("orthogonal GRU, zero biases",
           ["networks.gru_init=UNIFORM"], ["networks.gru_init=ORTHOGONAL"]),
    "D4": ("alpha 1e-3, no entropy loss, 64 envs",
           {"n3s4": OURS_SMALL_ENVS_D4, "n5s4": OURS_SMALL_ENVS_D4,
            "n6s25": ["a2c.entropy_reward_alpha=3e-3", "a2c.entropy_loss_coef=0", "a2c.batch_envs=64",
                      "runtime.envs_per_actor=32"]},
           ["a2c.entropy_reward_alpha=1e-3", "a2c.entropy_loss_coef=0", "a2c.batch_envs=64",
            "runtime.envs_per_actor=32"]),
    "D6": ("bonus scored before the action",
           ["method.goal.bonus.scored_on=REACHED"], ["method.goal.bonus.scored_on=BEFORE_ACTION"]),
    "D8": ("start facing east",
           ["env.start_direction=-1"], ["env.start_direction=0"]),
    "D9": ("a fresh layout per episode",
           ["env.layouts.fresh_train_layouts=false"], ["env.layouts.fresh_train_layouts=true"]),
    "D10": ("1e-4 random cut-off, first step out of the loss",
            ["env.random_cutoff_prob=0", "a2c.mask_first_step_loss=false"],
            ["env.random_cutoff_prob=1e-4", "a2c.mask_first_step_loss=true"]),
}
ORDER = ["D1", "D4", "D3", "D2", "D6", "D8", "D9", "D10"]  # transfer_gap.md's ranking
# What our side of each difference is, in words.
OURS = {"D1": "advantages not normalized", "D2": "the CNN trunk", "D3": "PyTorch's uniform GRU init",
        "D4": "alpha 3e-3 (N3S4 / N5S4: and an entropy loss of 0.01, 16 envs)", "D6": "the bonus on the reached state",
        "D8": "a random start direction", "D9": "10,000 fixed train layouts",
        "D10": "no cut-off, every step in the loss"}


def rows():
    """name -> (description, set of differences taken from the authors)."""
    r = {"ours": ("our setup before the ablation (every difference ours)", set())}
    for d in ORDER:
        r[f"only-{d}"] = (f"ours + {d} ({DIFFERENCES[d][0]})", {d})
    for i in range(1, len(ORDER) + 1):
        taken = set(ORDER[:i])
        r[f"upto-{ORDER[i - 1]}"] = ("ours + " + " + ".join(ORDER[:i]), taken)
    r["authors"] = ("the authors' setup (every difference theirs)", set(ORDER))
    for d in ORDER:
        r[f"authors-minus-{d}"] = (f"the authors' setup but {d} ours: {OURS[d]}", set(ORDER) - {d})
    return r


def settings(env, taken):
    out = []
    for d in ORDER:
        ours, theirs = DIFFERENCES[d][1], DIFFERENCES[d][2]
        chosen = theirs if d in taken else ours
        out += chosen[env] if isinstance(chosen, dict) else chosen
    return out


def listed_dirs(d):
    """A run-root directory and its archive (results/jobs/), those that exist."""
    return [c for c in (d, rt.archive_dir(d)) if c and os.path.isdir(c)]


def entries(d):
    """Names in a run-root directory or in its archive."""
    return sorted({n for c in listed_dirs(d) for n in os.listdir(c)})


def describe(name, described, root, env, method):
    """What a row is, a variant row ("ROW+TAG") included."""
    base, _, tag = name.partition("+")
    if not tag:
        return described[base][0]
    sets = [tag]
    for d in listed_dirs(os.path.join(root, env, method, name)):
        if os.path.exists(os.path.join(d, "sets.txt")):
            sets = open(os.path.join(d, "sets.txt")).read().split()
    return f"{described[base][0]}, with {' '.join(sets)}"


def job(root, env, method, row, seed):
    return os.path.join(root, env, method, row, f"seed-{seed}")


def collect(root, env, method, names, seeds):
    out = []
    for row in names:
        for s in seeds:
            rt.archive_if_missing(job(root, env, method, row, s))
            d = rt.result_dir(job(root, env, method, row, s))
            if not d:
                continue
            with open(rundir.path(d, "evaluation_json")) as f:
                e = json.load(f)
            best = e.get("best", e["final"])
            hist = rt.validation_successes(d)
            after, dips = rt.dips_after_solving(hist)
            wall = math.nan
            if rundir.exists(d, "wall_s"):
                with open(rundir.path(d, "wall_s")) as f:
                    wall = float(f.read())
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
    m, se = rt.mean_se(xs)
    return f"{m:.{digits}f}" + (f" ± {se:.{digits}f}" if math.isfinite(se) else "") + f" (n={len(xs)})"


def write(results, root, env, method, table, names, command):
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
    described = rows()
    lines = [f"# Ablation: transfer to MultiRoom-{env.upper()}, {rt.LABELS[method]} bonus", "",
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


def plot(results, root, env, method, names):
    """Validation success vs env steps, one thin line per seed, one colour per row."""
    plt = rt.pyplot()
    if plt is None:
        return
    fig, ax = plt.subplots(figsize=(8, 4.8))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, row in enumerate(names):
        base = os.path.join(root, env, method, row)
        found = [rt.result_dir(os.path.join(base, s)) for s in entries(base) if s.startswith("seed-")]
        found = [d for d in found if d]
        for j, d in enumerate(found):
            hist = rt.validation_successes(d)
            after, dips = rt.dips_after_solving(hist)
            ax.plot([h[0] for h in hist], [h[1] for h in hist], color=colours[i % len(colours)], lw=1, alpha=0.8,
                    label=f"{row} ({len(found)} seeds)" if j == 0 else None)
    ax.set_xlabel("env steps")
    ax.set_ylabel("validation success (256 episodes)")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title(f"MultiRoom-{env.upper()}, {rt.LABELS[method]} bonus: every seed")
    ax.legend(fontsize=8)
    path = os.path.join(results, f"{env}-{method}-curves.png")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--env", default="n6s25", choices=sorted(rt.ENVS))
    p.add_argument("--method", default="count", choices=sorted(rt.METHODS))
    p.add_argument("--rows", default="ours,authors",
                   help="comma-separated row names (--list shows them) or groups: all, single, cumulative, "
                        "leave-one-out")
    p.add_argument("--seeds", default="3", help="N for seeds 1..N, or a list like 4,5")
    p.add_argument("--jobs", type=int, default=1, help="jobs at once (each is a learner and 2 actors)")
    p.add_argument("--root", default="runs/ablation")
    p.add_argument("--results", default="results/ablation")
    p.add_argument("--report-only", action="store_true")
    p.add_argument("--list", action="store_true")
    p.add_argument("--plot", action="store_true", help="also <results>/<env>-<method>-curves.png (matplotlib)")
    p.add_argument("--rows-only", action="store_true", help="plot only the --rows given, not every finished row")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="extra override for every job (with --tag: a variant row)")
    p.add_argument("--tag", default="", help="name of the variant that --set makes: rows run as ROW+TAG")
    p.add_argument("--encoder", default=None,
                   help="the pretraining run (runs/options/NAME or results/encoders/NAME) that serves the bonus, instead of the method's "
                        "default (needs --tag)")
    a = p.parse_args()
    described = rows()
    if a.list:
        for name, (what, taken) in described.items():
            print(f"{name}: {what}\n    {' '.join(settings(a.env, taken))}")
        return
    groups = {"all": list(described), "single": [r for r in described if r.startswith("only-")],
              "cumulative": [r for r in described if r.startswith("upto-")],
              "leave-one-out": [r for r in described if r.startswith("authors-minus-")]}
    names = []
    for r in (r for r in a.rows.split(",") if r):
        names += [g for g in groups.get(r, [r]) if g not in names]
    for r in names:
        if r not in described:
            sys.exit(f"run_ablation.py: unknown row {r!r} (--list shows them)")
    if (a.set or a.encoder) and not a.tag:
        sys.exit("run_ablation.py: --set and --encoder change what a row means: name the variant with --tag")
    seeds = [int(s) for s in a.seeds.split(",")] if "," in a.seeds else list(range(1, int(a.seeds) + 1))
    root = a.root if os.path.isabs(a.root) else os.path.join(rt.ROOT, a.root)
    results = a.results if os.path.isabs(a.results) else os.path.join(rt.ROOT, a.results)
    command = "tools/run_ablation.py " + " ".join(sys.argv[1:])
    run_names = [f"{r}+{a.tag}" if a.tag else r for r in names]
    if not a.report_only:
        if a.encoder:
            rt.pretrain([a.encoder])
        else:
            rt.ensure_pretrained([a.method], [a.env])
        for r in run_names:
            for d in (os.path.join(root, a.env, a.method, r), rt.archive_dir(os.path.join(root, a.env, a.method, r))):
                if d is None:
                    continue
                os.makedirs(d, exist_ok=True)
                if a.tag:
                    with open(os.path.join(d, "sets.txt"), "w") as f:
                        f.write(" ".join(a.set + ([f"encoder={a.encoder}"] if a.encoder else [])) + "\n")
        jobs = [(root, a.env, a.method, s, 1.0, settings(a.env, described[r][1]) + a.set, a.encoder,
                 job(root, a.env, a.method, rn, s)) for r, rn in zip(names, run_names) for s in seeds]
        rt.run_all(jobs, a)
    found = entries(os.path.join(root, a.env, a.method))
    order = list(described)
    all_rows = sorted((r for r in found if r.partition("+")[0] in described),
                      key=lambda r: (order.index(r.partition("+")[0]), r))
    if a.plot:
        plot(results, root, a.env, a.method, [r for r in run_names if r in all_rows] if a.rows_only else all_rows)
    write(results, root, a.env, a.method, collect(root, a.env, a.method, all_rows, sorted(
        {int(s.split("-")[1]) for r in all_rows for s in entries(os.path.join(root, a.env, a.method, r))
         if s.startswith("seed-")})), all_rows, command)


if __name__ == "__main__":
    main()
