#!/usr/bin/env bash
# The measurements of docs/real_human.md from the repository alone: Push-T's coverage reward,
# synil_tune's label-free parameters, an SSRR reward model per dataset (config/real_human_reward.yaml)
# and synil_validate at the paper's defaults and at the tuned parameters.
#   usage: scripts/real_human_validate.sh [OUT_DIR]   (default results/real_human)
# Needs the built workspace (scripts/build_workspace.sh); a few minutes on one core.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$here/results/real_human}
bin=${SYNIL_BIN:-$here/build/ws/devel/lib/synil}
door=$here/data/real_human/adroit_door_human/door-human.hdf5
pusht_raw=$here/data/real_human/pusht_human/pusht-human.hdf5
mkdir -p "$out"

# Push-T's per-step reward at the environment's goal (256, 256, pi/4), and at the pose where
# every demonstration ends (docs/real_human.md: why both).
"$bin/synil_pusht_reward" --input "$pusht_raw" --output "$out/pusht-rewards.hdf5" >"$out/pusht-rewards.log"
"$bin/synil_pusht_reward" --input "$pusht_raw" --output "$out/pusht-rewards-endpose.hdf5" \
  --goal 355.76,354.97,0.7833 >"$out/pusht-rewards-endpose.log"

for name in door pusht; do
  if [[ $name == door ]]; then data=$door; else data=$out/pusht-rewards.hdf5; fi
  # Label-free parameters: synil_tune reads states and actions only.
  "$bin/synil_tune" --input "$data" --out "$out/$name-tuned.yaml" --quiet
  # The SSRR reward model (the data's rewards are never read by training).
  "$bin/synil_train_reward" --input "$data" --config "$here/config/real_human_reward.yaml" \
    --out "$out/$name-reward.pt" --seed 0 --quiet
done

run() {  # run NAME DATA EXTRA_ARGS..
  local name=$1 data=$2
  shift 2
  "$bin/synil_validate" --input "$data" --out-dir "$out/$name" --seed 1 --resamples 2000 "$@" \
    | tee "$out/$name.txt"
}
run door-default "$door" --reward-model "$out/door-reward.pt"
run door-tuned "$door" --reward-model "$out/door-reward.pt" --params "$out/door-tuned.yaml"
for goal in "" -endpose; do
  data=$out/pusht-rewards$goal.hdf5
  run "pusht$goal-default" "$data" --label-from max-reward --path-dims s_0,s_1 \
    --reward-model "$out/pusht-reward.pt"
  run "pusht$goal-tuned" "$data" --label-from max-reward --path-dims s_0,s_1 \
    --reward-model "$out/pusht-reward.pt" --params "$out/pusht-tuned.yaml"
done
cd "$out"
/usr/bin/python3 "$here/scripts/real_human_tables.py" door-default door-tuned pusht-default \
  pusht-tuned pusht-endpose-default pusht-endpose-tuned >"$out/tables.md"
echo "tables: $out/tables.md"
