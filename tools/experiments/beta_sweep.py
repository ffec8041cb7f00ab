"""The beta sweep: IR-VIC on one transfer env (the manifest's beta_sweep)
with an encoder pretrained per beta (NAME_PREFIX<BETA>; beta 0 is VIC; the
beta whose encoder is Table 1's is Table 1's cell). Writes
<results>/beta_sweep.csv and .png (one kappa), beta_sweep_matched_bonus.*
(kappa scaled per encoder so that its mean bonus is the Table 1 encoder's),
or beta_sweep_validated_kappa.* (kappa chosen per beta on the validation
layouts of tuning seeds among multiples of the matched one, the choice in
beta_sweep_kappa_selection.md)."""
import csv
import functools
import json
import math
import os
import subprocess

from experiments import jobs, kappa_selection, table1
from experiments.common import ROOT, StudyError, irvic_tool, mean_se, parse_seeds, pyplot, run_all, seeds_text
from experiments.pretraining import ENCODER_ARCHIVE
from experiments.transfer import Transfer, job_dir


class Sweep:
    def __init__(self, transfer, kappa_rule, run_root):
        if "beta_sweep" not in transfer.manifest:
            raise StudyError(f"{transfer.manifest_path} has no beta_sweep")
        self.transfer = transfer
        self.spec = transfer.manifest["beta_sweep"]
        self.env, self.method = self.spec["transfer_env"], self.spec["method"]
        self.kappa_rule = kappa_rule
        self.run_root = run_root  # where a validated kappa's selection jobs are
        if kappa_rule == "validated" and not (self.spec.get("kappa_factor") and self.spec.get("kappa_seed")):
            raise StudyError(f"{transfer.manifest_path}: beta_sweep has no kappa_factor and kappa_seed to choose on")

    @functools.lru_cache(maxsize=None)
    def encoder(self, beta):
        """The pretraining run behind one point (irvic-experiment says which:
        the sweep's name at that beta, or the listed run training the same)."""
        return self.transfer.pretraining.resolved_name(f"{self.spec['name_prefix']}{beta}")

    def table_encoder(self):
        return self.transfer.encoders[self.method][self.env]

    def run_dir(self, root, beta, seed, overrides):
        """A point's job: the Table 1 cell's job where the point is that cell
        (its encoder, no extra overrides: the same config); with a validated
        kappa that is the fixed or the matched one, that sweep's job; else its own."""
        if self.kappa_rule == "validated":
            for rule in ("fixed", "matched"):
                other = Sweep(self.transfer, rule, self.run_root)
                if other.kappa(beta) == self.kappa(beta):
                    return other.run_dir(root, beta, seed, overrides)
        elif not overrides and self.encoder(beta) == self.transfer.encoders.get(self.method, {}).get(self.env):
            return job_dir(root, self.env, self.method, seed)
        return os.path.join(self.root(root), f"b{beta}", f"seed-{seed}")

    def root(self, root):
        suffix = {"fixed": "", "matched": "-matched-bonus", "validated": "-validated-kappa"}[self.kappa_rule]
        return os.path.join(root, f"{self.env}-beta-sweep{suffix}")

    def candidates(self, beta):
        """The kappas a validated point chooses among: the manifest's multiples of its matched kappa."""
        matched = Sweep(self.transfer, "matched", self.run_root).kappa(beta)
        return sorted({float(f"{matched * f:.3g}") for f in self.spec.get("kappa_factor", [])})

    def selection_root(self, root):
        return os.path.join(root, f"{self.env}-beta-sweep-kappa-selection")

    def selection_dir(self, root, beta, kappa, seed):
        return os.path.join(self.selection_root(root), f"b{beta}", f"k{kappa_selection.kappa_text(kappa)}",
                            f"seed-{seed}")

    def selection(self, root, beta):
        """{kappa: mean over the tuning seeds of the mean validation success over
        training} (nan until every seed of that kappa has finished)."""
        means = {}
        for kappa in self.candidates(beta):
            found = [jobs.result_dir(self.selection_dir(root, beta, kappa, s)) for s in self.spec["kappa_seed"]]
            figures = [kappa_selection.validation_figures(d)[0] for d in found if d]
            means[kappa] = sum(figures) / len(figures) if len(figures) == len(found) else math.nan
        return means

    def mean_bonus(self, encoder):
        """The mean frozen-model bonus b of an IR-VIC encoder over every standable
        state of 64 validation layouts of the sweep's env (irvic-bonus-map), kept
        beside the archived encoder so it is measured once."""
        cache = os.path.join(ENCODER_ARCHIVE, encoder, "bonus_map.json")
        if not os.path.exists(cache):
            run = self.transfer.pretraining.encoder_run(encoder)
            if run is None:
                raise StudyError(f"encoder {encoder} is not pretrained")
            cmd = [irvic_tool("irvic-bonus-map"), "--config", os.path.join(ROOT, self.transfer.envs[self.env][0]),
                   "--set", "method.goal.bonus.kind=IRVIC", "--set", f"method.goal.bonus.pretrained_run={run}",
                   "--layouts", "64"]
            r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
            if r.returncode != 0:
                raise StudyError(f"{' '.join(cmd)} failed: {r.stderr.strip()}")
            measured = json.loads(r.stdout.strip().splitlines()[-1])
            os.makedirs(os.path.dirname(cache), exist_ok=True)
            with open(cache, "w") as f:
                json.dump(measured, f)
                f.write("\n")
        with open(cache) as f:
            return json.load(f)["mean_b"]

    def kappa(self, beta):
        """Kappa for one point: the method's (fixed), or scaled so that the
        encoder's mean bonus times kappa is the Table 1 encoder's (matched): the
        KL to N(0, I) grows as beta falls (mean b 1.6 at 1e-2, 166 at 0 on N6S25),
        and the matched sweep compares where the bonus is, not how large."""
        if self.kappa_rule == "validated":
            means = self.selection(self.run_root, beta)
            if any(math.isnan(m) for m in means.values()):
                raise StudyError(f"beta {beta}: kappa not chosen yet (its selection jobs have not all finished)")
            return kappa_selection.choose(means)
        kappa = self.transfer.methods[self.method][1][self.env]
        table, encoder = self.table_encoder(), self.encoder(beta)
        if self.kappa_rule == "fixed" or encoder == table:
            return kappa
        return float(f"{kappa * self.mean_bonus(table) / self.mean_bonus(encoder):.3g}")

