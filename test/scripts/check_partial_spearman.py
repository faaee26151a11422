#!/usr/bin/python3
"""Recomputes synil_validate's length-controlled statistics with SciPy and NumPy on the same
numbers: the partial Spearman of x and y given z (scipy.stats.rankdata's average ranks, each of x
and y residualised on [1, rank z] by numpy.linalg.lstsq, then scipy.stats.pearsonr of the
residuals; and, independently, the closed form (r_xy - r_xz r_yz) / sqrt((1 - r_xz^2)(1 - r_yz^2))
of scipy.stats.spearmanr's matrix), and the Spearman within duration terciles (z sorted stably,
position p of n in tercile floor(3 p / n)).

usage: check_partial_spearman.py DATA.json
DATA.json: {"cases": [{"x": [...], "y": [...], "z": [...]}, ...]}
prints one JSON line: {"partial": [...], "closed_form": [...], "terciles": [[a, b, c], ...]}
"""
import json
import sys

import numpy as np
from scipy import stats


def residuals(v, z):
    design = np.column_stack([np.ones_like(z), z])
    coef, *_ = np.linalg.lstsq(design, v, rcond=None)
    return v - design @ coef


def main():
    with open(sys.argv[1]) as f:
        cases = json.load(f)["cases"]
    out = {"partial": [], "closed_form": [], "terciles": []}
    for c in cases:
        x, y, z = (np.asarray(c[k], dtype=float) for k in ("x", "y", "z"))
        rx, ry, rz = stats.rankdata(x), stats.rankdata(y), stats.rankdata(z)
        out["partial"].append(float(stats.pearsonr(residuals(rx, rz), residuals(ry, rz))[0]))
        m = stats.spearmanr(np.column_stack([x, y, z]))[0]
        rxy, rxz, ryz = m[0, 1], m[0, 2], m[1, 2]
        out["closed_form"].append(float((rxy - rxz * ryz) / np.sqrt((1 - rxz**2) * (1 - ryz**2))))
        order = np.argsort(z, kind="stable")
        n = len(z)
        bins = np.empty(n, dtype=int)
        bins[order] = (3 * np.arange(n)) // n
        out["terciles"].append([float(stats.spearmanr(x[bins == b], y[bins == b])[0])
                                for b in range(3)])
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
