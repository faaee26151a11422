#!/bin/bash
# Rebuilds this folder's data (README.md is the reading, written by hand): the pusht_curation
# pipeline profile (config/pusht_curation.yaml, docs/pusht.md) on one core, then copies its
# table, the gap tables, the kept-label curves, each curated row's list of kept demos and every
# evaluation here with the wall time. Needs a build (scripts/build_workspace.sh); no ROS master.
# A run cut short resumes: re-running skips the finished stages.
set -euo pipefail
cd "$(dirname "$0")/../../.."
out=docs/results/2026-12-25_pusht_curation
run=results/pusht_curation
set +u
source build/ws/devel/setup.bash
set -u
start=$(date +%s)
OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 build/ws/devel/lib/synil/synil_pipeline \
  --profile config/pusht_curation.yaml --jobs 1 --results results --run-id pusht_curation
end=$(date +%s)
cp "$run/table.md" "$run/config.yaml" "$out/"
mkdir -p "$out/eval" "$out/curation" "$out/curated"
cp "$run"/eval/*.json "$out/eval/"
cp "$run"/curation/*.md "$run"/curation/*.json "$out/curation/"
cp "$run"/curation/*.png "$out/curation/" 2>/dev/null || true  # drawn when matplotlib is there
cp "$run"/curated/*.csv "$out/curated/"
echo "wall time of synil_pipeline --profile config/pusht_curation.yaml --jobs 1: $((end - start)) s ($(nproc) cores, $(date -u +%F))" |
  tee "$out/wall_time.txt"
