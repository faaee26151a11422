#!/usr/bin/env python3
"""learning_curves.png of a synil_pipeline run: success rate vs training steps per method, the
mean over seeds with the per-seed curves faint (like the paper's Robomimic learning curves).
Reads RUN_DIR/curves/<method>_seed<N>.csv (step,success_rate,mean_length,episodes, the IQL
weight diagnostics, eval_seconds; only step and success_rate are plotted).

A D4RL run (curves/<dataset>/<method>_seed<N>.csv, step,normalized_score,mean_return,...) gets
one panel per dataset with the normalised score (the return where the run had no reference)."""
import argparse
import csv
import glob
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METHODS = [("synil", "SynIL (IQL + SSRR reward)", "tab:green"),
           ("synil_none", "SynIL, reward normalisation none", "tab:olive"),
           ("synil_standardize", "SynIL, reward normalisation standardize", "tab:purple"),
           ("iql_sparse", "IQL (sparse reward)", "tab:blue"),
           ("bc", "BC", "tab:red"),
           ("bc_better", "BC, better operators only", "tab:pink"),
           ("bc_worse", "BC, worse operators only", "tab:brown"),
           ("synil_shift", "SynIL, reward offset shift_nonnegative", "tab:cyan"),
           ("synil_shuffled", "SynIL, shuffled reward (null control)", "tab:gray"),
           ("iql_time", "IQL, time penalty only (r = -1)", "tab:orange"),
           ("iql_survival", "IQL, survival only (r = +1)", "black"),
           ("iql_true", "IQL (true reward)", "tab:blue"),
           ("synil_offset_none", "SynIL, reward offset none", "tab:olive")]


def read_curve(path):
    """(steps, values, what): success % on the arm, normalised score (or return) on a robot."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"error: {path}: no learning-curve points")
    steps = [int(r["step"]) for r in rows]
    if "success_rate" in rows[0]:
        return steps, [100.0 * float(r["success_rate"]) for r in rows], "success"
    if "normalized_score" not in rows[0]:
        sys.exit(f"error: {path}: neither success_rate nor normalized_score in the header")
    if all(r["normalized_score"] != "" for r in rows):
        return steps, [float(r["normalized_score"]) for r in rows], "normalized"
    return steps, [float(r["mean_return"]) for r in rows], "return"


def method_curves(directory, method):
    paths = sorted(glob.glob(os.path.join(directory, f"{method}_seed*.csv")))
    return [read_curve(p) for p in paths if re.search(rf"/{method}_seed\d+\.csv$", p)]


def plot_panel(ax, directory):
    """Every method's curves of one directory; the number of methods plotted and the y label."""
    plotted, what = 0, "success"
    for method, label, color in METHODS:
        curves = method_curves(directory, method)
        if not curves:
            continue
        what = curves[0][2]
        for steps, values, _ in curves:
            ax.plot(steps, values, color=color, alpha=0.25, linewidth=1)
        steps = curves[0][0]
        n = min(len(c[1]) for c in curves)
        mean = [sum(c[1][i] for c in curves) / len(curves) for i in range(n)]
        ax.plot(steps[:n], mean, color=color, linewidth=2, marker="o", markersize=3,
                label=f"{label} ({len(curves)} seeds)")
        plotted += 1
    ax.set_xlabel("training steps")
    ax.grid(alpha=0.3)
    return plotted, {"success": "success rate % (learning-curve rollouts)",
                     "normalized": "normalised score (learning-curve episodes)",
                     "return": "return (learning-curve episodes)"}[what]


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("run_dir", help="a synil_pipeline run directory (holds curves/)")
    args = parser.parse_args()
    curves_dir = os.path.join(args.run_dir, "curves")
    datasets = sorted(d for d in os.listdir(curves_dir)
                      if os.path.isdir(os.path.join(curves_dir, d))) \
        if os.path.isdir(curves_dir) else []
    if datasets:  # a D4RL run: one panel per dataset
        fig, axes = plt.subplots(1, len(datasets), figsize=(5.5 * len(datasets), 4.2),
                                 squeeze=False)
        plotted = 0
        for ax, name in zip(axes[0], datasets):
            n, ylabel = plot_panel(ax, os.path.join(curves_dir, name))
            plotted += n
            ax.set_title(name)
            ax.set_ylabel(ylabel)
            ax.legend(fontsize=7, loc="best")
    else:
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        plotted, ylabel = plot_panel(ax, curves_dir)
        ax.set_ylabel(ylabel)
        ax.set_ylim(-3, 103)
        ax.legend(fontsize=8, loc="lower right")
    if plotted == 0:
        sys.exit(f"error: {curves_dir}: no <method>_seed<N>.csv files")
    fig.tight_layout()
    out = os.path.join(args.run_dir, "learning_curves.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
