#!/usr/bin/python3
"""Draws irvic-heatmap's JSON as a PNG: the on-policy map of necessary option
information, the exact map from every free cell, and where each option ends.

    tools/plot_heatmap.py RUN_DIR/heatmap.json OUT.png [--title TEXT]
"""
import argparse
import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402


def grid(rows):
    return np.array([[math.nan if v is None else v for v in row] for row in rows], dtype=float)


def draw_layout(ax, layout):
    walls = np.array([[1.0 if c == "#" else math.nan for c in row] for row in layout])
    doors = np.array([[1.0 if c == "D" else math.nan for c in row] for row in layout])
    ax.imshow(walls, cmap=ListedColormap(["#444444"]), vmin=0, vmax=1)
    ax.imshow(doors, cmap=ListedColormap(["#c8a000"]), vmin=0, vmax=1)
    ax.set_xticks([])
    ax.set_yticks([])


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("heatmap_json")
    ap.add_argument("out_png")
    ap.add_argument("--title", default=None)
    args = ap.parse_args()
    with open(args.heatmap_json) as f:
        h = json.load(f)

    k = h["K"]
    cols = min(k, 8)
    option_rows = int(math.ceil(k / cols))
    fig = plt.figure(figsize=(max(10, 1.4 * cols), 4.6 + 1.5 * option_rows))
    gs = fig.add_gridspec(1 + option_rows, max(cols, 2), height_ratios=[3] + [1] * option_rows)
    # The two maps split the top row in halves, with room for each colorbar.
    top = gs[0, :].subgridspec(1, 2, wspace=0.25)

    what = "KL(p(z|omega,x) || N(0,I))" if h["objective"] != "DIAYN" else "KL(pi(.|x,omega) || mean pi)"
    for i, (key, name) in enumerate([("value", "on-policy, random spawns and options"),
                                     ("exact", "every free cell, direction and option")]):
        ax = fig.add_subplot(top[0, i])
        im = ax.imshow(grid(h[key]), cmap="Reds", vmin=0, vmax=1)
        draw_layout(ax, h["layout"])
        ax.set_title(name, fontsize=9)
        fig.colorbar(im, ax=ax, fraction=0.046, pad=0.02)
    for o in range(k):
        ax = fig.add_subplot(gs[1 + o // cols, o % cols])
        final = grid(h["final_states"][o])
        total = np.nansum(final)
        final[final == 0] = math.nan
        ax.imshow(final / total if total > 0 else final, cmap="Blues", vmin=0)
        draw_layout(ax, h["layout"])
        ax.set_title(f"option {o} ends", fontsize=7)

    # DIAYN has no bottleneck: its runs carry the config's beta unused.
    method = h["objective"] if h["objective"] == "DIAYN" else f"{h['objective']} (beta={h['beta']:g})"
    title = args.title or (f"{method} on {h['env']}: necessary option information "
                           f"{what}, e = {h['empowerment']:.2f} nats, K = {k}")
    if h.get("doorway_ratio") is not None:
        title += f", doorway ratio {h['doorway_ratio']:.2f}"
        if h.get("doorway_ratio_exact") is not None:
            title += f" (exact {h['doorway_ratio_exact']:.2f})"
        if h.get("doorway_percentile") is not None:
            title += f", doorway percentile {h['doorway_percentile']:.2f}"
    fig.suptitle(title, fontsize=10)
    fig.savefig(args.out_png, dpi=110, bbox_inches="tight")
    print(f"wrote {args.out_png}")


if __name__ == "__main__":
    main()
