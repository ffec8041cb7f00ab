#!/usr/bin/python3
"""The curriculum's path of option-discovery runs, one line per run: the update
of each growth with the options reached just before it, and the options moved
at each K, from a run's metrics (metrics.jsonl or an archived metrics.jsonl.xz).

    tools/option_path.py RUN_DIR_OR_METRICS ...
    tools/option_path.py results/option_seeds/tuning2-base-seeds11-20/seed-*

On the FourRooms quick start, a growth K 4 -> 7 with 3 of 4 options reached
(one pair merged) was followed by repeated merges at K 7 and a late K 11
(results/log.md, "Tuning round 2").
"""
import json
import lzma
import os
import sys

import rundir


def metrics_rows(path):
    if os.path.isdir(path):
        try:
            yield from rundir.metrics_rows(path)
        except FileNotFoundError as e:
            sys.exit(f"option_path: {e}")
        return
    opener = lzma.open if path.endswith(".xz") else open
    with opener(path, "rt") as f:
        for line in f:
            try:
                yield json.loads(line)
            except json.JSONDecodeError:  # the line a running learner is writing
                continue


def path_of(rows):
    growths, moves, prev = [], {}, None
    for r in rows:
        if prev is not None and r["K"] != prev["K"]:
            growths.append((prev["K"], r["K"], r["version"], int(prev["options_reached"])))
        moved = r.get("option_moved")
        if isinstance(moved, (int, float)) and moved == moved:  # NaN and null: no move at this update
            moves[r["K"]] = moves.get(r["K"], 0) + 1
        prev = r
    return growths, moves, prev


def main(paths):
    if not paths:
        sys.exit(__doc__)
    for p in paths:
        growths, moves, last = path_of(metrics_rows(p))
        if last is None:
            print(f"{p}: no metrics yet")
            continue
        steps = ", ".join(f"K {a}->{b} at {u} ({reached} of {a} reached)" for a, b, u, reached in growths)
        moved = ", ".join(f"{n} at K {k}" for k, n in sorted(moves.items())) or "none"
        print(f"{p}: update {last['version']}, K {last['K']}, {int(last['options_reached'])} reached; "
              f"{steps or 'no growth'}; moves: {moved}")


if __name__ == "__main__":
    main(sys.argv[1:])
