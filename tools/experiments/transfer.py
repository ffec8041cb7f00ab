"""Transfer jobs (shared/design/algorithm.md section 4): goal-driven A2C on a
MultiRoom env with a method's exploration bonus, kappa and frozen encoder as
a manifest's transfer_env / transfer_method entries say; the encoders are its
pretraining runs (experiments.pretraining)."""
import json
import os
import subprocess

from experiments import jobs, pretraining
from experiments.common import ROOT, StudyError, at_root, irvic_tool, load_manifest, rundir

# Layouts drawn after a freeze: seeds from 3 * 2^40 on (train seeds are under
# 2^40, validation's and test's at 2^40 and 2^41: common/env/layout_sets.h).
HELD_OUT_SEED_BASE = 3 << 40


def freeze_commit(manifest_path):
    """The commit that last changed the manifest, which must have no uncommitted changes."""
    path = at_root(manifest_path)
    if subprocess.run(["git", "diff", "--quiet", "HEAD", "--", path], cwd=ROOT).returncode != 0:
        raise StudyError(f"{manifest_path} has uncommitted changes: commit it first (the held-out layouts "
                         "derive from the commit that froze it)")
    commit = subprocess.run(["git", "log", "-1", "--format=%H", "--", path], capture_output=True, text=True,
                            cwd=ROOT).stdout.strip()
    if not commit:
        raise StudyError(f"{manifest_path} is not committed: commit it first")
    return commit


def held_out_seeds(commit, count):
    """(first, last) layout seed of the `count` held-out layouts of a freeze commit."""
    first = HELD_OUT_SEED_BASE + int(commit[:10], 16) % ((1 << 40) - 4096)  # the last stays under 4 * 2^40
    return first, first + count - 1


def score_test_curve(d):
    """irvic-evaluate of every validation's kept parameters on the test layouts, to test_curve.json (JSON lines)."""
    r = subprocess.run([irvic_tool("irvic-evaluate"), "--run-dir", d, "--parameters", "validated"],
                       capture_output=True, text=True, cwd=ROOT)
    if r.returncode != 0:
        raise StudyError(f"test curve of {d} failed: {r.stderr.strip()}")
    with open(rundir.path(d, "test_curve_json"), "w") as f:
        f.write(r.stdout)
    jobs.archive(d, ("test_curve_json",))


def score_held_out(d, commit, count):
    """irvic-evaluate of run dir d's final parameters on the freeze's held-out layouts, to held_out.json."""
    first, last = held_out_seeds(commit, count)
    r = subprocess.run([irvic_tool("irvic-evaluate"), "--run-dir", d, "--layout-seeds", f"{first}-{last}"],
                       capture_output=True, text=True, cwd=ROOT)
    if r.returncode != 0:
        raise StudyError(f"held-out evaluation of {d} failed: {r.stderr.strip()}")
    out = json.loads(r.stdout)
    out["freeze_commit"] = commit
    with open(rundir.path(d, "held_out_json"), "w") as f:
        f.write(json.dumps(out) + "\n")
    jobs.archive(d, ("held_out_json",))


class Transfer:
    """The transfer envs, methods and encoders of one manifest."""

    def __init__(self, manifest_path):
        self.manifest_path = manifest_path
        m = load_manifest(manifest_path)
        self.manifest = m
        # env -> (config, step budget, validation interval)
        self.envs = {e["key"]: (e["config"], int(e["total_env_steps"]), int(e["validation_interval_env_steps"]))
                     for e in m.get("transfer_env", [])}
        self.held_out = {e["key"]: int(e.get("held_out_layouts", 0)) for e in m.get("transfer_env", [])}
        self.test_curve = {e["key"]: bool(e.get("test_curve", False)) for e in m.get("transfer_env", [])}
        # method -> (bonus kind, kappa per env)
        self.methods = {t["key"]: (t["bonus"], {o["env"]: o.get("kappa", 0.0) for o in t["env"]})
                        for t in m.get("transfer_method", [])}
        # method -> env -> the pretraining run that serves its bonus
        self.encoders = {t["key"]: {o["env"]: o["encoder"] for o in t["env"]}
                         for t in m.get("transfer_method", []) if all("encoder" in o for o in t["env"])}
        self.labels = {t["key"]: t["label"] for t in m.get("transfer_method", [])}
        # Rows beside the paper's methods: on their own envs only, outside the tests.
        self.supplementary = {t["key"] for t in m.get("transfer_method", []) if t["supplementary"]}
        # The paper's Table 1 (success %), where it has a figure.
        self.paper = {t["key"]: {o["env"]: o["paper_success_percent"] for o in t["env"] if "paper_success_percent" in o}
                      for t in m.get("transfer_method", [])}
        self.seeds = m["seeds"]
        self.pretraining = pretraining.Pretraining(manifest_path, m)

    def check(self, envs, methods):
        for e in envs:
            if e not in self.envs:
                raise StudyError(f"unknown env {e} (use {', '.join(self.envs)})")
        for t in methods:
            if t not in self.methods:
                raise StudyError(f"unknown method {t} (use {', '.join(self.methods)})")

    def runs_on(self, method, env):
        """Whether a cell exists: every method has every env but a supplementary row."""
        return env in self.methods[method][1]

    def ensure_encoders(self, methods, envs):
        """Pretrains the encoders these cells need that are missing."""
        self.pretraining.ensure(sorted({self.encoders[t][e] for t in methods if t in self.encoders for e in envs
                                        if e in self.encoders[t]}))

    def steps(self, env, scale):
        return max(1, int(self.envs[env][1] * scale))

    def job(self, d, env, method, seed, scale, overrides, encoder=None, scored=True):
        """(env steps, the job in run dir d) for experiments.common.run_all;
        scored=False leaves out the env's held-out and test-curve scores (a
        job chosen on validation only)."""
        config, budget, interval = self.envs[env]
        kind, kappas = self.methods[method]
        sets = [f"seed={seed}", f"name=transfer-{env}-{method}-seed{seed}",
                f"method.goal.bonus.kind={kind}", f"method.goal.bonus.kappa={kappas[env]}",
                f"runtime.total_env_steps={self.steps(env, scale)}",
                f"evaluation.interval_env_steps={max(1, int(interval * scale))}"]
        if scored and self.test_curve.get(env):
            sets.append("evaluation.keep_validated_parameters=true")
        sets += overrides
        encoder = encoder or self.encoders.get(method, {}).get(env)
        # Before any training: a held-out score needs the manifest committed.
        count = self.held_out.get(env, 0) if scored else 0
        commit = freeze_commit(self.manifest_path) if count else None

        def run():
            extra = []
            if encoder and not jobs.result_dir(d):
                run_dir = self.pretraining.encoder_run(encoder)
                if run_dir is None:
                    raise StudyError(f"encoder {encoder} is not pretrained: run tools/run_experiment.py pretraining "
                                     f"{encoder} (the transfer studies do it first for their methods)")
                extra = [f"method.goal.bonus.pretrained_run={run_dir}"]
            result = jobs.launch(d, jobs.launch_command(config, d, sets + extra))
            if count and not rundir.exists(d, "held_out_json") and os.path.isdir(rundir.path(d, "checkpoints")):
                score_held_out(d, commit, count)
            if not rundir.exists(d, "test_curve_json") and os.path.isdir(rundir.path(d, "validated")):
                score_test_curve(d)
            return result
        return self.steps(env, scale), run


def job_dir(root, env, method, seed):
    return os.path.join(root, env, method, f"seed-{seed}")
