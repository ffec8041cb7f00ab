#!/usr/bin/python3
"""The option decoder's confusion over a run: C[i][j] = mean q(omega = j | s0, sf)
over the episodes of option i, as the learner reports it every
curriculum_interval updates in metrics.jsonl (keys confusion_I_J). Draws
the matrix at evenly spaced reports, and below it each option's diagonal
and the most confused pair's C_ij + C_ji over updates, with the updates at
which an option was moved to a fresh slot (merged_option_threshold) and at
which K grew.

    tools/plot_confusion.py RUN_DIR OUT.png [--panels N]
"""
import argparse
import math
import os
import re

import rundir

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

KEY = re.compile(r"^confusion_(\d+)_(\d+)$")


def read_reports(run_dir):
    """[(update, K, matrix rows)], and the updates where options moved and K grew."""
    reports, moves, growths = [], [], []
    last_k = None
    for row in rundir.metrics_rows(run_dir):
        update = row["version"]
        if row.get("option_moved") is not None:
            moves.append(update)
        k = row.get("K")
        if last_k is not None and k != last_k:
            growths.append(update)
        last_k = k
        cells = {}
        for key, value in row.items():
            m = KEY.match(key)
            if m:
                cells[(int(m.group(1)), int(m.group(2)))] = math.nan if value is None else value
        if not cells:
            continue
        n = max(i for i, _ in cells) + 1
        reports.append((update, n, [[cells.get((i, j), math.nan) for j in range(n)] for i in range(n)]))
    return reports, moves, growths


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir")
    parser.add_argument("out")
    parser.add_argument("--panels", type=int, default=6, help="matrices drawn, evenly spaced over the reports")
    args = parser.parse_args()
    reports, moves, growths = read_reports(args.run_dir)
    if not reports:
        raise SystemExit(f"{rundir.path(args.run_dir, 'metrics_jsonl')} has no confusion reports (a run from before they were kept?)")
    panels = min(args.panels, len(reports))
    picks = [reports[round(i * (len(reports) - 1) / max(1, panels - 1))] for i in range(panels)]
    fig = plt.figure(figsize=(2.6 * panels, 6.2))
    grid = fig.add_gridspec(2, panels, height_ratios=[1, 1.1])
    for p, (update, n, matrix) in enumerate(picks):
        ax = fig.add_subplot(grid[0, p])
        ax.imshow(matrix, vmin=0, vmax=1, cmap="viridis")
        ax.set_title(f"update {update:.0f}, K {n}", fontsize=8)
        ax.set_xlabel("decoded j", fontsize=7)
        if p == 0:
            ax.set_ylabel("drawn i", fontsize=7)
        ax.set_xticks(range(n))
        ax.set_yticks(range(n))
        ax.tick_params(labelsize=5)
    ax = fig.add_subplot(grid[1, :])
    k_max = max(n for _, n, _ in reports)
    for i in range(k_max):
        pts = [(u, m[i][i]) for u, n, m in reports if i < n and not math.isnan(m[i][i])]
        if pts:
            ax.plot([u for u, _ in pts], [c for _, c in pts], linewidth=0.8, label=f"C{i}{i}")
    pair = []
    for u, n, m in reports:
        best = max((m[i][j] + m[j][i] for i in range(n) for j in range(i + 1, n)
                    if not math.isnan(m[i][j] + m[j][i])), default=math.nan)
        pair.append((u, best))
    ax.plot([u for u, _ in pair], [c for _, c in pair], color="black", linewidth=1.6, label="max C_ij + C_ji")
    for u in growths:
        ax.axvline(u, color="grey", linestyle=":", linewidth=0.8)
    for u in moves:
        ax.axvline(u, color="red", linestyle="--", linewidth=0.8)
    ax.set_xlabel("update (dotted: K grew, dashed red: an option moved to a fresh slot)")
    ax.set_ylabel("mean q")
    ax.set_ylim(0, 2)
    ax.legend(fontsize=6, ncol=6, loc="upper right")
    fig.suptitle(f"decoder confusion of {os.path.basename(os.path.normpath(args.run_dir))}")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
