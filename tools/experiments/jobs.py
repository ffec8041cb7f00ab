"""Jobs of the studies: a learner and its actor processes over TCP
(deploy/launch.sh) in a run dir under runs/, whose small outputs (done.json,
evaluation files, wall time, config, CPU) are kept under results/jobs/
(mirroring runs/), which is committed: a job whose done.json is in its run
dir or there is not run again, so a study can be filled over several
sessions or machines; an interrupted one resumes from its checkpoint."""
import csv
import json
import math
import os
import shutil
import subprocess
import time

from experiments.common import ROOT, StudyError, code_commit, cpu_model, keep_metrics_compressed, rundir

ARCHIVE = os.path.join(ROOT, "results", "jobs")
ARCHIVED_FILES = ("done", "evaluation_json", "evaluation_csv", "wall_s", "config", "cpu", "commit", "resumes_jsonl",
                  "held_out_json", "test_curve_json")


def archive_dir(d):
    """Where the results of run dir d are kept, or None for a run dir outside runs/."""
    rel = os.path.relpath(os.path.abspath(d), os.path.join(ROOT, "runs"))
    return None if rel.startswith("..") else os.path.join(ARCHIVE, rel)


def result_dir(d):
    """The directory holding a finished job's results (the run dir, else its archive), or None."""
    for c in (d, archive_dir(d)):
        if c and rundir.finished(c):
            return c
    return None


def archive(d, files=ARCHIVED_FILES):
    """Copies a finished run dir's results (those of `files` it has) to its archive."""
    a = archive_dir(d)
    if not a:
        return
    os.makedirs(a, exist_ok=True)
    # "done" last: an archive that has it is complete, even after a kill mid-copy.
    for name in sorted(files, key=lambda n: n == "done"):
        if name == "metrics_jsonl_xz":  # the metrics, compressed
            keep_metrics_compressed(d, a)
        elif rundir.exists(d, name):
            shutil.copyfile(rundir.path(d, name), rundir.path(a, name))


def archive_if_missing(d, files=ARCHIVED_FILES):
    """Archives a finished run dir's results unless they already are."""
    a = archive_dir(d)
    if a and rundir.finished(d) and not rundir.finished(a):
        archive(d, files)


def listed_dirs(d):
    """A run-root directory and its archive, those that exist."""
    return [c for c in (d, archive_dir(d)) if c and os.path.isdir(c)]


def entries(d):
    """Names in a run-root directory or in its archive."""
    return sorted({n for c in listed_dirs(d) for n in os.listdir(c)})


def job_cpu(d):
    """The CPU a finished job ran on, or "not recorded" for jobs that predate the record."""
    if not rundir.exists(d, "cpu"):
        return "not recorded"
    with open(rundir.path(d, "cpu")) as f:
        return f.read().strip()


def job_commit(d):
    """The commit a finished job ran, or "not recorded" for jobs that predate the record."""
    if not rundir.exists(d, "commit"):
        return "not recorded"
    with open(rundir.path(d, "commit")) as f:
        return f.read().strip()


def resumes(d):
    """A job's resumes: the env steps each went on from ("3500800;7001600"), "none";
    for jobs from before resumes.jsonl, "not recorded", or the steps its
    evaluation.csv shows validated twice ("3500800 validated twice")."""
    if rundir.exists(d, "resumes_jsonl"):
        with open(rundir.path(d, "resumes_jsonl")) as f:
            steps = [str(json.loads(line)["env_steps"]) for line in f if line.strip()]
        return ";".join(steps) or "none"
    if rundir.exists(d, "commit"):  # recorded from the start: no file, no resume
        return "none"
    seen, repeated = set(), []
    with open(rundir.path(d, "evaluation_csv")) as f:
        for r in csv.DictReader(f):
            if r["split"] == "validation":
                if r["env_steps"] in seen and r["env_steps"] not in repeated:
                    repeated.append(r["env_steps"])
                seen.add(r["env_steps"])
    return f"{';'.join(repeated)} validated twice" if repeated else "not recorded"


