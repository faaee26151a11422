#!/usr/bin/env python3
"""Per-tier means of a synil_score output, for datasets whose episode names start with the tier
(better_/okay_/worse_ ...). Evaluation only: the tier is never an input to scoring."""
import argparse
import collections
import csv
import math


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("scores", help="CSV written by synil_score --output")
    args = parser.parse_args()
    tiers = collections.OrderedDict()
    with open(args.scores) as f:
        for row in csv.DictReader(f):
            tier = row["episode"].split("_")[0]
            entry = tiers.setdefault(tier, {"windows": 0, "invalid": 0, "values": []})
            entry["windows"] += 1
            if row["valid"] != "1":
                entry["invalid"] += 1
                continue
            entry["values"].append(tuple(float(row[k]) for k in ("synergy_level", "mean_std", "score")))
    print(f"{'tier':<10} {'windows':>8} {'invalid':>8} {'mean zeta':>10} {'mean sigma':>11} "
          f"{'mean score':>11} {'std score':>10}")
    for tier, e in tiers.items():
        v = e["values"]
        if not v:
            print(f"{tier:<10} {e['windows']:>8} {e['invalid']:>8} {'-':>10} {'-':>11} {'-':>11} {'-':>10}")
            continue
        mean = [sum(x[i] for x in v) / len(v) for i in range(3)]
        std = math.sqrt(sum((x[2] - mean[2]) ** 2 for x in v) / len(v))
        print(f"{tier:<10} {e['windows']:>8} {e['invalid']:>8} {mean[0]:>10.4f} {mean[1]:>11.4f} "
              f"{mean[2]:>11.4f} {std:>10.4f}")


if __name__ == "__main__":
    main()
