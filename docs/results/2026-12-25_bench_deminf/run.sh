#!/usr/bin/env bash
# DemInf's mutual_information on the 300 arm demos, synil beside PyTorch (scripts/bench_deminf.py,
# the `make bench` entry), as measured for docs/peer_scorers.md on a loaded machine: 1 thread,
# each VAE 1000 steps (the full work, 20 000 each, is projected from these, and marked so), two
# interleaved rounds. Writes bench.txt here.
#   usage: ARM_DEMOS=<a clean clone>/results/quick/demos docs/results/2026-12-25_bench_deminf/run.sh
set -euo pipefail
here=$(cd "$(dirname "$0")/../../.." && pwd)
folder=$(cd "$(dirname "$0")" && pwd)
arm=${ARM_DEMOS:-$here/results/quick/demos}
{
  echo "\$ bench_deminf.py --input <arm demos> --vae-steps ${VAE_STEPS:-1000} --rounds ${ROUNDS:-2} --threads 1"
  echo "synil $(git -C "$here" rev-parse --short HEAD); $(date -u '+%Y-%m-%d %H:%M UTC'); $(nproc) cores; load average at start $(cut -d' ' -f1-3 /proc/loadavg)"
  /usr/bin/python3 "$here/scripts/bench_deminf.py" --synil-bin "$here/build/ws/devel/lib/synil/synil_bench_deminf" \
    --input "$arm" --vae-steps "${VAE_STEPS:-1000}" --rounds "${ROUNDS:-2}" --threads 1
} >"$folder/bench.txt"
cat "$folder/bench.txt"
