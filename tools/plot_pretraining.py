#!/usr/bin/python3
"""Pretraining curves of option-discovery runs: empowerment (with log K) and K
against env steps, one line per run.

    tools/plot_pretraining.py OUT.png RUN_DIR [RUN_DIR...]
"""
import csv
import math
import os
import sys

import rundir

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(run_dir):
    rows = rundir.metrics_csv_rows(run_dir)
    def col(name):
        return [float(r[name]) if r.get(name) not in (None, "") else math.nan for r in rows]
    return col("env_steps"), col("empowerment"), col("log_K"), col("K")


def smooth(xs, n=25):
    out, acc = [], []
    for x in xs:
        acc.append(x)
        if len(acc) > n:
            acc.pop(0)
        good = [a for a in acc if not math.isnan(a)]
        out.append(sum(good) / len(good) if good else math.nan)
    return out


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, runs = sys.argv[1], sys.argv[2:]
    fig, (ax_e, ax_k) = plt.subplots(1, 2, figsize=(11, 4))
    for run in runs:
        steps, emp, log_k, k = read(run)
        label = os.path.basename(os.path.normpath(run))
        line, = ax_e.plot([s / 1e6 for s in steps], smooth(emp), label=f"{label} empowerment")
        ax_e.plot([s / 1e6 for s in steps], log_k, color=line.get_color(), linestyle=":", label=f"{label} log K")
        ax_k.plot([s / 1e6 for s in steps], k, color=line.get_color(), label=label)
    ax_e.set_xlabel("env steps (M)")
    ax_e.set_ylabel("nats")
    ax_e.set_title("empowerment (moving average of 25 updates) and log K")
    ax_e.legend(fontsize=7)
    ax_k.set_xlabel("env steps (M)")
    ax_k.set_ylabel("K")
    ax_k.set_title("options in the curriculum")
    ax_k.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
