#!/usr/bin/env python3
"""Independent check of synil_reward_correlation: reads the D4RL file with h5py, splits it into
episodes at terminals | timeouts (as D4RL's sequence_dataset), sums its rewards over every window
of H steps with stride S, and compares them with windows.csv's true_sum column; computes NumPy's
Pearson and SciPy's Spearman (ties get their average rank) of windows.csv's two columns. Scores
every window again in NumPy (observations and actions z-scored with the file's own population
statistics, a dimension with std < 1e-8 only centred; zeta from numpy.linalg.eigvalsh of the
window covariance; sigma per variable and per step) and compares with windows.csv's xi and
ln_mean_std_per_step columns, and correlates the xi column with the true sums. JSON: windows,
windows_expected, max_true_sum_diff, pearson, spearman, max_xi_diff, max_ln_sigma_step_diff,
xi_pearson."""
import csv
import json
import sys

import h5py
import numpy as np
from scipy import stats


def window_parts(x, eta):
    """xi and ln sigma-per-step of one normalised H x N window (docs/method.md section 4)."""
    centred = x - x.mean(axis=0)
    if (centred ** 2).mean() <= 1e-12:  # no movement: an invalid window, no score
        return np.nan, np.nan
    eig = np.sort(np.clip(np.linalg.eigvalsh(centred.T @ centred / len(x)), 0, None))[::-1]
    zeta = np.mean(np.minimum(np.cumsum(eig) / eig.sum(), 1.0))
    sigma = np.mean(np.sqrt((centred ** 2).mean(axis=0)))
    sigma_step = np.mean(x.std(axis=1))
    return np.log(zeta) + eta * np.log(sigma), np.log(sigma_step)


def main(path, windows_csv, horizon, stride, eta=0.05):
    with h5py.File(path, "r") as f:
        observations = np.asarray(f["observations"], dtype=np.float64)
        actions = np.asarray(f["actions"], dtype=np.float64)
        rewards = np.asarray(f["rewards"], dtype=np.float64)
        ends = np.asarray(f["terminals"]).astype(bool) | np.asarray(f["timeouts"]).astype(bool)
    rows_sa = np.hstack([observations, actions])
    std = rows_sa.std(axis=0)
    z = (rows_sa - rows_sa.mean(axis=0)) / np.where(std < 1e-8, 1.0, std)
    expected, parts = [], []
    start = 0
    for i in range(len(rewards)):
        if ends[i] or i + 1 == len(rewards):
            episode = rewards[start:i + 1]
            for w in range(0, len(episode) - horizon + 1, stride):
                expected.append(episode[w:w + horizon].sum())
                parts.append(window_parts(z[start + w:start + w + horizon], eta))
            start = i + 1
    with open(windows_csv) as f:
        rows = list(csv.DictReader(f))
    predicted = np.array([float(r["predicted_sum"]) for r in rows])
    truth = np.array([float(r["true_sum"]) for r in rows])
    diff = (float(np.max(np.abs(truth - np.array(expected))))
            if len(truth) == len(expected) else float("inf"))
    def column(name):  # an invalid window's empty cell is NaN
        return np.array([float(r[name]) if r[name] else np.nan for r in rows])

    xi, ln_step = column("xi"), column("ln_mean_std_per_step")
    same = len(parts) == len(rows)
    reference = np.array(parts) if same else np.zeros((0, 2))

    def max_diff(ours, theirs):  # NaN in the same windows on both sides, else inf
        if not same or not np.array_equal(np.isnan(ours), np.isnan(theirs)):
            return float("inf")
        finite = ~np.isnan(ours)
        return float(np.max(np.abs(ours[finite] - theirs[finite]))) if finite.any() else 0.0

    valid = ~np.isnan(xi)

    print(json.dumps({
        "windows": len(rows),
        "windows_expected": len(expected),
        "max_true_sum_diff": diff,
        "pearson": float(np.corrcoef(predicted, truth)[0, 1]),
        "spearman": float(stats.spearmanr(predicted, truth).statistic),
        "max_xi_diff": max_diff(xi, reference[:, 0]),
        "max_ln_sigma_step_diff": max_diff(ln_step, reference[:, 1]),
        "xi_pearson": float(np.corrcoef(xi[valid], truth[valid])[0, 1]),
    }))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))
