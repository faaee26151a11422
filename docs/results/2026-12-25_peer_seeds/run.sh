#!/usr/bin/env bash
# Seed spread of the trained peer scorers on the arm tiers: compatibility, bc_loss (one BC
# ensemble) and DemInf's mutual_information at seeds 0, 1 and 2, with the parameters of
# docs/results/2026-12-25_peer_scorers/run.sh (only --seed changes). Then synil_validate with
# every seed's file as a ranking (Spearman with the tier, intervals) and
# scripts/peer_seed_spread.py (the seed-to-seed rank correlation) into table.md.
#   usage: docs/results/2026-12-25_peer_seeds/run.sh [OUT_DIR]   (default results/peer_seeds)
#   ARM_DEMOS: the 300 arm demos of `make demo` (default results/quick/demos; read only)
#   SEED0_SCORES: a folder holding seed 0's arm_{compatibility,bc_loss,mutual_information}.csv
#     (default docs/results/2026-12-25_peer_scorers/scores, the committed ones); copied, not rerun
# One core. A score file already present is kept (the run resumes).
set -euo pipefail
here=$(cd "$(dirname "$0")/../../.." && pwd)
out=${1:-$here/results/peer_seeds}
bin=${SYNIL_BIN:-$here/build/ws/devel/lib/synil}
arm=${ARM_DEMOS:-$here/results/quick/demos}
seed0=${SEED0_SCORES:-$here/docs/results/2026-12-25_peer_scorers/scores}
mkdir -p "$out/scores"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1

for s in compatibility bc_loss action_std mutual_information; do
  [[ -f $out/scores/arm_${s}_seed0.csv ]] || cp "$seed0/arm_$s.csv" "$out/scores/arm_${s}_seed0.csv"
done
score() {  # score NAME ARGS..: one synil_peer_scores run on the arm, skipped when its file exists
  local name=$1
  shift
  [[ -f $out/scores/${name/\{scorer\}/compatibility} ]] && return 0
  echo "[$(date -u +%H:%M:%S)] $name" >&2
  /usr/bin/time -f "$name: %e s wall, %U s user" -a -o "$out/scores/time.txt" \
    "$bin/synil_peer_scores" --input "$arm" --output "$out/scores/$name" "$@" \
    2>>"$out/scores/log.txt"
}
# The ensembles first (about 220 s of CPU per seed), then DemInf (about 620 s per seed).
for seed in 1 2; do
  score "arm_{scorer}_seed$seed.csv" --scorer compatibility,bc_loss,action_std --folds 5 \
    --bc-steps 1000 --seed $seed
done
for seed in 1 2; do
  score "arm_mutual_information_seed$seed.csv" --scorer mutual_information --seed $seed
done

files=()
for s in compatibility bc_loss mutual_information; do
  for seed in 0 1 2; do  # the seeds done so far (a run cut short reports those)
    f=$out/scores/arm_${s}_seed$seed.csv
    [[ -f $f ]] && files+=(--ranking-file "${s}_seed$seed=$f")
  done
done
"$bin/synil_validate" --input "$arm" --out-dir "$out/arm-tier" --seed 1 --resamples 2000 \
  --label-from tier "${files[@]}" --quiet
/usr/bin/python3 "$here/scripts/peer_seed_spread.py" "$out" compatibility bc_loss \
  mutual_information >"$out/table.md"
echo "table: $out/table.md"
