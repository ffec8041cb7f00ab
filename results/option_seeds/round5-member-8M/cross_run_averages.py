"""Round 5's question, post hoc: would the map averaged over M independent runs
(an ensemble) land where single runs do not? For each study, over M-subsets of
its archived runs (all pairs / 400 random triples, seed 0): the share whose
mean on-policy map (each run's normalized map, averaged, renormalized to
[0, 1]) passes the map's thresholds (ratio >= 2, percentile >= 0.9, AUC >= 0.8
as a point, no interval), and the share passing the whole verdict with the
members' mean options reached >= 8 and mean nats >= 1.5 (plain), or over the
members that pass those two alone (accepting; all when none does). The
doorway statistics are the heatmap tool's (tools/heatmap/cell_map.cpp),
re-implemented; the first line checks them against the tool on one map.
Run from the repository root:
  python3 results/option_seeds/round5-member-8M/cross_run_averages.py confirm-round2-529cc97 round4-T1-horizon40 round4-T2-horizon50
"""
import bisect
import glob
import itertools
import json
import os
import random
import statistics
import sys

sys.path.insert(0, "tools")
import rundir  # noqa: E402


def load(study):
    runs = {}
    for d in glob.glob(f"results/option_seeds/{study}/seed-*"):
        if rundir.exists(d, "heatmap_json"):
            runs[int(os.path.basename(d)[len("seed-"):])] = json.load(open(rundir.path(d, "heatmap_json")))
    return runs


def stats(m):
    h, w = len(m), len(m[0])
    door = lambda x, y: x == w // 2 or y == w // 2  # noqa: E731
    val = lambda x, y: 0 <= x < w and 0 <= y < h and m[y][x] is not None  # noqa: E731
    cells = [(x, y) for y in range(h) for x in range(w) if val(x, y)]
    vals = sorted(m[y][x] for x, y in cells)
    doors = [m[y][x] for x, y in cells if door(x, y)]
    inside = sorted(m[y][x] for x, y in cells if not door(x, y) and not any(
        val(x + dx, y + dy) and door(x + dx, y + dy) for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))))
    ratio = (sum(doors) / len(doors)) / (sum(vals) / len(vals))
    below = lambda s, d: bisect.bisect_left(s, d)  # noqa: E731
    ties = lambda s, d: bisect.bisect_right(s, d) - bisect.bisect_left(s, d)  # noqa: E731
    pct = sum((below(vals, d) + 0.5 * (ties(vals, d) - 1)) / (len(vals) - 1) for d in doors) / len(doors)
    auc = sum(below(inside, d) + 0.5 * ties(inside, d) for d in doors) / (len(doors) * len(inside))
    return ratio, pct, auc


def mean_map(maps):
    h, w = len(maps[0]), len(maps[0][0])
    out = [[None if maps[0][y][x] is None else statistics.fmean(m[y][x] for m in maps) for x in range(w)]
           for y in range(h)]
    flat = [v for r in out for v in r if v is not None]
    lo, hi = min(flat), max(flat)
    return [[None if v is None else (v - lo) / (hi - lo) for v in r] for r in out]


def map_passes(runs):
    r, p, a = stats(mean_map([d["value"] for d in runs]))
    return r >= 2 and p >= 0.9 and a >= 0.8


def verdict(runs):
    return (statistics.fmean(d["options_reached"] for d in runs) >= 8
            and statistics.fmean(d["empowerment"] for d in runs) >= 1.5 and map_passes(runs))


def main(studies):
    one = next(iter(load(studies[0]).values()))
    print("check (ours; the tool's):", [round(x, 4) for x in stats(one["value"])],
          [round(one[k], 4) for k in ("doorway_ratio", "doorway_percentile", "doorway_auc")])
    for study in studies:
        runs = load(study)
        seeds = sorted(runs)
        alone = sum(verdict([runs[s]]) for s in seeds)
        print(f"{study}: {len(seeds)} runs, {alone} pass alone (point AUC)")
        for m in (2, 3):
            subsets = list(itertools.combinations(seeds, m))
            random.seed(0)
            if len(subsets) > 400:
                subsets = random.sample(subsets, 400)
            maps = plain = accepting = 0
            for sub in subsets:
                members = [runs[s] for s in sub]
                maps += map_passes(members)
                plain += verdict(members)
                accepted = [d for d in members if d["options_reached"] >= 8 and d["empowerment"] >= 1.5] or members
                accepting += verdict(accepted)
            n = len(subsets)
            print(f"  {m} runs averaged, {n} subsets: map {maps / n:.2f}, verdict plain {plain / n:.2f}, "
                  f"accepting {accepting / n:.2f}")


if __name__ == "__main__":
    main(sys.argv[1:])
