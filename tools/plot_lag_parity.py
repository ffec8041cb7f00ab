#!/usr/bin/env python3
"""Learning curves of runs side by side, one panel per task: each run thin,
each variant's median over its runs thick, against env steps.
    tools/plot_lag_parity.py OUT.png --panel "TITLE|METRIC|LABEL=GLOB|LABEL=GLOB..." [--panel ...]
GLOB matches run dirs (each with a metrics.csv), e.g. the variants of
tools/run_lag_parity.sh or the seeds of tools/run_option_seeds.sh:
    tools/plot_lag_parity.py results/lag_parity.png \\
        --panel "N2S4|success_rate|lag 0=runs/lag-parity/n2s4/lag0-s*|lag 1, V-trace=runs/lag-parity/n2s4/lag1-vtrace-s*"
METRIC is a metrics.csv column, smoothed over 50 updates."""
import argparse
import csv
import glob
import os
import statistics
import sys

import rundir

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt

from plot_pretraining import smooth

SMOOTH_UPDATES = 50
GRID_POINTS = 200


def curve(run_dir, metric):
    rows = [r for r in rundir.metrics_csv_rows(run_dir) if r.get(metric) not in (None, '')]
    if not rows:
        sys.exit(f'{rundir.path(run_dir, "metrics_csv")} has no column {metric!r} with values')
    steps = [float(r['env_steps']) for r in rows]
    return steps, smooth([float(r[metric]) for r in rows], SMOOTH_UPDATES)


def value_at(steps, values, x):
    i = next((k for k, s in enumerate(steps) if s >= x), len(steps) - 1)
    return values[i]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('out')
    parser.add_argument('--panel', action='append', required=True)
    args = parser.parse_args()
    fig, axes = plt.subplots(1, len(args.panel), figsize=(5.5 * len(args.panel), 4), squeeze=False)
    for ax, panel in zip(axes[0], args.panel):
        parts = panel.split('|')
        if len(parts) < 3 or any('=' not in p for p in parts[2:]):
            sys.exit(f'--panel {panel!r}: expected "TITLE|METRIC|LABEL=GLOB|..."')
        title, metric = parts[0], parts[1]
        for colour, spec in zip(plt.rcParams['axes.prop_cycle'].by_key()['color'], parts[2:]):
            label, pattern = spec.split('=', 1)
            runs = sorted(d for d in glob.glob(pattern) if rundir.exists(d, 'metrics_csv'))
            if not runs:
                sys.exit(f'--panel {title!r}: no run dir with a metrics.csv matches {pattern!r}')
            curves = [curve(d, metric) for d in runs]
            for steps, values in curves:
                ax.plot(steps, values, color=colour, alpha=0.25, linewidth=0.8)
            end = min(steps[-1] for steps, _ in curves)
            grid = [end * (i + 1) / GRID_POINTS for i in range(GRID_POINTS)]
            median = [statistics.median(value_at(s, v, x) for s, v in curves) for x in grid]
            ax.plot(grid, median, color=colour, linewidth=2, label=f'{label} (median of {len(runs)})')
        ax.set_title(title)
        ax.ticklabel_format(axis='x', style='sci', scilimits=(0, 0))
        ax.set_xlabel('env steps')
        ax.set_ylabel(f'{metric} (mean over {SMOOTH_UPDATES} updates)')
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f'wrote {args.out}')


if __name__ == '__main__':
    main()
