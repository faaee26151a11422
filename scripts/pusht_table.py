#!/usr/bin/python3
"""table.md and learning_curves.png of a pusht pipeline run (config/pusht.yaml, docs/pusht.md).

Reads RUN_DIR/eval/<method>_seed<k>.json (synil_evaluate --task pusht) and
RUN_DIR/curves/<method>_seed<k>.csv (synil_train_policy --curve --task pusht). The score is
Diffusion Policy's: the mean over episodes of each episode's largest reward
clip(coverage / 0.95, 0, 1); success is coverage > 0.95 at some step. Each row's difference from
BC gets Welch's 95 % interval over the seeds and its two-sided p, Holm-adjusted over every
comparison of the table (scripts/method_gaps.py's welch_test and holm).

usage: scripts/pusht_table.py RUN_DIR [--out table.md] [--png learning_curves.png]
"""
import argparse
import csv
import glob
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from method_gaps import holm, welch_test  # noqa: E402

METHODS = [("synil", "SynIL (IQL + SSRR reward)", "tab:green"),
           ("iql_true", "IQL (true coverage reward)", "tab:blue"),
           ("iql_sparse", "IQL (sparse success reward)", "tab:orange"),
           ("bc", "BC", "tab:red")]
# Context, not a target: Chi et al., "Diffusion Policy: Visuomotor Policy Learning via Action
# Diffusion" (arXiv:2303.04137v5, the journal version), Table 1 "Behavior Cloning Benchmark (State
# Policy)", column Push-T: target-area coverage as (max over checkpoints) / (mean of the last 10
# checkpoints), 3 training seeds x 50 initial conditions.
DP_STATE_PUSHT = [("LSTM-GMM", "0.67", "0.61"), ("IBC", "0.90", "0.84"), ("BET", "0.79", "0.70"),
                  ("DiffusionPolicy-C", "0.95", "0.91"), ("DiffusionPolicy-T", "0.95", "0.79")]
SEED_FILE = re.compile(r"^(?P<method>.+)_seed(?P<seed>\d+)\.(json|csv)$")
METRICS = [("max_reward", "score (mean max reward)", 1.0, "%.3f"),
           ("success_rate", "success %", 100.0, "%.1f")]


def per_seed(run_dir):
    """{method: {seed: evaluation json}}; exits naming a file without the pusht fields."""
    out = {}
    for path in sorted(glob.glob(os.path.join(run_dir, "eval", "*_seed*.json"))):
        m = SEED_FILE.match(os.path.basename(path))
        if not m:
            continue
        with open(path) as f:
            e = json.load(f)
        if e.get("task") != "pusht" or len(e.get("seeds", [])) != 1:
            sys.exit("error: %s: not one seed group of synil_evaluate --task pusht" % path)
        out.setdefault(m.group("method"), {})[int(m.group("seed"))] = e["seeds"][0]
    if not out:
        sys.exit("error: %s: no eval/*_seed*.json" % run_dir)
    return out


def episodes(results):
    """The episode count every evaluation shares; exits if two differ."""
    counts = {len(g["episodes"]) for seeds in results.values() for g in seeds.values()}
    if len(counts) != 1:
        sys.exit("error: the evaluations have different episode counts: %s" % sorted(counts))
    return counts.pop()


def mean_std(values):
    m = sum(values) / len(values)
    return m, (sum((v - m) ** 2 for v in values) / len(values)) ** 0.5


