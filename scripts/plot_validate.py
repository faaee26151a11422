#!/usr/bin/env python3
"""synil_validate's figures: every ranking's Spearman with its bootstrap interval, side by side;
and (schema 2, with a third path) every ranking's kept-label curve with its bootstrap band beside
the flat random expectation and the labels' own (oracle) curve.

usage: plot_validate.py validate.json intervals.png [kept_label_curves.png]
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


BASELINES = ("duration", "path_length", "idle_share", "mean_squared_jerk")


def plot_curves(report, path):
    """Mean label of the kept episodes against the share kept, one panel per ranking."""
    curve = report.get("kept_label_curve")
    rows = [r for r in report["rankings"] if r.get("kept_label_curve")]
    if not curve or not rows:
        return
    n = report["episodes"]
    kept_share = [k / n for k in curve["kept"]]
    cols = 4
    lines = (len(rows) + cols - 1) // cols
    fig, axes = plt.subplots(lines, cols, figsize=(3.2 * cols, 2.6 * lines + 0.6),
                             sharex=True, sharey=True, squeeze=False)
    oracle = curve["oracle"]["mean_label"]
    for ax, r in zip(axes.flat, rows):
        c = r["kept_label_curve"]
        low = [v if v is not None else float("nan") for v in c["band_low"]]
        high = [v if v is not None else float("nan") for v in c["band_high"]]
        color = "tab:gray" if r["name"] in BASELINES else "tab:blue"
        ax.fill_between(kept_share, low, high, color=color, alpha=0.25, lw=0)
        ax.plot(kept_share, c["mean_label"], color=color, lw=1.5)
        ax.plot(kept_share, oracle, color="tab:green", lw=0.8, ls="--")
        ax.axhline(curve["mean_label"], color="black", lw=0.8, ls=":")
        area = c["area"]
        ax.set_title(f'{r["name"]}: area {area:+.3g}' if area is not None else r["name"],
                     fontsize=8)
    axes[0, 0].invert_xaxis()  # shared: once for all panels; removal runs left to right
    for ax in axes.flat[len(rows):]:
        ax.axis("off")
    for col in range(cols):  # the lowest drawn panel of each column carries the axis
        used = [axes[line, col] for line in range(lines) if line * cols + col < len(rows)]
        if used:
            used[-1].xaxis.set_tick_params(labelbottom=True)
            used[-1].set_xlabel("share of episodes kept", fontsize=8)
    for ax in axes[:, 0]:
        ax.set_ylabel("mean label of the kept", fontsize=8)
    boot = report["bootstrap"]
    fig.suptitle(f'{report["input"].split("/")[-1]}: kept-label curves, '
                 f'{int(100 * boot["level"])} % band ({boot["resamples"]} resamples); '
                 f'dotted: random (mean label), dashed: the labels themselves', fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    if len(sys.argv) not in (3, 4):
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
    colors = ["tab:gray" if r["name"] in BASELINES else "tab:blue" for r in rows]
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
    if len(sys.argv) == 4:
        plot_curves(report, sys.argv[3])


if __name__ == "__main__":
    main()
