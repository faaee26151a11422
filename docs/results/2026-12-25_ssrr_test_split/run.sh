#!/usr/bin/env bash
# Re-measures the SSRR fit of the arm's quick profile and of the D4RL quick profile with a test
# split (reward.test_fraction 0.1, the validation split's size; fixed before the run, not tuned),
# the split seeded as the pipeline seeds it (synil_train_reward --seed 0). Only the reward
# stages are needed, so:
#   arm:  synil_train_reward and synil_report on a `make demo` run's demos, exactly as the
#         pipeline's reward and report stages call them, once with config/quick.yaml as it is
#         (test_fraction 0: the committed table's number, re-measured) and once with the test
#         split;
#   D4RL: synil_pipeline on config/d4rl_quick.yaml with the test split, restricted to the
#         cheapest policy row (--methods bc), one seed, and the half-cheetah and the hopper
#         (walker2d was left out for CPU: its ARS alone is the largest stage); its ARS, score,
#         reward and correlation stages are the profile's own (their stage keys read only
#         synergy: and reward:); BC's numbers in its table.md are not part of this result.
#         The hopper's ARS stage is the shuffled-control run's (the same stage key: its
#         iterations, transitions, seed and model file); when that run has finished it, it is
#         copied with its stamp instead of being run twice.
# Then make_table.py writes table.md from the logs and correlation files (copied into logs/
# here) and the committed tables it compares with.
#   ROBOTS=walker2d run.sh ...: the D4RL part on those robots instead (default half_cheetah,
#         hopper), into its own run directory; a robot whose ARS stage a shuffled-control run
#         (SHUFFLED_RUNS, default its hopper and half_cheetah_walker2d runs) has finished with
#         the same binaries is copied from there with its stamp (the same stage key).
#   usage: run.sh [WORK_DIR [ARM_RUN]]   WORK_DIR default results/ssrr_test_split;
#          ARM_RUN: a finished `make demo` run directory (demos/, stats.yaml), default results/quick
set -euo pipefail
cd "$(dirname "$0")/../../.."
here=docs/results/2026-12-25_ssrr_test_split
work=$(realpath -m "${1:-results/ssrr_test_split}")
arm=$(realpath -m "${2:-results/quick}")
bin=${SYNIL_BIN:-build/ws/devel/lib/synil}
mkdir -p "$work/arm" "$here/logs"
with_test_split() {  # the sed docs/method.md §5 gives
  sed 's/^  validation_fraction: .*$/&\n  test_fraction: 0.1/' "$1"
}
with_test_split config/quick.yaml > "$work/quick_test_split.yaml"
robots=${ROBOTS:-half_cheetah,hopper}
run_id=d4rl_quick_test_split
[[ $robots == half_cheetah,hopper ]] || run_id=d4rl_quick_test_split_${robots//,/_}
with_test_split config/d4rl_quick.yaml | sed -e 's/^  seeds: .*$/  seeds: [0]/' \
  -e "s/^  robots: .*$/  robots: [${robots//,/, }]/" > "$work/$run_id.yaml"
grep -q '^  test_fraction: 0.1$' "$work/quick_test_split.yaml"
grep -q '^  test_fraction: 0.1$' "$work/$run_id.yaml"

# The arm: validation only (as committed), then with the test split.
for split in validation_only test_split; do
  config=config/quick.yaml
  [[ $split == test_split ]] && config=$work/quick_test_split.yaml
  model=$work/arm/reward_$split.pt
  if [[ ! -f $model ]]; then
    nice -n 10 "$bin/synil_train_reward" --input "$arm/demos" --config "$config" \
      --stats-in "$arm/stats.yaml" --seed 0 --out "$model" --quiet > "$work/arm/reward_$split.log"
    nice -n 10 "$bin/synil_report" --input "$arm/demos" --reward-model "$model" \
      --out-dir "$work/arm/report_$split" > "$work/arm/report_$split.log"
  fi
  cp "$work/arm/reward_$split.log" "$here/logs/arm_reward_$split.log"
  cp "$work/arm/report_$split/correlation.md" "$here/logs/arm_report_$split.md"
done

# D4RL: the profile's own stages (resumable: a rerun skips the finished ones).
d4rl=$work/$run_id
shared_runs=${SHUFFLED_RUNS:-results/d4rl_shuffled_control/hopper results/d4rl_shuffled_control/half_cheetah_walker2d}
for robot in ${robots//,/ }; do
  for shared in $shared_runs; do
    if [[ -f $shared/stages/d4rl_$robot.done && ! -f $d4rl/stages/d4rl_$robot.done ]]; then
      mkdir -p "$d4rl/d4rl" "$d4rl/stages" "$d4rl/logs"
      cp -r "$shared/d4rl/$robot" "$d4rl/d4rl/"
      cp "$shared/stages/d4rl_$robot.done" "$d4rl/stages/"
      cp "$shared/logs/d4rl_$robot.log" "$d4rl/logs/"
    fi
  done
done
# ASSEMBLE_ONLY=1 skips it and files what finished (a run stopped at a deadline).
if [[ -z ${ASSEMBLE_ONLY:-} ]]; then
  nice -n 10 "$bin/synil_pipeline" --profile "$work/$run_id.yaml" \
    --results "$work" --run-id $run_id --methods bc --jobs 1
fi
# Each finished reward stage's log and its correlation stage's correlation.json.
for json in "$d4rl"/report/*/correlation.json; do
  name=$(basename "$(dirname "$json")")
  cp "$d4rl/logs/reward_$name.log" "$here/logs/d4rl_reward_$name.log"
  cp "$json" "$here/logs/d4rl_correlation_$name.json"
done
/usr/bin/python3 "$here/make_table.py" > "$here/table.md.partial"
mv "$here/table.md.partial" "$here/table.md"
echo "ssrr_test_split: $here/table.md"
