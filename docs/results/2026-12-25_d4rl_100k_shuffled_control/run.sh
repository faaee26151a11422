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
mkdir -p "$work" "$here/eval" "$here/logs"
nice -n 10 "$bin/synil_pipeline" --profile config/d4rl_quick_100k.yaml --results "$work" \
  --run-id hopper --methods synil_shuffled --jobs 1 --datasets "$datasets"
run=$work/hopper
cp "$run/table.md" "$here/table.md"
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
echo "d4rl_100k_shuffled_control: $here/table.md, $here/gaps.md"