def wall_s(d):
    """A finished job's wall time (s) over all its segments (jobs resumed before
    2026-12-25: the last one's), nan when not recorded."""
    if not rundir.exists(d, "wall_s"):
        return math.nan
    with open(rundir.path(d, "wall_s")) as f:
        return float(f.read())


def record(d, name, value):
    """Writes value to run file `name`; a job resumed under another value keeps both ("a;b")."""
    values = []
    if rundir.exists(d, name):
        with open(rundir.path(d, name)) as f:
            values = f.read().strip().split(";")
    if value not in values:
        values.append(value)
    with open(rundir.path(d, name), "w") as f:
        f.write(";".join(values) + "\n")


def launch(d, command, files=ARCHIVED_FILES):
    """Runs a job's launch command (output to its launch.log) unless its
    results exist; records its CPU and wall time and archives it.
    Returns (d, "ran" or "done before", wall s)."""
    if result_dir(d):
        archive_if_missing(d, files)
        return d, "done before", 0.0
    os.makedirs(d, exist_ok=True)
    record(d, "cpu", cpu_model())
    record(d, "commit", code_commit())
    wall = run_timed(d, command)
    if not rundir.finished(d):
        raise StudyError(f"{d} failed; see {rundir.path(d, 'launch_log')} and {rundir.path(d, 'learner_log')}")
    with open(rundir.path(d, "wall_s"), "w") as f:
        f.write(f"{wall:.1f}\n")
    archive(d, files)
    return d, "ran", wall


def run_timed(d, command, every_s=30):
    """Runs a job's command (output to its launch.log); returns its wall time
    over every segment: a segment killed before the end (a session's end) left
    its time in wall_so_far_s, which the next one goes on from."""
    before = 0.0
    if rundir.exists(d, "wall_so_far_s"):
        with open(rundir.path(d, "wall_so_far_s")) as f:
            before = float(f.read())
    start = time.time()

    def keep_wall_so_far():
        wall = before + time.time() - start
        with open(rundir.path(d, "wall_so_far_s"), "w") as f:
            f.write(f"{wall:.1f}\n")
        return wall

    with open(rundir.path(d, "launch_log"), "a") as log:
        proc = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
        while True:
            try:
                rc = proc.wait(timeout=every_s)
                break
            except subprocess.TimeoutExpired:
                keep_wall_so_far()
    wall = keep_wall_so_far()
    if rc != 0:
        raise StudyError(f"{d} failed (exit {rc}); see {rundir.path(d, 'launch_log')} and "
                         f"{rundir.path(d, 'learner_log')}")
    return wall


def launch_command(config, run_dir, sets, actors=2):
    """deploy/launch.sh: one learner and `actors` actor processes over TCP on a free port."""
    cmd = [os.path.join(ROOT, "deploy/launch.sh"), os.path.join(ROOT, config), "--actors", str(actors),
           "--run-dir", run_dir, "--url", "tcp://127.0.0.1:*"]
    for s in sets:
        cmd += ["--set", s]
    return cmd


def validation_successes(d):
    """[(env steps, success)] of a job's validation evaluations by env steps; a
    step validated twice (a resume before 2026-12-25 redid it without cutting
    the first) counts once, the resumed run's."""
    by_steps = {}
    with open(rundir.path(d, "evaluation_csv")) as f:
        for r in csv.DictReader(f):
            if r["split"] == "validation":
                by_steps[int(r["env_steps"])] = float(r["success_rate"])
    return sorted(by_steps.items())


def dips_after_solving(hist, solved=0.9, dip=0.8):
    """(validations after the first one >= solved, how many of them fell under dip): collapse after solving."""
    first = next((i for i, (_, v) in enumerate(hist) if v >= solved), None)
    after = [] if first is None else [v for _, v in hist[first + 1:]]
    return len(after), sum(v < dip for v in after)


def evaluation(d):
    """A finished transfer job's evaluation.json."""
    with open(rundir.path(d, "evaluation_json")) as f:
        return json.load(f)
