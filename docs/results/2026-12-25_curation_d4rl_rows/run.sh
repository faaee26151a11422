#!/bin/bash
# Rebuilds this folder: the D4RL curation rows (config/d4rl_sac_quick_curation.yaml: BC on the
# episodes synil_curate keeps of each SAC medium-replay and medium-expert dataset by each ranking,
# at keep 1/3 and 2/3, with d4rl_sac_quick's BC budget, seeds and evaluation), beside BC on every
# episode, into results/d4rl_sac_quick_curation; then copies table.md, the gap tables and each
# dataset's synil_validate report here. Medium-replay runs first (all three robots), then
# medium-expert. A stage's key names its own dataset, row and seed (not the lists), so a run cut
# short is resumed, and a fuller run reuses a partial one:
#   FRACTIONS=0.333 DATASETS=medium-replay docs/results/2026-12-25_curation_d4rl_rows/run.sh
# runs (and tabulates) only the keep-1/3 rows of the medium-replay datasets.
set -euo pipefail
root=$(cd "$(dirname "$0")/../../.." && pwd)
out=$(cd "$(dirname "$0")" && pwd)
profile=$root/config/d4rl_sac_quick_curation.yaml
if [[ -n "${FRACTIONS:-}" ]]; then
  mkdir -p "$root/results"
  profile=$root/results/d4rl_sac_quick_curation_subset.yaml
  sed -e "s/fractions: \[.*\]/fractions: [${FRACTIONS// /, }]/" \
    "$root/config/d4rl_sac_quick_curation.yaml" > "$profile"
fi
set +u; source "$root/build/ws/devel/setup.bash"; set -u
pipeline=("$root/build/ws/devel/lib/synil/synil_pipeline" --profile "$profile"
  --run-id d4rl_sac_quick_curation --jobs 1)
for kinds in ${DATASETS:-medium-replay medium-replay,medium-expert}; do
  "${pipeline[@]}" --datasets "$kinds"
done
run=$root/results/d4rl_sac_quick_curation
cp "$run/table.md" "$out/table.md"
cp "$run/curation/"gaps_kept*.md "$out/"
for dir in "$run/curation/"*/; do
  name=$(basename "$dir")
  mkdir -p "$out/validate/$name"
  cp "$dir/validate.md" "$dir/"*.png "$out/validate/$name/"
done
# The reports name paths relative to the repository.
sed -i "s|$root/||g" "$out/table.md" "$out/"gaps_kept*.md "$out/validate/"*/validate.md
