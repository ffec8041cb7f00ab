"""Option discovery and InfoBot pretraining (a manifest's pretraining runs,
beta-sweep encoders too): each `irvic-learner --embedded-actors 2` on its
config in runs/options/NAME (reproducible from the seed: max_policy_lag 0,
min_actors 2), then for option runs the heatmap into results/heatmaps/NAME.png. What a
finished run's report rests on is kept in results/pretraining/NAME
(config, done.json, CPU, metrics.jsonl.xz, heatmap.json), committed, so
--report-only redraws every heatmap and the manifest's pretraining figures
(empowerment, log K and K against env steps) without runs/ (runs finished
before 2026-12-24 were not kept so: they are drawn from runs/options when it
has them).
The frozen models behind the transfer bonuses are kept under
results/encoders/NAME (config, done.json, artifact/, CPU), committed: every
later seed, session and machine transfers from the same encoder instead of
one pretrained again, whose K and bonus differ by CPU."""
import math
import os
import shutil
import subprocess
import time

from experiments.common import (ROOT, StudyError, at_root, cpu_model, irvic_tool, keep_metrics_compressed,
                                load_manifest, moving_average, pyplot, rundir)

RUNS = os.path.join(ROOT, "runs", "options")
ENCODER_ARCHIVE = os.path.join(ROOT, "results", "encoders")
ARCHIVE = os.path.join(ROOT, "results", "pretraining")
HEATMAPS = os.path.join(ROOT, "results", "heatmaps")


def kept_run(name):
    """A finished run's dir with its metrics: runs/options/NAME, else its archive, else None."""
    for d in (os.path.join(RUNS, name), os.path.join(ARCHIVE, name)):
        if rundir.finished(d) and (rundir.exists(d, "metrics_jsonl") or rundir.exists(d, "metrics_jsonl_xz")):
            return d
    return None


def archive_run(d, name):
    """Keeps what a finished run's report rests on in results/pretraining/NAME."""
    dst = os.path.join(ARCHIVE, name)
    os.makedirs(dst, exist_ok=True)
    for f in ("config", "done", "heatmap_json"):
        if rundir.exists(d, f):
            shutil.copyfile(rundir.path(d, f), rundir.path(dst, f))
    keep_metrics_compressed(d, dst)
    with open(rundir.path(dst, "cpu"), "w") as f:
        f.write(cpu_model() + "\n")


def draw_heatmap(d, name):
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools/plot_heatmap.py"), rundir.path(d, "heatmap_json"),
                    os.path.join(HEATMAPS, f"{name}.png")], check=True, cwd=ROOT)


