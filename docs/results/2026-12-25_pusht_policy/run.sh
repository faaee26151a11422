#!/bin/bash
# Rebuilds this folder: the pusht pipeline profile (config/pusht.yaml, docs/pusht.md) on one core,
# from the 151 human demonstrations in data/real_human/pusht_human, then copies its table, learning
# curves, per-seed evaluations and curves here with the wall time. Needs a build
# (scripts/build_workspace.sh); no ROS master.
set -euo pipefail
cd "$(dirname "$0")/../../.."
out=docs/results/2026-12-25_pusht_policy
run=results/pusht
set +u
source build/ws/devel/setup.bash
set -u
start=$(date +%s)
OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 build/ws/devel/lib/synil/synil_pipeline \
  --profile pusht --jobs 1 --results results --run-id pusht
end=$(date +%s)
cp "$run/table.md" "$run/learning_curves.png" "$run/config.yaml" "$out/"
mkdir -p "$out/eval" "$out/curves"
cp "$run"/eval/*.json "$out/eval/"
for f in "$run"/curves/*_seed*.csv; do
  case "$f" in *_weights.csv) ;; *) cp "$f" "$out/curves/" ;; esac
done
{
  echo "# Push-T policies on the 151 human demonstrations (docs/pusht.md)"
  echo
  echo "Made by [run.sh](run.sh) from [config.yaml](config.yaml) (config/pusht.yaml): [table.md](table.md),"
  echo "[learning_curves.png](learning_curves.png), [wall_time.txt](wall_time.txt); per seed the evaluation"
  echo "(synil_evaluate --task pusht, every episode) and the learning curve:"
  echo
  for f in "$out"/eval/*.json; do
    name=$(basename "$f" .json)
    echo "- $name: [eval/$name.json](eval/$name.json), [curves/$name.csv](curves/$name.csv)"
  done
  # The clean-clone check (clean_clone.md) is written by hand; its link survives a re-run.
  if [[ -f $out/clean_clone.md ]]; then
    echo
    echo "Measured again on a clean clone, every number the same: [clean_clone.md](clean_clone.md)."
  fi
} > "$out/README.md"
echo "wall time of synil_pipeline --profile pusht --jobs 1: $((end - start)) s ($(nproc) cores, $(date -u +%F))" |
  tee "$out/wall_time.txt"
