#!/usr/bin/env python3
"""The files of a run directory, for the scripts: the Python twin of
learner/run_paths.h (docs/protocol.md, "Run directory"). A run reached its
step budget when it has done.json, its one "finished" marker; archived runs
from before done.json get one from `tools/rundir.py migrate DIR...`.

  tools/rundir.py path RUN NAME      # e.g. tools/rundir.py path runs/x metrics_csv
  tools/rundir.py finished RUN       # exit status 0 when finished
  tools/rundir.py rank RUN R         # rank R's run dir in a data-parallel run's dir
  tools/rundir.py migrate DIR...     # done.json for finished runs under DIR that lack it
"""
import csv
import json
import lzma
import os
import sys

FILES = {
    "config": "config.pbtxt",
    "run_id": "run_id",
    "lock": "learner.lock",
    "endpoint": "endpoint",
    "live_view": "live_view",  # the learner's live view address while it runs
    "checkpoints": "checkpoints",
    "validated": "validated",  # the parameters of every validation (evaluation.keep_validated_parameters)
    "test_curve_json": "test_curve.json",  # irvic-evaluate --parameters validated on the test layouts
    "artifact": "artifact",
    "artifact_description": os.path.join("artifact", "artifact.json"),
    "metrics_csv": "metrics.csv",
    "metrics_jsonl": "metrics.jsonl",
    "metrics_jsonl_xz": "metrics.jsonl.xz",  # as results/ archives it
    "evaluation_csv": "evaluation.csv",
    "held_out_json": "held_out.json",  # irvic-evaluate's JSON on the layouts drawn after a study's freeze
    "resumes_jsonl": "resumes.jsonl",  # one line per resume: {"version", "env_steps", "checkpoint", "at"}
    "evaluation_json": "evaluation.json",
    "done": "done.json",
    "heatmap_json": "heatmap.json",
    "heatmap_png": "heatmap.png",
    "heatmap_txt": "heatmap.txt",    # deploy/quickstart.sh's copy of irvic-heatmap's verdict
    "confusion_png": "confusion.png",
    "learner_log": "learner.log",   # deploy/launch.sh's copy of the learner's output
    "actor_logs": "actors",         # deploy/launch.sh's actor-K.log of each actor
    "keys": "keys",                 # deploy/launch.sh's CURVE keys (--curve)
    "launch_log": "launch.log",     # the study runners' log of deploy/launch.sh
    "soak_launch_log": "soak-launch.log",    # tools/soak/soak.py's
    "churn_launch_log": "churn-launch.log",  # tools/soak/churn.py's
    "wall_s": "wall_s",  # the study runners' wall time of a job (every segment of a resumed one)
    "wall_so_far_s": "wall_so_far_s",  # the same while it runs, so a killed segment's time is kept
    "cpu": "cpu",        # the CPU model a job or encoder ran on
    "commit": "commit",  # the code's commit a job ran ("+changes": with uncommitted changes)
    "final_test_rooms_reached": "final_test_rooms_reached",  # the table1 study's cache for older jobs
}


def path(run, name):
    if name not in FILES:
        raise KeyError(f"rundir: no file {name!r} in a run directory (one of: {', '.join(sorted(FILES))})")
    return os.path.join(run, FILES[name])


def rank(run, r):
    """Rank r's run dir in a data-parallel run's dir (deploy/launch_data_parallel.sh); rank 0's holds the metrics."""
    return os.path.join(run, f"rank-{r}")


def exists(run, name):
    return os.path.exists(path(run, name))


def finished(run):
    return exists(run, "done")


def read_json(run, name):
    with open(path(run, name)) as f:
        return json.load(f)


def metrics_rows(run):
    """The run's metrics rows (metrics.jsonl, or an archive's metrics.jsonl.xz),
    as dicts; a last line cut short (a running learner's, or a crash's) is left out."""
    for name, opener in (("metrics_jsonl", open), ("metrics_jsonl_xz", lzma.open)):
        if exists(run, name):
            with opener(path(run, name), "rt") as f:
                return [json.loads(line) for line in f if line.endswith("\n")]
    raise FileNotFoundError(f"no metrics.jsonl(.xz) in {run}")


def metrics_csv_rows(run):
    """metrics.csv's rows, as dicts of strings."""
    with open(path(run, "metrics_csv"), newline="") as f:
        return list(csv.DictReader(f))


def _migrated_done(run):
    """done.json for a finished run archived before it existed, or None."""
    if exists(run, "evaluation_json"):  # goal-driven jobs: written at their end
        e = read_json(run, "evaluation_json")
        return {"env_steps": e["env_steps"], "elapsed_s": e["elapsed_s"], "migrated_from": FILES["evaluation_json"]}
    # Encoders: archived (config and artifact, no checkpoints) only once their run had finished.
    if exists(run, "artifact_description") and exists(run, "config") and not exists(run, "checkpoints"):
        return {"migrated_from": "an encoder archived when its run had finished (" + FILES["artifact"] + "/)"}
    return None


def migrate(roots):
    written = 0
    for root in roots:
        for d, _, files in os.walk(root):
            if FILES["config"] not in files or FILES["done"] in files:
                continue
            done = _migrated_done(d)
            if done is None:
                continue
            with open(path(d, "done"), "w") as f:
                f.write(json.dumps(done) + "\n")
            written += 1
    print(f"rundir: wrote done.json in {written} finished run dirs")


def main(argv):
    if len(argv) >= 3 and argv[0] == "path":
        print(path(argv[1], argv[2]))
    elif len(argv) == 2 and argv[0] == "finished":
        sys.exit(0 if finished(argv[1]) else 1)
    elif len(argv) == 3 and argv[0] == "rank":
        print(rank(argv[1], int(argv[2])))
    elif len(argv) >= 2 and argv[0] == "migrate":
        migrate(argv[1:])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except KeyError as e:
        sys.exit(e.args[0])
