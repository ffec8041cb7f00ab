"""Round 5's second question, post hoc: does anything a run logs (without the
doorways' positions) tell a landed map from a failed one, so that an
acceptance test with a restart could pick runs? Over the archived runs of the
four studies that reached >= 8 options and >= 1.5 nats, each logged metric
averaged over the last 200 updates, and two label-free statistics of the
on-policy map (its mean, the top decile's share of its mass): the AUROC of
each for "in range" (0.5: no information; 1 or 0: a perfect split).
Run from the repository root:
  /usr/bin/python3 results/option_seeds/round5-member-8M/signals_vs_verdict.py
"""
import csv
import glob
import json
import lzma
import os
import statistics
import sys

sys.path.insert(0, "tools")
import rundir  # noqa: E402

STUDIES = ["confirm-round1-c7bc9fe", "confirm-round2-529cc97", "round4-T1-horizon40", "round4-T2-horizon50"]


def runs():
    for study in STUDIES:
        with open(f"results/option_seeds/{study}/seeds.tsv") as f:
            table = {r["seed"]: r for r in csv.DictReader(f, delimiter="\t")}
        for d in glob.glob(f"results/option_seeds/{study}/seed-*"):
            row = table.get(os.path.basename(d)[len("seed-"):])
            if not row or not rundir.exists(d, "metrics_jsonl_xz"):
                continue
            if float(row["options_reached"]) < 8 or float(row["empowerment"]) < 1.5:
                continue
            with lzma.open(rundir.path(d, "metrics_jsonl_xz"), "rt") as f:
                tail = [json.loads(line) for line in f][-200:]
            signals = {}
            for k in tail[-1]:
                xs = [r[k] for r in tail if isinstance(r.get(k), (int, float))]
                if len(xs) >= 100:
                    signals[k] = statistics.fmean(xs)
            with open(rundir.path(d, "heatmap_json")) as f:
                cells = sorted((v for r in json.load(f)["value"] for v in r if v is not None), reverse=True)
            signals["map: mean cell"] = statistics.fmean(cells)
            signals["map: top decile's share"] = sum(cells[:len(cells) // 10]) / sum(cells)
            yield row["in_range"] == "yes", signals


def auroc(rows, key):
    pos = [s[key] for landed, s in rows if landed]
    neg = [s[key] for landed, s in rows if not landed]
    return sum((p > n) + 0.5 * (p == n) for p in pos for n in neg) / (len(pos) * len(neg))


def main():
    rows = list(runs())
    print(f"{len(rows)} runs with >= 8 options and >= 1.5 nats, {sum(r[0] for r in rows)} in range")
    keys = set.intersection(*(set(s) for _, s in rows))
    for w, k in sorted(((auroc(rows, k), k) for k in keys), key=lambda x: -abs(x[0] - 0.5))[:10]:
        print(f"  {k:32s} AUROC {w:.3f}")


if __name__ == "__main__":
    main()