def sweep_point(d):
    """(final validation success, test success of the best-by-validation parameters) of a finished job."""
    e = jobs.evaluation(d)
    return jobs.validation_successes(d)[-1][1], e.get("best", e["final"])["test"]["success_rate"]


def runs_known(sweep, root, csv_path):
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
    runs = sweep.root(root)
    for top in (runs, jobs.archive_dir(runs)):
        if not top or not os.path.isdir(top):
            continue
        for b in os.listdir(top):
            if not b.startswith("b"):
                continue
            betas.add(b[1:])
            most_seeds = max([most_seeds] + [int(s[5:]) for s in os.listdir(os.path.join(top, b))
                                             if s.startswith("seed-") and s[5:].isdigit()])
    if sweep.kappa_rule == "validated":  # its points may be the other sweeps' jobs: the selections say which betas
        selections = sweep.selection_root(root)
        for top in (selections, jobs.archive_dir(selections)):
            if top and os.path.isdir(top):
                betas |= {b[1:] for b in os.listdir(top) if b.startswith("b")}
    return betas, most_seeds


STEMS = {"fixed": "beta_sweep", "matched": "beta_sweep_matched_bonus", "validated": "beta_sweep_validated_kappa"}
TITLES = {"fixed": "one kappa", "matched": "kappa matching the mean bonus", "validated": "kappa chosen on validation"}


def point_kappa(sweep, beta):
    """The point's kappa, or None while a validated one is not chosen yet."""
    try:
        return sweep.kappa(beta)
    except StudyError:
        return None


def write_selection(sweep, root, betas, results):
    """beta_sweep_kappa_selection.md: per beta and candidate kappa the mean
    validation success over training on the tuning seeds (no test number)."""
    seeds = sweep.spec["kappa_seed"]
    lines = ["# The beta sweep's kappa per beta, chosen on validation", "",
             f"Per beta, kappa {' / '.join(f'{f:g}' for f in sweep.spec['kappa_factor'])} times the matched kappa, "
             f"tuning seeds {', '.join(map(str, seeds))}: the mean over seeds of the mean validation success over "
             "training (%); the highest is chosen (ties: the smaller kappa). Test numbers are left out on purpose. "
             "Regenerated by `tools/run_experiment.py beta-sweep --kappa validated --report-only`.", "",
             "| beta | kappa: mean validation success over training | chosen |", "|---|---|---|"]
    for beta in betas:
        try:
            means = sweep.selection(root, beta)
        except StudyError as e:  # an encoder not pretrained yet has no matched kappa to multiply
            lines.append(f"| {beta} | {e} | not yet |")
            continue
        cells = ", ".join(f"{kappa_selection.kappa_text(k)}: " + ("not finished" if math.isnan(m) else f"{100 * m:.1f}")
                          for k, m in means.items())
        chosen = point_kappa(sweep, beta)
        lines.append(f"| {beta} | {cells} | {'not yet' if chosen is None else kappa_selection.kappa_text(chosen)} |")
    path = os.path.join(results, "beta_sweep_kappa_selection.md")
    with open(path, "w") as f:
        f.write("\n".join(lines + [""]))
    print(f"wrote {path}")


