#!/usr/bin/python3
"""Compares two run dirs' metrics.csv and evaluation.csv, timing columns left
out: a refactoring that keeps behaviour gives the same rows for the same seed.

    tools/same_metrics.py RUN_DIR_A RUN_DIR_B [--ignore COLUMN,...]

Exits 1 and names the first differing row and column, else prints how many
rows and columns matched. --ignore leaves more metrics.csv columns out (a
change meant to move them). The runs must be deterministic: embedded actors,
runtime.max_policy_lag=0 (deploy/quickstart.sh and the transfer configs).
"""
import csv
import sys

import rundir

# Wall-clock measures, and what depends on when actors joined.
TIMING = {"elapsed_s", "steps_per_s", "wait_ms", "update_ms", "steps_per_s_10s", "actors"}


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def compare(a, b, name, ignored=()):
    ra, rb = rows(rundir.path(a, name)), rows(rundir.path(b, name))
    if len(ra) != len(rb):
        sys.exit(f"{name}: {len(ra)} rows in {a}, {len(rb)} in {b}")
    cols = [c for c in ra[0] if c not in TIMING and c not in ignored] if ra else []
    if ra and set(ra[0]) != set(rb[0]):
        sys.exit(f"{name}: columns differ: {sorted(set(ra[0]) ^ set(rb[0]))}")
    for i, (x, y) in enumerate(zip(ra, rb)):
        for c in cols:
            if x[c] != y[c]:
                sys.exit(f"{name} row {i + 1} ({x.get('version', '')}), column {c}: {x[c]} against {y[c]}")
    left_out = sorted((TIMING | set(ignored)) & set(ra[0] if ra else {}))
    print(f"{name}: {len(ra)} rows x {len(cols)} columns the same (left out: {', '.join(left_out)})")


def main():
    args = sys.argv[1:]
    ignored = ()
    if len(args) == 4 and args[2] == "--ignore":
        ignored = tuple(c for c in args[3].split(",") if c)
        args = args[:2]
    if len(args) != 2:
        sys.exit(__doc__)
    a, b = args
    compare(a, b, "metrics_csv", ignored)
    if rundir.exists(a, "evaluation_csv") or rundir.exists(b, "evaluation_csv"):
        compare(a, b, "evaluation_csv")


if __name__ == "__main__":
    main()
