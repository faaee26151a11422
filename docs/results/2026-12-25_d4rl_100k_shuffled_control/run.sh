#!/usr/bin/env bash
# Re-measures the 100 000-step hopper shuffled control (config/d4rl_quick_100k.yaml, unchanged)
# with the control as the code now makes it: SynIL's rewards normalised with SynIL's own
# return_range factor and offset, then permuted (issue 43). Only that row runs
# (--methods synil_shuffled): no other row reads the shuffled reward, and the reward models it
# permutes are re-trained at the profile's test_fraction 0, so their fit shows they are the
# committed ones. Then gaps.py writes gaps.md against the committed 100 000-step rows.
#   usage: run.sh [WORK_DIR]   (default results/d4rl_100k_shuffled_control)
#   DATASETS=medium-replay (default) or medium-replay,medium-expert: the pipeline's --datasets;
#   each run resumes the last (the stage cache).
set -euo pipefail
cd "$(dirname "$0")/../../.."
here=docs/results/2026-12-25_d4rl_100k_shuffled_control
work=$(realpath -m "${1:-results/d4rl_100k_shuffled_control}")
bin=${SYNIL_BIN:-build/ws/devel/lib/synil}
datasets=${DATASETS:-medium-replay}
mkdir -p "$work"
nice -n 10 "$bin/synil_pipeline" --profile config/d4rl_quick_100k.yaml --results "$work" \
  --run-id hopper --methods synil_shuffled --jobs 1 --datasets "$datasets"
docs/results/2026-12-25_d4rl_shuffled_control/file_run.sh "$work/hopper" "$here"
echo "d4rl_100k_shuffled_control: $here/table.md, $here/gaps.md"