def write(sweep, root, betas, seeds, overrides, results, command):
    kappa_rule = sweep.kappa_rule
    stem = STEMS[kappa_rule]
    known_betas, most_seeds = runs_known(sweep, root, os.path.join(results, f"{stem}.csv"))
    betas = sorted(set(betas) | known_betas, key=float)
    seeds = list(range(1, max([most_seeds] + seeds) + 1))
    print(f"beta sweep ({kappa_rule} kappa): betas {', '.join(betas)}, seeds 1-{seeds[-1]}")
    points = []
    for beta in betas:
        kappa = point_kappa(sweep, beta)
        done = [] if kappa is None else [d for d in (jobs.result_dir(sweep.run_dir(root, beta, s, overrides))
                                                     for s in seeds) if d]
        vals = [sweep_point(d) for d in done]
        points.append((beta, math.nan if kappa is None else kappa, [v[0] for v in vals], [v[1] for v in vals]))
    os.makedirs(results, exist_ok=True)
    if kappa_rule == "validated":
        write_selection(sweep, root, betas, results)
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
    fig, ax = plt.subplots(figsize=(9.5, 4.2))  # seven points with a kappa under each
    stats = [mean_se(r) for _, _, r in drawn]
    ax.errorbar(range(len(drawn)), [m for m, _ in stats], yerr=[se if math.isfinite(se) else 0.0 for _, se in stats],
                marker="o", capsize=4)
    ax.set_xticks(range(len(drawn)))
    ax.set_xticklabels([f"{b}\nkappa {k:.2g}\n(n={len(r)})" for b, k, r in drawn], fontsize=9)
    ax.set_xlabel("beta of the N2-S10 IR-VIC encoder (0: VIC)")
    ax.set_ylabel("test success, best-by-validation parameters")
    ax.set_title(f"IR-VIC bonus on MultiRoom-N6-S25: beta sweep, {TITLES[kappa_rule]}, seeds {seeds_text(seeds)}")
    path = os.path.join(results, f"{stem}.png")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path} ({command})")


def add_arguments(p):
    table1.add_arguments(p, confirmatory=False)
    p.add_argument("--betas", default=None,
                   help="comma-separated betas to run (default: the manifest's beta_sweep.beta); the report has "
                        "every beta and seed that has finished jobs or was in the last report")
    p.add_argument("--kappa", choices=tuple(STEMS), default="fixed",
                   help="the method's kappa for every beta (fixed), scaled per encoder so its mean bonus "
                        "(irvic-bonus-map) is the Table 1 encoder's (matched), or chosen per beta on validation "
                        "among the manifest's kappa_factor multiples of the matched one on its kappa_seed tuning "
                        "seeds (validated): beta_sweep.*, beta_sweep_matched_bonus.*, beta_sweep_validated_kappa.*")


def main(a):
    transfer = Transfer(a.manifest or "configs/experiments/paper.pbtxt")
    root, results = table1.roots(a)
    sweep = Sweep(transfer, a.kappa, root)
    betas = [b for b in a.betas.split(",") if b] if a.betas else list(sweep.spec.get("beta", []))
    if not betas:
        raise StudyError("no betas: give --betas or list them in the manifest's beta_sweep.beta")
    for b in betas:
        try:
            float(b)
        except ValueError:
            raise StudyError(f"--betas takes numbers, got {b!r}")
    seeds = parse_seeds(a.seeds, sweep.spec["seeds"])
    if not a.report_only:
        transfer.pretraining.ensure([sweep.encoder(b) for b in betas])
        if a.kappa == "validated":
            run_all([transfer.job(sweep.selection_dir(root, b, k, s), sweep.env, sweep.method, s, a.scale,
                                  a.set + [f"method.goal.bonus.kappa={k}"], sweep.encoder(b), scored=False)
                     for b in betas for k in sweep.candidates(b) for s in sweep.spec["kappa_seed"]], a.jobs)
        run_all([transfer.job(sweep.run_dir(root, b, s, a.set), sweep.env, sweep.method, s, a.scale,
                              a.set + [f"method.goal.bonus.kappa={sweep.kappa(b)}"], sweep.encoder(b))
                 for b in betas for s in seeds], a.jobs)
    write(sweep, root, betas, seeds, a.set, results, a.command)
