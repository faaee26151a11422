#!/usr/bin/env bash
# Re-measures the D4RL shuffled control on the hopper (2026-12-21_d4rl_quick_hopper_controls'
# profile, unchanged: the same datasets, seeds 0-2, 5 000 steps) with the control as the code
# now makes it: SynIL's rewards normalised with SynIL's own return_range factor and offset,
# then permuted (issue 43). Only that row is run (--methods synil_shuffled): no other row reads
# the shuffled reward, and the reward models it permutes are re-trained here at the profile's
# test_fraction 0, so their fit shows they are the committed ones. Then gaps.py writes gaps.md
# (scripts/method_gaps.py, Holm) against the committed rows; table.md is the pipeline's own.
#   usage: run.sh [WORK_DIR]   (default results/d4rl_shuffled_control)
#   OTHERS=1 run.sh [WORK_DIR]: the same row on half_cheetah and walker2d instead, with
#     config/d4rl_quick.yaml restricted to those robots (nothing else changed: the 5 000-step
#     table of every dataset, 2026-12-22_d4rl_quick_clean_clone, is their treatment); its table
#     is table_half_cheetah_walker2d.md, its evaluations join eval/.
set -euo pipefail
cd "$(dirname "$0")/../../.."
here=docs/results/2026-12-25_d4rl_shuffled_control
work=$(realpath -m "${1:-results/d4rl_shuffled_control}")
bin=${SYNIL_BIN:-build/ws/devel/lib/synil}
mkdir -p "$work" "$here/eval"
# DATASETS=medium,medium-replay: only those (the pipeline's --datasets); for a run stopped at a
# deadline, re-running with the finished ones writes their table.md (every stage skipped).
profile=docs/results/2026-12-21_d4rl_quick_hopper_controls/profile.yaml
id=hopper table=table.md
if [[ -n ${OTHERS:-} ]]; then
  profile=$work/d4rl_quick_half_cheetah_walker2d.yaml id=half_cheetah_walker2d
  table=table_half_cheetah_walker2d.md
  sed 's/^  robots: .*$/  robots: [half_cheetah, walker2d]/' config/d4rl_quick.yaml >"$profile"
  grep -q '^  robots: \[half_cheetah, walker2d\]$' "$profile"
fi
nice -n 10 "$bin/synil_pipeline" --profile "$profile" --results "$work" --run-id $id \
  --methods synil_shuffled --jobs 1 ${DATASETS:+--datasets "$DATASETS"}
"$here/file_run.sh" "$work/$id" "$here" "$table"
echo "d4rl_shuffled_control: $here/table.md, $here/gaps.md"