def table(run_dir):
    results = per_seed(run_dir)
    lines = ["# Push-T: policies trained on the 151 human demonstrations", "",
             "Run `%s`. Each seed's policy is evaluated on the same %s episodes from PushTEnv's "
             "seeded resets 100000 + k (none of them a demonstration's start), each ending at "
             "coverage > 0.95 or 300 steps, toward the goal the demonstrations end at "
             "(356, 356, π/4). ± is the population standard deviation over the seeds (ddof 0)."
             % (os.path.basename(os.path.normpath(run_dir)), episodes(results)), "",
             "| method | seeds | %s | mean max coverage | mean length |" % " | ".join(
                 label for _, label, _, _ in METRICS),
             "|---|---|%s---|---|" % ("---|" * len(METRICS))]
    for method, label, _ in METHODS:
        if method not in results:
            continue
        seeds = results[method]
        cells = []
        for key, _, scale, fmt in METRICS:
            m, s = mean_std([scale * g[key] for g in seeds.values()])
            cells.append((fmt + " ± " + fmt) % (m, s))
        coverage = mean_std([g["max_coverage"] for g in seeds.values()])[0]
        length = mean_std([g["mean_length"] for g in seeds.values()])[0]
        lines.append("| %s | %d | %s | %.3f | %.1f |" % (label, len(seeds), " | ".join(cells),
                                                         coverage, length))
    if "bc" in results:
        family = []
        for method, label, _ in METHODS:
            if method == "bc" or method not in results:
                continue
            for key, _, scale, _ in METRICS:
                a = [scale * g[key] for g in results[method].values()]
                b = [scale * g[key] for g in results["bc"].values()]
                family.append((method, key, welch_test(a, b)))
        adjusted = holm([p for _, _, (_, _, p) in family])
        lines += ["", "Difference from BC, Welch 95 %% interval over the seeds (Holm-adjusted p over "
                  "the %d comparisons of this table):" % len(family), "",
                  "| method | %s |" % " | ".join("%s − BC [95 %%] (Holm p)" % label
                                                 for _, label, _, _ in METRICS),
                  "|---|%s" % ("---|" * len(METRICS))]
        for method, label, _ in METHODS:
            cells = []
            for (m, key, (d, h, _)), p in zip(family, adjusted):
                if m != method:
                    continue
                fmt = dict((k, f) for k, _, _, f in METRICS)[key]
                cells.append(("%+" + fmt[1:] + " [%+" + fmt[1:] + ", %+" + fmt[1:] + "] (%.3f)")
                             % (d, d - h, d + h, p))
            if cells:
                lines.append("| %s | %s |" % (label, " | ".join(cells)))
    lines += curation_section(run_dir)
    lines += ["", "Context only, not comparable: the Diffusion Policy paper's state-based Push-T numbers "
              "(Chi et al., arXiv:2303.04137v5, Table 1, Push-T column; coverage score, (max over "
              "checkpoints) / (mean of the last 10), 3 seeds x 50 initial conditions). Their "
              "observation is 9 keypoints of the block plus the agent (not this 5-value state), "
              "their goal the environment's, most of their policies condition on past "
              "observations (Diffusion Policy also predicts action sequences), and they train for "
              "4500 epochs.", "",
              "| Diffusion Policy paper, state-based | max | last 10 |", "|---|---|---|"]
    lines += ["| %s | %s | %s |" % row for row in DP_STATE_PUSHT]
    return "\n".join(lines) + "\n"


def curation_section(run_dir):
    """The curation rows' gap tables (curation/gaps_kept<percent>.md, scripts/method_gaps.py),
    when the run has pipeline.curation; no lines otherwise."""
    paths = sorted(glob.glob(os.path.join(run_dir, "curation", "gaps_kept*.md")))
    if not paths:
        return []
    lines = ["", "## Curation: BC on the kept demonstrations", "",
             "Each row trains BC (the BC row's budget, seeds and evaluation) on the demos "
             "synil_curate keeps by its ranking; the oracle ranks by the largest coverage reward "
             "toward the environment's goal (docs/pusht.md). score: the mean max reward in %. "
             "Gaps: the row's mean minus the other's, Welch 95 % interval over the seeds, "
             "Holm-adjusted p over each table (scripts/method_gaps.py). The kept-label curves: "
             "curation/validate.md."]
    for path in paths:
        percent = re.search(r"gaps_kept(\d+)\.md$", path).group(1)
        with open(path) as f:
            lines += ["", "### Kept %s %%" % percent, "", f.read().rstrip("\n")]
    return lines


def read_curve(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows or "score" not in rows[0]:
        sys.exit("error: %s: not a Push-T learning curve (no 'score' column)" % path)
    return [int(r["step"]) for r in rows], [float(r["score"]) for r in rows]


def plot(run_dir, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for method, label, color in METHODS:
        paths = [p for p in sorted(glob.glob(os.path.join(run_dir, "curves", method + "_seed*.csv")))
                 if SEED_FILE.match(os.path.basename(p))]
        curves = [read_curve(p) for p in paths]
        if not curves:
            continue
        for steps, values in curves:
            ax.plot(steps, values, color=color, alpha=0.25, linewidth=1)
        n = min(len(v) for _, v in curves)
        mean = [sum(v[i] for _, v in curves) / len(curves) for i in range(n)]
        ax.plot(curves[0][0][:n], mean, color=color, linewidth=2, marker="o", markersize=3,
                label="%s (%d seeds)" % (label, len(curves)))
    ax.set_xlabel("training steps")
    ax.set_ylabel("score: mean max reward (learning-curve episodes)")
    ax.set_title("Push-T, 151 human demonstrations")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir")
    p.add_argument("--out", help="default RUN_DIR/table.md")
    p.add_argument("--png", help="default RUN_DIR/learning_curves.png")
    args = p.parse_args()
    text = table(args.run_dir)
    with open(args.out or os.path.join(args.run_dir, "table.md"), "w") as f:
        f.write(text)
    plot(args.run_dir, args.png or os.path.join(args.run_dir, "learning_curves.png"))
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