class Pretraining:
    def __init__(self, manifest_path, manifest):
        self.manifest_path = manifest_path
        self.names = [p["name"] for p in manifest.get("pretraining", [])]
        self.figures = manifest.get("pretraining_figure", [])

    def listing(self, names):
        """[(name, config, heatmap episodes, overrides)] of the runs NAMES (all
        when empty) as irvic-experiment resolves them: a beta-sweep point that
        trains what a listed run trains is that run; -1 episodes: no heatmap."""
        r = subprocess.run([irvic_tool("irvic-experiment"), "--manifest", at_root(self.manifest_path), "--root", ROOT,
                            "--pretraining", *names], capture_output=True, text=True)
        if r.returncode != 0:
            raise StudyError(r.stderr.strip() or f"irvic-experiment --pretraining {' '.join(names)} failed")
        out = []
        for line in r.stdout.splitlines():
            name, config, episodes, sets = line.split("\t")
            out.append((name, config, int(episodes), sets.split()))
        return out

    def resolved_name(self, name):
        """The run that trains NAME (a beta-sweep point may be a listed run)."""
        return self.listing([name])[0][0]

    def encoder_run(self, name):
        """The run dir serving as encoder NAME: its archive, else a finished runs/options/NAME, else None.
        The archive comes first because runs/options/NAME may be a later training of the same config
        (a figure's run), which must not change the bonus that the studies' jobs load."""
        run, kept = os.path.join(RUNS, name), os.path.join(ENCODER_ARCHIVE, name)
        if rundir.exists(kept, "artifact_description"):  # archived only when finished
            return kept
        if rundir.finished(run) and rundir.exists(run, "artifact_description"):
            return run
        return None

    def ensure(self, names):
        """Pretrains those of NAMES that have no encoder yet, and archives each."""
        missing = [n for n in names if self.encoder_run(n) is None]
        if missing:
            print(f"pretraining first: {' '.join(missing)}", flush=True)
            self.run(missing)
        for n in names:
            self.archive_encoder(n)

    def archive_encoder(self, name):
        """Copies runs/options/NAME's config and artifact to results/encoders/NAME unless already there."""
        src, dst = os.path.join(RUNS, name), os.path.join(ENCODER_ARCHIVE, name)
        if rundir.exists(dst, "artifact_description") or not rundir.finished(src):
            return
        os.makedirs(dst, exist_ok=True)
        for f in ("config", "done"):
            shutil.copyfile(rundir.path(src, f), rundir.path(dst, f))
        shutil.copytree(rundir.path(src, "artifact"), rundir.path(dst, "artifact"))
        with open(rundir.path(dst, "cpu"), "w") as f:
            f.write(cpu_model() + "\n")

    def run(self, names):
        """Trains the runs NAMES (all when empty) that have not finished, then maps each option run."""
        os.makedirs(RUNS, exist_ok=True)
        os.makedirs(HEATMAPS, exist_ok=True)
        bin_dir = os.path.dirname(irvic_tool("irvic-learner"))
        for name, config, episodes, sets in self.listing(names):
            d = os.path.join(RUNS, name)
            if rundir.finished(d):
                print(f"== {name}: done before, skipped", flush=True)
            else:
                print(f"== {name}: training ({config} {' '.join(sets)})", flush=True)
                start = time.time()
                cmd = [os.path.join(bin_dir, "irvic-learner"), "--config", config, "--run-dir", d, "--embedded-actors",
                       "2", "--set", f"runtime.learner_url=inproc://{name}", "--set", "runtime.min_actors=2", "--quiet"]
                for s in sets:
                    cmd += ["--set", s]
                log_path = os.path.join(RUNS, f"{name}.log")
                with open(log_path, "a") as log:
                    rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT).returncode
                if rc != 0:
                    raise StudyError(f"pretraining {name} failed (exit {rc}), see {log_path}")
                shutil.copyfile(log_path, rundir.path(d, "learner_log"))
                print(f"   {time.time() - start:.0f} s", flush=True)
            if episodes >= 0:  # runs without options (InfoBot) have no map
                cmd = [os.path.join(bin_dir, "irvic-heatmap"), "--run-dir", d]
                if episodes > 0:
                    cmd += ["--episodes", str(episodes)]
                subprocess.run(cmd, check=True, cwd=ROOT)
                draw_heatmap(d, name)
            archive_run(d, name)

    def report(self):
        """Every kept run's heatmap (the manifest's runs and every other run kept in
        results/pretraining, the beta-sweep encoders') and the pretraining figures."""
        archived = sorted(os.listdir(ARCHIVE)) if os.path.isdir(ARCHIVE) else []
        for name in self.names + [n for n in archived if n not in self.names]:
            d = kept_run(name)
            if d is None and rundir.exists(os.path.join(ARCHIVE, name), "heatmap_json"):
                d = os.path.join(ARCHIVE, name)  # an encoder mapped after its run was gone: no metrics kept
            if d and rundir.exists(d, "heatmap_json"):
                draw_heatmap(d, name)
        for f in self.figures:
            plot(f)


def plot(figure):
    """One pretraining figure: empowerment (25-update moving average) with log K, and K, per run."""
    plt = pyplot()
    if plt is None:
        return
    runs = [kept_run(r) for r in figure["run"]]
    missing = [r for r, d in zip(figure["run"], runs) if d is None]
    if missing:
        print(f"{figure['path']}: not drawn, these runs' metrics are neither in {RUNS} nor in {ARCHIVE}: "
              f"{' '.join(missing)}")
        return
    fig, (ax_e, ax_k) = plt.subplots(1, 2, figsize=(11, 4))
    for run in runs:
        rows = rundir.metrics_rows(run)
        col = lambda name: [math.nan if r.get(name) is None else float(r[name]) for r in rows]  # noqa: E731
        steps = [s / 1e6 for s in col("env_steps")]
        label = os.path.basename(os.path.normpath(run))
        line, = ax_e.plot(steps, moving_average(col("empowerment"), 25), label=f"{label} empowerment")
        ax_e.plot(steps, col("log_K"), color=line.get_color(), linestyle=":", label=f"{label} log K")
        ax_k.plot(steps, col("K"), color=line.get_color(), label=label)
    ax_e.set_xlabel("env steps (M)")
    ax_e.set_ylabel("nats")
    ax_e.set_title("empowerment (moving average of 25 updates) and log K")
    ax_e.legend(fontsize=7)
    ax_k.set_xlabel("env steps (M)")
    ax_k.set_ylabel("K")
    ax_k.set_title("options in the curriculum")
    ax_k.legend(fontsize=7)
    fig.tight_layout()
    path = os.path.join(ROOT, "results", figure["path"])
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def add_arguments(p):
    p.add_argument("names", nargs="*", metavar="NAME",
                   help="runs of the manifest (default: all), or <beta_sweep.name_prefix><BETA> for any beta")
    p.add_argument("--report-only", action="store_true",
                   help="only redraw the heatmaps and the pretraining figures of the kept runs")


def main(a):
    manifest = a.manifest or "configs/experiments/paper.pbtxt"
    study = Pretraining(manifest, load_manifest(manifest))
    if a.report_only:
        study.report()
        return
    study.run(a.names)
