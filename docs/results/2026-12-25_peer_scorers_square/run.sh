#!/usr/bin/env bash
# The peer scorers on the Square tiers: the cheap peers of docs/peer_scorers.md (SPARC at the
# arm's 20 Hz on all state columns; DemInf's BC ensemble: compatibility, bc_loss, action_std, 5
# folds x 5 members, 1000 steps per fold, seed 0), with the parameters of
# docs/results/2026-12-25_peer_scorers/run.sh, fixed there before its first run, then
# synil_validate with each score file as a ranking (label: the operator tier), beside mean xi
# and duration. DemInf's mutual_information (its two VAEs, ~10 min of CPU) is not run here.
#   usage: SQUARE_DEMOS=<the 300 Square demos, e.g. a clean clone's
#          results/quick_square_curation/demos> docs/results/2026-12-25_peer_scorers_square/run.sh [OUT_DIR]
# One core, seeded. A score file already present is kept (the run resumes).
set -euo pipefail
here=$(cd "$(dirname "$0")/../../.." && pwd)
folder=$(cd "$(dirname "$0")" && pwd)
out=${1:-$folder}
bin=${SYNIL_BIN:-$here/build/ws/devel/lib/synil}
demos=${SQUARE_DEMOS:?set SQUARE_DEMOS to the 300 Square demos (synil_pipeline --task square records them)}
mkdir -p "$out/scores"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
[[ -f $out/scores/square_sparc.csv ]] || "$bin/synil_peer_scores" --input "$demos" \
  --output "$out/scores/square_sparc.csv" --scorer sparc --rate 20 2>>"$out/scores/log.txt"
[[ -f $out/scores/square_compatibility.csv ]] || "$bin/synil_peer_scores" --input "$demos" \
  --output "$out/scores/square_{scorer}.csv" --scorer compatibility,bc_loss,action_std \
  --folds 5 --bc-steps 1000 --seed 0 2>>"$out/scores/log.txt"
files=()
for f in "$out/scores/"square_*.csv; do
  scorer=${f##*/square_}
  files+=(--ranking-file "${scorer%.csv}=$f")
done
"$bin/synil_validate" --input "$demos" --out-dir "$out/square-tier" --seed 1 --resamples 2000 \
  "${files[@]}" --label-from tier --quiet
echo "report: $out/square-tier/validate.md"
