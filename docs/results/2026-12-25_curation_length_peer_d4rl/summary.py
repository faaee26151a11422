#!/usr/bin/python3
"""What the new rows kept, from their synil_curate lists in kept/: per dataset the Spearman of
SPARC with the episode length (the duration_longer_first list's value is the length), and per
fraction the mean length of the episodes each ranking kept. Writes kept_lengths.md."""
import csv
import os
import sys

from scipy.stats import spearmanr

here = os.path.dirname(os.path.abspath(__file__))
kept = os.path.join(here, "kept")


def rows(dataset, pct, ranking):
    path = os.path.join(kept, f"{dataset}_bc_kept{pct}_{ranking}.csv")
    return list(csv.DictReader(open(path))) if os.path.exists(path) else None


lines = ["| dataset | episodes | mean length, all | kept | mean length kept by duration (longer first) "
         "| mean length kept by SPARC | Spearman(SPARC, length) |", "|---|---|---|---|---|---|---|"]
for dataset in ("half_cheetah-medium-replay", "hopper-medium-replay", "walker2d-medium-replay"):
    for pct in (33, 67):
        longer, sparc = rows(dataset, pct, "duration_longer_first"), rows(dataset, pct, "sparc")
        if longer is None or sparc is None:
            continue
        length = {r["episode"]: float(r["value"]) for r in longer}
        values = [float(r["value"]) for r in sparc]
        lengths = [length[r["episode"]] for r in sparc]
        rho = float("nan") if len(set(lengths)) == 1 else spearmanr(values, lengths)[0]

        def mean_kept(list_rows):
            k = [length[r["episode"]] for r in list_rows if r["status"] == "kept"]
            return sum(k) / len(k)

        rho_text = "undefined (every length equal)" if rho != rho else f"{rho:+.3f}"
        lines.append(f"| {dataset} | {len(length)} | {sum(length.values()) / len(length):.0f} | "
                     f"{ {33: '1/3', 67: '2/3'}[pct]} | {mean_kept(longer):.0f} | {mean_kept(sparc):.0f} | {rho_text} |")
out = os.path.join(here, "kept_lengths.md")
with open(out, "w") as f:
    f.write("\n".join(lines) + "\n")
sys.stdout.write(open(out).read())
