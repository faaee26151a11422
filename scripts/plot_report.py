#!/usr/bin/env python3
"""Plots of a synil_report run (Debian's python3-matplotlib, no display needed):
reward_scatter.png (summed SSRR reward vs summed true dense progress per window, by tier, like
the paper's reward-comparison figure) and tier_scores.png (synergy score distribution per tier)."""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"better": "tab:green", "okay": "tab:orange", "worse": "tab:red"}


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("report_dir", help="the --out-dir of synil_report (holds windows.csv)")
    args = parser.parse_args()
    with open(os.path.join(args.report_dir, "windows.csv")) as f:
        rows = list(csv.DictReader(f))
    lengths = sorted({int(r["length"]) for r in rows})
    fig, axes = plt.subplots(1, len(lengths), figsize=(5.5 * len(lengths), 4.5), squeeze=False)
    for ax, length in zip(axes[0], lengths):
        for tier, color in COLORS.items():
            sel = [r for r in rows if int(r["length"]) == length and r["tier"] == tier]
            ax.scatter([float(r["true_sum"]) for r in sel], [float(r["predicted_sum"]) for r in sel],
                       s=6, alpha=0.5, color=color, label=f"{tier} ({len(sel)})")
        ax.set_xlabel(f"true dense progress, summed over {length} steps")
        ax.set_ylabel(f"SSRR reward, summed over {length} steps")
        ax.set_title(f"{length}-step windows")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.report_dir, "reward_scatter.png"), dpi=110)

    fig, ax = plt.subplots(figsize=(6, 4))
    h = lengths[0]
    for tier, color in COLORS.items():
        scores = [float(r["synergy_score"]) for r in rows
                  if int(r["length"]) == h and r["tier"] == tier and r["synergy_score"]]
        if scores:
            ax.hist(scores, bins=40, alpha=0.5, color=color, label=f"{tier} ({len(scores)})",
                    density=True)
    ax.set_xlabel(f"synergy score xi of {h}-step windows")
    ax.set_ylabel("density")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.report_dir, "tier_scores.png"), dpi=110)
    print(f"wrote {args.report_dir}/reward_scatter.png and tier_scores.png")


if __name__ == "__main__":
    main()
