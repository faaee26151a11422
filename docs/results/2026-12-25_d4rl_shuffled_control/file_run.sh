#!/usr/bin/env bash
# Files a finished shuffled-control run into a results folder: its table.md (as TABLE), the
# reward stages' logs, the per-seed evaluations (small JSON, so gaps.md regenerates from the
# repository alone; a dataset only with all three seeds: an interrupted run has fewer), then
# the folder's gaps.py into gaps.md. Used by this folder's run.sh and the 100 000-step one's.
#   usage: file_run.sh RUN_DIR FOLDER [TABLE]   (TABLE default table.md)
set -euo pipefail
run=$1 here=$2 table=${3:-table.md}
cp "$run/table.md" "$here/$table"
mkdir -p "$here/logs"
for stamp in "$run"/stages/reward_*.done; do
  name=$(basename "$stamp" .done)
  cp "$run/logs/$name.log" "$here/logs/"
done
for dir in "$run"/eval/*/; do
  name=$(basename "$dir")
  if [[ $(ls "$dir" | grep -c '^synil_shuffled_seed[0-2]\.json$') == 3 ]]; then
    mkdir -p "$here/eval/$name"
    cp "$dir"/synil_shuffled_seed[0-2].json "$here/eval/$name/"
  fi
done
/usr/bin/python3 "$here/gaps.py" > "$here/gaps.md.partial"
mv "$here/gaps.md.partial" "$here/gaps.md"
