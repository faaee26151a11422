#!/bin/bash
# Rebuilds the idle-machine side-by-side files of this folder (issue #48, item 2): the same
# scripts/bench_side_by_side.py as run.sh, at 150 steps x 3 reps and at make bench's 300 steps x 5
# reps, for IQL and SAC. Run from the repository root after a build, with nothing else running
# (check the load average the script prints before and after).
set -euo pipefail
BIN=build/ws/devel/lib/synil
OUT=docs/results/2026-12-25_learner_side_by_side
for learner in iql sac; do
  /usr/bin/python3 scripts/bench_side_by_side.py --bench "$BIN/synil_bench_$learner" --reps 3 \
    -- --steps 150 --warmup 20 --no-parallel > "$OUT/side_by_side_${learner}_idle_150.txt"
done
for learner in iql sac; do
  /usr/bin/python3 scripts/bench_side_by_side.py --bench "$BIN/synil_bench_$learner" --reps 5 \
    -- --steps 300 --warmup 30 --no-parallel > "$OUT/side_by_side_${learner}_idle_300.txt"
done
