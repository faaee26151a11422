#!/usr/bin/env python3
"""Spearman agreement of peer scores (synil_peer_scores CSVs) with labels, beside mean xi and
duration, as synil_validate computes it: rho of the ranking (higher = better; duration and the
other lower-is-better rankings negated) against the label, a 95 % percentile bootstrap interval
over episodes, the share of resamples in which the ranking beats duration, and the ranking's own
Spearman with shortness (-duration), to see how much of it is length.

usage: peer_scores_agreement.py VALIDATE_JSON NAME=SCORES.csv [NAME=SCORES.csv ...]
       [--resamples N] [--seed N]

VALIDATE_JSON is synil_validate's validate.json on the same dataset: its per-episode labels,
mean_xi and duration are taken from there (docs/validate.md).
"""
import argparse
import csv
import json
import sys

import numpy as np
from scipy.stats import rankdata


def spearman(x, y):
    rx, ry = rankdata(x), rankdata(y)
    if np.std(rx) == 0 or np.std(ry) == 0:
        return float("nan")
    return float(np.corrcoef(rx, ry)[0, 1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("validate_json")
    parser.add_argument("scores", nargs="+", help="NAME=SCORES.csv")
    parser.add_argument("--resamples", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    with open(args.validate_json) as f:
        report = json.load(f)
    episodes = [row["name"] for row in report["per_episode"]]
    labels = np.array([row["label"] for row in report["per_episode"]], dtype=float)
    rankings = {
        "mean_xi": np.array([row["mean_xi"] for row in report["per_episode"]], dtype=float),
        "duration": -np.array([row["duration"] for row in report["per_episode"]], dtype=float),
    }
    for item in args.scores:
        name, _, path = item.partition("=")
        with open(path) as f:
            rows = list(csv.DictReader(f))
        if not rows or set(rows[0].keys()) != {"episode", "score"}:
            sys.exit(f"{path}: expected the header 'episode,score'")
        by_name = {r["episode"]: float(r["score"]) for r in rows}
        missing = [e for e in episodes if e not in by_name]
        if missing:
            sys.exit(f"{path}: no score for {len(missing)} episodes, e.g. {missing[0]}")
        rankings[name] = np.array([by_name[e] for e in episodes])

    rng = np.random.default_rng(args.seed)
    n = len(episodes)
    draws = [rng.integers(0, n, n) for _ in range(args.resamples)]
    print(f"{n} episodes, label: {report.get('labels', 'from validate.json')}, "
          f"{args.resamples} resamples, seed {args.seed}")
    print("| ranking | Spearman rho | 95 % interval | share of resamples beating duration "
          "| rho with shortness (-duration) |")
    print("|---|---|---|---|---|")
    for name, values in rankings.items():
        rho = spearman(values, labels)
        boot, beats = [], []
        for idx in draws:
            r = spearman(values[idx], labels[idx])
            d = spearman(rankings["duration"][idx], labels[idx])
            if np.isfinite(r) and np.isfinite(d):
                boot.append(r)
                beats.append(r > d)
        lo, hi = np.percentile(boot, [2.5, 97.5])
        share = "—" if name == "duration" else f"{np.mean(beats):.2f}"
        short = spearman(values, rankings["duration"])
        print(f"| {name} | {rho:+.2f} | [{lo:+.2f}, {hi:+.2f}] | {share} | {short:+.2f} |")


if __name__ == "__main__":
    main()
