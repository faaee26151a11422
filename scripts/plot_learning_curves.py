#!/usr/bin/env python3
"""learning_curves.png of a synil_pipeline run: success rate vs training steps per method, the
mean over seeds with the per-seed curves faint (like the paper's Robomimic learning curves).
Reads RUN_DIR/curves/<method>_seed<N>.csv (step,success_rate,mean_length,episodes, the IQL
weight diagnostics, eval_seconds; only step and success_rate are plotted)."""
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
           ("iql_survival", "IQL, survival only (r = +1)", "black")]


def read_curve(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"error: {path}: no learning-curve points")
    return [int(r["step"]) for r in rows], [100.0 * float(r["success_rate"]) for r in rows]


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("run_dir", help="a synil_pipeline run directory (holds curves/)")
    args = parser.parse_args()
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    plotted = 0
    for method, label, color in METHODS:
        paths = sorted(glob.glob(os.path.join(args.run_dir, "curves", f"{method}_seed*.csv")))
        paths = [p for p in paths if re.search(rf"{method}_seed\d+\.csv$", p)]
        curves = [read_curve(p) for p in paths]
        if not curves:
            continue
        for steps, success in curves:
            ax.plot(steps, success, color=color, alpha=0.25, linewidth=1)
        steps = curves[0][0]
        n = min(len(c[1]) for c in curves)
        mean = [sum(c[1][i] for c in curves) / len(curves) for i in range(n)]
        ax.plot(steps[:n], mean, color=color, linewidth=2, marker="o", markersize=3,
                label=f"{label} ({len(curves)} seeds)")
        plotted += 1
    if plotted == 0:
        sys.exit(f"error: {args.run_dir}/curves: no <method>_seed<N>.csv files")
    ax.set_xlabel("training steps")
    ax.set_ylabel("success rate % (learning-curve rollouts)")
    ax.set_ylim(-3, 103)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    out = os.path.join(args.run_dir, "learning_curves.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
