#!/usr/bin/python3
"""How far one method's score is from each other method's, per dataset, with a 95 % interval:
the difference of the per-seed means and Welch's t interval (unequal variances,
Welch-Satterthwaite degrees of freedom, scipy.stats.t) over the seeds. Reads a pipeline's
results directory: eval/<method>_seed<k>.json (the arm: success_mean, in %; Push-T: its score,
max_reward_mean, in %, since no Push-T policy here succeeds) or
eval/<dataset>/<method>_seed<k>.json (D4RL: normalized_mean). With 3 seeds an interval is wide;
it says whether the seeds alone could explain the gap.

Many intervals read at once: one table is one family of comparisons. Each cell also gets its
Welch t-test p-value (two-sided, the same degrees of freedom), and the family's p-values are
Holm-adjusted (Holm 1979: step-down Bonferroni, controls the family-wise error rate). A cell is
read as a gain (bold) or a loss (italic) only when its Holm-adjusted p is below 1 − level; a raw
interval that excludes 0 but does not survive the correction is marked with a dagger.

Several results directories are read as one when they are runs on the same data (for example
control rows run later into their own directory with --run-id and --datasets); a method given
by two of them on the same dataset is an error.

Several methods (--methods a,b,c: the curation rows of one keep fraction, say) make one row
each, against the same columns, in one family; a method's cell against itself is left empty.

usage: scripts/method_gaps.py RESULTS_DIR [RESULTS_DIR ...] [--method synil | --methods a,b]
                              [--against bc,synil_shuffled,...] [--out FILE.md]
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
        elif e.get("task") == "pusht":
            score = 100.0 * e["max_reward_mean"]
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


def welch_test(a, b, level=0.95):
    """(mean(a) - mean(b), half-width of the Welch t interval, two-sided p-value); half-width inf
    and p 1 with fewer than 2 seeds on a side; with no spread at all, p is 0 for a non-zero gap."""
    na, nb = len(a), len(b)
    ma, mb = sum(a) / na, sum(b) / nb
    d = ma - mb
    if na < 2 or nb < 2:
        return d, math.inf, 1.0
    va = sum((x - ma) ** 2 for x in a) / (na - 1)
    vb = sum((x - mb) ** 2 for x in b) / (nb - 1)
    se2 = va / na + vb / nb
    if se2 == 0.0:
        return d, 0.0, (0.0 if d != 0.0 else 1.0)
    df = se2 ** 2 / ((va / na) ** 2 / (na - 1) + (vb / nb) ** 2 / (nb - 1))
    se = math.sqrt(se2)
    return d, stats.t.ppf(0.5 + level / 2, df) * se, 2.0 * stats.t.sf(abs(d) / se, df)


def welch(a, b, level=0.95):
    """(mean(a) - mean(b), half-width of the Welch t interval); half-width inf with < 2 each."""
    d, h, _ = welch_test(a, b, level)
    return d, h


def holm(p_values):
    """Holm's step-down adjusted p-values, in the order given."""
    m = len(p_values)
    order = sorted(range(m), key=lambda i: p_values[i])
    adjusted = [1.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p_values[i]))
        adjusted[i] = running
    return adjusted


def gap_table(scores, methods, others, level=0.95):
    """The Markdown table (a list of lines) of each method in `methods` against each of
    `others` on every dataset, Holm-adjusted over all of its cells."""
    several = len(methods) > 1
    rows = []  # (label, mean, seeds, [cell or None or "self"])
    for dataset in sorted(scores):
        have = scores[dataset]
        for method in methods:
            if method not in have:
                continue
            mine = have[method]
            cells = ["self" if o == method else
                     welch_test(mine, have[o], level) if o in have else None for o in others]
            label = dataset or "arm"
            if several:
                label = method if not dataset else "%s, %s" % (dataset, method)
            rows.append((label, sum(mine) / len(mine), len(mine), cells))
    family = [c for _, _, _, cells in rows for c in cells if isinstance(c, tuple)]
    adjusted = iter(holm([p for _, _, p in family]))
    head = "method" if several else "dataset"
    lines = ["| %s | %s | %s |" % (head, "score" if several else methods[0], " | ".join(
        "− %s [95 %%] (Holm p)" % o for o in others)),
        "|---|---|%s" % ("---|" * len(others))]
    survived = raw = 0
    for label, mean, seeds, cells in rows:
        text = []
        for cell in cells:
            if cell is None:
                text.append("n/a")
                continue
            if cell == "self":
                text.append("—")
                continue
            d, h, _ = cell
            p_holm = next(adjusted)
            outside = d - h > 0 or d + h < 0
            raw += outside
            significant = p_holm < 1.0 - level
            survived += significant
            mark = ("**" if d > 0 else "*") if significant else ""
            dagger = " †" if outside and not significant else ""
            text.append("%s%+.1f [%+.1f, %+.1f]%s (%.3f)%s" % (mark, d, d - h, d + h, mark,
                                                               p_holm, dagger))
        lines.append("| %s | %.1f (%d seeds) | %s |" % (label, mean, seeds, " | ".join(text)))
    lines.append("")
    lines.append("%d comparisons in this table; %d raw 95 %% intervals exclude 0, %d survive "
                 "Holm's correction at %.2f. **bold**: a gain that survives; *italic*: a loss "
                 "that survives; †: the raw interval excludes 0 but the corrected test does "
                 "not." % (len(family), raw, survived, 1.0 - level))
    return lines


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("results", nargs="+", help="results directories (runs on the same data)")
    p.add_argument("--method", default="synil")
    p.add_argument("--methods", help="several methods, one row each (instead of --method)")
    p.add_argument("--against", default="bc,synil_shuffled,iql_time,iql_survival")
    p.add_argument("--out", help="write the table here (default: print it)")
    args = p.parse_args()
    methods = args.methods.split(",") if args.methods else [args.method]
    text = "\n".join(gap_table(merged_scores(args.results), methods,
                               args.against.split(","))) + "\n"
    if args.out:
        with open(args.out + ".partial", "w") as f:
            f.write(text)
        os.replace(args.out + ".partial", args.out)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
