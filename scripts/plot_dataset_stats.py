#!/usr/bin/env python3
"""Plots synil_dataset_stats output: per operator, the distribution of duration, idle fraction,
path length and pauses, and the strategy (approach order) histogram. Writes
DIR/dataset_stats.png from DIR/dataset_stats.csv."""
import argparse
import csv
import os
from collections import Counter

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("stats_dir", help="the --out-dir of synil_dataset_stats")
    args = parser.parse_args()
    path = os.path.join(args.stats_dir, "dataset_stats.csv")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no episodes")
    tier_rank = {"better": 0, "okay": 1, "worse": 2}
    ops = sorted({r["operator"] for r in rows},
                 key=lambda o: (tier_rank.get(next(r["tier"] for r in rows if r["operator"] == o), 3), o))
    panels = [("steps", "duration [steps]"), ("idle_fraction", "idle fraction (< 0.02 m/s)"),
              ("path_length", "eef path [m]"), ("pauses", "pauses >= 10 steps")]
    fig, axes = plt.subplots(1, len(panels) + 1, figsize=(4 * (len(panels) + 1), 4.2))
    labels = [o.replace("_operator_", "_") for o in ops]
    for ax, (key, title) in zip(axes, panels):
        data = [[float(r[key]) for r in rows if r["operator"] == o] for o in ops]
        ax.boxplot(data, labels=labels)
        ax.set_title(title)
        ax.tick_params(axis="x", rotation=45)
    ax = axes[-1]
    approaches = sorted({r["approach"] for r in rows})
    bottom = [0] * len(ops)
    for a in approaches:
        counts = [Counter(r["approach"] for r in rows if r["operator"] == o)[a] for o in ops]
        ax.bar(labels, counts, bottom=bottom, label=a)
        bottom = [b + c for b, c in zip(bottom, counts)]
    ax.set_title("approach order (demos)")
    ax.tick_params(axis="x", rotation=45)
    ax.legend()
    fig.tight_layout()
    out = os.path.join(args.stats_dir, "dataset_stats.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
