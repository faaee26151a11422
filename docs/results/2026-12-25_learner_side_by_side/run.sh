#!/bin/bash
# Rebuilds this folder (issue #48, 2026-12-25): SAC's update with the flat optimiser against the
# per-parameter one (scripts/bench_ab.py: main 4d7c5a5's libsynil_learning.so as A, this build's
# as B, same binary, alternately), then two trainings side by side against one alone for IQL and
# SAC (scripts/bench_side_by_side.py). Run from the repository root after a build, with
# OLD_LIB_DIR a directory holding 4d7c5a5's build/ws/devel/lib/libsynil_learning.so. On a shared
# machine run it when nothing else of yours runs; the ratios, not the rates, are the result.
set -euo pipefail
: "${OLD_LIB_DIR:?set OLD_LIB_DIR to a directory holding 4d7c5a5's libsynil_learning.so}"
BIN=build/ws/devel/lib/synil
OUT=docs/results/2026-12-25_learner_side_by_side
NEW_LIB_DIR=$(mktemp -d)
trap 'rm -rf "$NEW_LIB_DIR"' EXIT
cp build/ws/devel/lib/libsynil_learning.so "$NEW_LIB_DIR/"
nice -n 10 /usr/bin/python3 scripts/bench_ab.py --bench "$BIN/synil_bench_sac" \
  --old-lib-dir "$OLD_LIB_DIR" --new-lib-dir "$NEW_LIB_DIR" --reps 6 \
  -- --threads 1 --steps 150 --warmup 20 > "$OUT/ab_sac.txt"
nice -n 10 /usr/bin/python3 scripts/bench_side_by_side.py --bench "$BIN/synil_bench_iql" \
  --reps 3 -- --steps 150 --warmup 20 --no-parallel > "$OUT/side_by_side_iql.txt"
nice -n 10 /usr/bin/python3 scripts/bench_side_by_side.py --bench "$BIN/synil_bench_sac" \
  --reps 3 -- --steps 150 --warmup 20 > "$OUT/side_by_side_sac.txt"
