#!/bin/bash
# Rebuilds this folder: the arm's Square task with the curation rows (config/quick_curation.yaml
# at --task square: 300 demos of the six operators, BC on everything and on the demos
# synil_curate keeps by each ranking at 1/3 and 2/3, 3 seeds, BC's budget) into
# results/quick_square_curation, then copies table.md, the kept-tier curves
# (kept_label_curves.png), the intervals plot, validate.md and the gap tables here.
#   FRACTIONS="0.333" SEEDS="0 1" docs/results/2026-12-25_curation_square/run.sh
# runs only the keep-1/3 rows and seeds 0 and 1 (a stage's key names its own ranking, fraction
# and seed, not the lists, so a later fuller run reuses what is done).
set -euo pipefail
root=$(cd "$(dirname "$0")/../../.." && pwd)
out=$(cd "$(dirname "$0")" && pwd)
profile=$root/config/quick_curation.yaml
if [[ -n "${FRACTIONS:-}${SEEDS:-}" ]]; then
  mkdir -p "$root/results"
  profile=$root/results/quick_square_curation_subset.yaml
  fractions=${FRACTIONS:-0.333 0.667} seeds=${SEEDS:-0 1 2}
  sed -e "s/fractions: \[.*\]/fractions: [${fractions// /, }]/" \
    -e "s/^  seeds: \[.*\]/  seeds: [${seeds// /, }]/" "$root/config/quick_curation.yaml" \
    > "$profile"
fi
set +u; source "$root/build/ws/devel/setup.bash"; set -u
"$root/build/ws/devel/lib/synil/synil_pipeline" --profile "$profile" --task square \
  --run-id quick_square_curation --methods bc --jobs "${JOBS:-1}"
run=$root/results/quick_square_curation
cp "$run/table.md" "$out/table.md"
cp "$run/curation/"gaps_kept*.md "$run/curation/validate.md" "$out/"
cp "$run/curation/kept_label_curves.png" "$run/curation/intervals.png" "$out/"
# The reports name paths relative to the repository.
sed -i "s|$root/||g" "$out/table.md" "$out/"gaps_kept*.md "$out/validate.md"
