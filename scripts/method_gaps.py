#!/usr/bin/python3
"""How far one method's score is from each other method's, per dataset, with a 95 % interval:
the difference of the per-seed means and Welch's t interval (unequal variances,
Welch-Satterthwaite degrees of freedom, scipy.stats.t) over the seeds. Reads a pipeline's
results directory: eval/<method>_seed<k>.json (the arm: success_mean, in %) or
eval/<dataset>/<method>_seed<k>.json (D4RL: normalized_mean). With 3 seeds an interval is wide;
it says whether the seeds alone could explain the gap.

Several results directories are read as one when they are runs on the same data (for example
control rows run later into their own directory with --run-id and --datasets); a method given
by two of them on the same dataset is an error.

usage: scripts/method_gaps.py RESULTS_DIR [RESULTS_DIR ...] [--method synil]
                              [--against bc,synil_shuffled,...]
"""
import argparse
import collections
import glob
import json
import math
import os
import re
import sys

from scipy import stats

SEED_FILE = re.compile(r"^(?P<method>.+)_seed(?P<seed>\d+)\.json$")


def per_seed_scores(results):
    """{dataset: {method: [score per seed]}}; dataset '' for the arm's flat layout."""
    out = collections.defaultdict(lambda: collections.defaultdict(list))
    for path in sorted(glob.glob(os.path.join(results, "eval", "**", "*_seed*.json"),
                              recursive=True)):
        m = SEED_FILE.match(os.path.basename(path))
        if not m:
            continue
        with open(path) as f:
            e = json.load(f)
        if "normalized_mean" in e:
            score = e["normalized_mean"]
        elif "success_mean" in e:
            score = 100.0 * e["success_mean"]
        else:
            sys.exit("%s: neither normalized_mean nor success_mean" % path)
        dataset = os.path.relpath(os.path.dirname(path), os.path.join(results, "eval"))
        out["" if dataset == "." else dataset][m.group("method")].append(score)
    return out


def merged_scores(dirs):
    """per_seed_scores of every directory in `dirs`, as one; exits naming the directory that has
    no eval file, or both directories when two give the same method on the same dataset."""
    out = collections.defaultdict(dict)
    source = {}
    for results in dirs:
        scores = per_seed_scores(results)
        if not scores:
            sys.exit("%s: no eval/*_seed*.json" % results)
        for dataset, methods in scores.items():
            for method, seeds in methods.items():
                if (dataset, method) in source:
                    sys.exit("%s and %s: both have %s on %s; give each row once" % (
                        source[(dataset, method)], results, method, dataset or "the arm"))
                source[(dataset, method)] = results
                out[dataset][method] = seeds
    return out


def welch(a, b, level=0.95):
    """(mean(a) - mean(b), half-width of the Welch t interval); half-width inf with < 2 each."""
    na, nb = len(a), len(b)
    ma, mb = sum(a) / na, sum(b) / nb
    if na < 2 or nb < 2:
        return ma - mb, math.inf
    va = sum((x - ma) ** 2 for x in a) / (na - 1)
    vb = sum((x - mb) ** 2 for x in b) / (nb - 1)
    se2 = va / na + vb / nb
    if se2 == 0.0:
        return ma - mb, 0.0
    df = se2 ** 2 / ((va / na) ** 2 / (na - 1) + (vb / nb) ** 2 / (nb - 1))
    return ma - mb, stats.t.ppf(0.5 + level / 2, df) * math.sqrt(se2)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("results", nargs="+", help="results directories (runs on the same data)")
    p.add_argument("--method", default="synil")
    p.add_argument("--against", default="bc,synil_shuffled,iql_time,iql_survival")
    args = p.parse_args()
    scores = merged_scores(args.results)
    others = args.against.split(",")
    print("| dataset | %s | %s |" % (args.method, " | ".join(
        "− %s [95 %%]" % o for o in others)))
    print("|---|---|%s" % ("---|" * len(others)))
    for dataset in sorted(scores):
        methods = scores[dataset]
        if args.method not in methods:
            continue
        mine = methods[args.method]
        cells = []
        for o in others:
            if o not in methods:
                cells.append("n/a")
                continue
            d, h = welch(mine, methods[o])
            verdict = "**" if d - h > 0 else ("*" if d + h < 0 else "")
            cells.append("%s%+.1f [%+.1f, %+.1f]%s" % (verdict, d, d - h, d + h, verdict))
        m = sum(mine) / len(mine)
        print("| %s | %.1f (%d seeds) | %s |" % (dataset or "arm", m, len(mine),
                                                 " | ".join(cells)))
    print("\n**bold**: the interval lies above 0; *italic*: below 0.")


if __name__ == "__main__":
    main()
