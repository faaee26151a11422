#!/usr/bin/python3
"""An independent percentile bootstrap on given resample indices (test_rank_agreement): for each
draw, SciPy's Spearman and Kendall tau-b of every ranking against the labels (draws where a side
is constant are left out, as synil leaves them out), then NumPy's percentile (linear
interpolation) at the two tails. Reads a JSON {rankings, labels, draws, level}; prints JSON
{spearman: [[low, high], ...], kendall: [...], used: [...]}."""
import json
import sys

import numpy as np
from scipy import stats


def main():
    with open(sys.argv[1]) as f:
        data = json.load(f)
    labels = np.asarray(data["labels"], dtype=float)
    tail = (1.0 - data["level"]) / 2.0
    out = {"spearman": [], "kendall": [], "used": []}
    for ranking in data["rankings"]:
        x = np.asarray(ranking, dtype=float)
        rho, tau = [], []
        for draw in data["draws"]:
            xs, ys = x[draw], labels[draw]
            if np.ptp(xs) == 0 or np.ptp(ys) == 0:
                continue
            rho.append(stats.spearmanr(xs, ys).correlation)
            tau.append(stats.kendalltau(xs, ys).correlation)
        out["spearman"].append(list(np.percentile(rho, [100 * tail, 100 * (1 - tail)])))
        out["kendall"].append(list(np.percentile(tau, [100 * tail, 100 * (1 - tail)])))
        out["used"].append(len(rho))
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
