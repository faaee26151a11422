#!/usr/bin/env python3
"""The per-seed D4RL evaluations of one or more run directories as one Markdown table.

Reads RUN/eval/<dataset>/<row>_seed<k>.json (synil_evaluate's JSON; its normalized_mean) from
each RUN and writes one line per dataset and row: the mean ± population std (ddof 0) over the
seeds and the per-seed values in seed order. A row found in two runs is an error: the table
would not say which it shows.

  scripts/eval_returns_table.py RUN [RUN ...] --out returns.md
"""
import argparse
import glob
import json
import os
import re
import statistics
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="run directories with eval/<dataset>/*.json")
    parser.add_argument("--out", required=True, help="the Markdown table to write")
    args = parser.parse_args()
    rows, source = {}, {}
    for run in args.runs:
        for path in sorted(glob.glob(os.path.join(run, "eval", "*", "*_seed*.json"))):
            m = re.match(r"(.+)_seed(\d+)\.json$", os.path.basename(path))
            key = (os.path.basename(os.path.dirname(path)), m.group(1))
            if source.setdefault(key, run) != run:
                sys.exit(f"error: {key[0]}, {key[1]}: in both {source[key]} and {run}")
            with open(path) as f:
                value = json.load(f)["normalized_mean"]
            rows.setdefault(key, []).append((int(m.group(2)), value))
    if not rows:
        sys.exit(f"error: no eval/<dataset>/<row>_seed<k>.json under {', '.join(args.runs)}")
    with open(args.out, "w") as f:
        f.write("| dataset | row | normalised return (mean ± population std over seeds) "
                "| per seed |\n|---|---|---|---|\n")
        for (data, name), seeds in sorted(rows.items()):
            values = [v for _, v in sorted(seeds)]
            f.write(f"| {data} | {name} | {statistics.mean(values):.1f} ± "
                    f"{statistics.pstdev(values):.1f} | {', '.join(f'{v:.1f}' for v in values)} |\n")


if __name__ == "__main__":
    main()
