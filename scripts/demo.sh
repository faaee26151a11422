#!/usr/bin/env bash
# make demo: scores the built-in example dataset (six operators of three skill levels) and prints
# the per-episode table and a per-tier summary. The full BC / SynIL / IQL pipeline on the
# simulated arm replaces this when it lands.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out="$root/results/demo"
mkdir -p "$out"
bin="$root/build/ws/devel/lib/synil"
/usr/bin/python3 "$root/scripts/make_example_dataset.py" --output "$out/example.csv"
"$bin/synil_score" --input "$out/example.csv" --horizon 20 --stride 20 --eta 0.05 \
  --output "$out/scores.csv" --stats-out "$out/stats.yaml"
echo
echo "per tier (the tier is read from the episode name, for evaluation only):"
/usr/bin/python3 "$root/scripts/tier_summary.py" "$out/scores.csv"
echo
echo "artefacts: $out/{example.csv,scores.csv,scores.csv.meta.yaml,stats.yaml}"
