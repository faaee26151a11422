#!/usr/bin/env python3
"""synil_validate's figure: every ranking's Spearman with its bootstrap interval, side by side.

usage: plot_validate.py validate.json intervals.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        report = json.load(f)
    rows = [r for r in report["rankings"] if r["spearman"] is not None]
    names = [r["name"] for r in rows]
    rho = [r["spearman"] for r in rows]
    low = [r["spearman"] - (r["spearman_interval"][0] if r["spearman_interval"][0] is not None
                            else r["spearman"]) for r in rows]
    high = [(r["spearman_interval"][1] if r["spearman_interval"][1] is not None
             else r["spearman"]) - r["spearman"] for r in rows]
    fig, ax = plt.subplots(figsize=(7.5, 0.45 * len(rows) + 1.6))
    y = list(range(len(rows)))[::-1]
    colors = ["tab:gray" if r["name"] in ("duration", "path_length", "idle_share",
                                          "mean_squared_jerk") else "tab:blue" for r in rows]
    for yi, r, lo, hi, c in zip(y, rho, low, high, colors):
        ax.errorbar([r], [yi], xerr=[[lo], [hi]], fmt="none", ecolor=c, capsize=3)
    ax.scatter(rho, y, c=colors, zorder=3)
    ax.axvline(0.0, color="black", lw=0.8)
    ax.set_yticks(y)
    ax.set_yticklabels([f'{n} ({r["direction"]})' for n, r in zip(names, rows)])
    ax.set_xlim(-1.05, 1.05)
    boot = report["bootstrap"]
    ax.set_xlabel(f'Spearman with the labels\n({int(100 * boot["level"])} % interval, '
                  f'{boot["resamples"]} resamples of {boot["units"]} {boot["unit"]}s)')
    syn = report["synergy"]
    ax.set_title(f'{report["input"].split("/")[-1]}: H {syn["horizon"]}, S {syn["stride"]}, '
                 f'eta {syn["eta"]:g}; synil {report["synil_version"]}', fontsize=9)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)


if __name__ == "__main__":
    main()
