#!/usr/bin/env python3
"""One line per run of tools/run_lag_parity.sh: when the success rate first
held 0.95 (mean over 50 updates), its mean over the last 20% of updates and
the lowest 50-update mean over the second half (a collapse after solving
shows there), the mean policy lag and the wall time.
    tools/lag_parity_summary.py OUT_DIR"""
import csv
import glob
import os
import statistics
import sys

import rundir


def summarize(run_dir):
    rows = [r for r in rundir.metrics_csv_rows(run_dir) if r['success_rate'] != '']
    success = [float(r['success_rate']) for r in rows]
    steps = [float(r['env_steps']) for r in rows]
    held = next((steps[i] for i in range(50, len(success)) if sum(success[i - 50:i]) / 50 >= 0.95), None)
    return {
        'held_0.95_at': held,
        'last_20pct_mean': statistics.mean(success[int(len(success) * 0.8):]),
        'second_half_min': min(sum(success[i - 50:i]) / 50 for i in range(max(50, len(success) // 2), len(success) + 1)),
        'mean_lag': statistics.mean(float(r['policy_lag']) for r in rows),
        'elapsed_s': float(rows[-1]['elapsed_s']),
    }


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    runs = sorted(d for d in glob.glob(os.path.join(sys.argv[1], '*-s*')) if os.path.isdir(d))
    by_variant = {}
    for d in runs:
        variant, seed = os.path.basename(d).rsplit('-s', 1)
        by_variant.setdefault(variant, []).append((int(seed), summarize(d)))
    for variant, results in by_variant.items():
        for seed, s in sorted(results):
            held = f"{s['held_0.95_at'] / 1e3:.0f}k" if s['held_0.95_at'] else 'never'
            print(f"{variant} seed {seed}: 0.95 held at {held}, last 20% {s['last_20pct_mean']:.3f}, "
                  f"second-half min {s['second_half_min']:.2f}, lag {s['mean_lag']:.2f}, {s['elapsed_s']:.0f} s")


if __name__ == '__main__':
    main()
