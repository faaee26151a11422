#!/usr/bin/env bash
# Regenerates this directory: PushTTask (Chipmunk2D) against the 151 recorded human Push-T
# demonstrations (docs/pusht.md): seeded resets, open-loop replay, one-step errors, and which
# goal the recorded episodes end at. Run after a build, from anywhere.
set -euo pipefail
cd "$(dirname "$0")/../../.."
out=docs/results/2026-12-25_pusht_fidelity
bin=${SYNIL_BIN:-build/ws/devel/lib/synil}
data=data/real_human/pusht_human/pusht-human.hdf5
# Debian's Chipmunk is a debug build and prints its banner on stdout: not part of the result.
"$bin/synil_pusht_fidelity" --input "$data" | grep -v -i "chipmunk\|debug enabled\|NDEBUG" > "$out/fidelity.txt"
"$bin/synil_pusht_fidelity" --input "$data" --goal 256,256,0.7853981633974483 \
  --goal 355.76,354.97,0.7833 --goal 356,356,0.7853981633974483 \
  | grep -v -i "chipmunk\|debug enabled\|NDEBUG" > "$out/goals.txt"
