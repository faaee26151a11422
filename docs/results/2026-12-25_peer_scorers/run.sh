#!/usr/bin/env bash
# Every peer scorer of docs/peer_scorers.md beside mean xi and duration on each labelled dataset:
# per-episode scores with synil_peer_scores, then synil_validate with the scores as file
# rankings (curves, Spearman with intervals, the partial Spearman given duration).
#   usage: docs/results/2026-12-25_peer_scorers/run.sh [OUT_DIR]   (default results/peer_scorers)
#   ARM_DEMOS: the 300 arm demos of `make demo` (default results/quick/demos; read only)
#   SQUARE_DEMOS: the 300 Square demos of `make demo ARGS="--task square"` (default
#     results/quick_square/demos; read only)
#   ARS_D4RL: run directories of the ARS D4RL profiles (config/d4rl_quick.yaml or one restricted
#     to some robots), space-separated; each robot's medium-replay is taken from the first that
#     has d4rl/ROBOT/ROBOT-medium-replay.hdf5. Without it the ARS columns are left out.
#     ARS_MUTUAL_INFORMATION=0 leaves DemInf out there (about 10 min of CPU per dataset).
# One core, seeded; the parameters are the ones below and in docs/peer_scorers.md, fixed before
# the first run. A score file already present is kept (the run resumes).
set -euo pipefail
here=$(cd "$(dirname "$0")/../../.." && pwd)
out=${1:-$here/results/peer_scorers}
bin=${SYNIL_BIN:-$here/build/ws/devel/lib/synil}
arm=${ARM_DEMOS:-$here/results/quick/demos}
square=${SQUARE_DEMOS:-$here/results/quick_square/demos}
door=$here/data/real_human/adroit_door_human/door-human.hdf5
mkdir -p "$out/scores"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1

# The labelled data not in the repository as such: Push-T's coverage rewards (both goals,
# docs/real_human.md) and the three medium-replay datasets from the committed SAC bundles.
[[ -f $out/pusht-rewards.hdf5 ]] || "$bin/synil_pusht_reward" \
  --input "$here/data/real_human/pusht_human/pusht-human.hdf5" --output "$out/pusht-rewards.hdf5" \
  >"$out/pusht-rewards.log"
[[ -f $out/pusht-rewards-endpose.hdf5 ]] || "$bin/synil_pusht_reward" \
  --input "$here/data/real_human/pusht_human/pusht-human.hdf5" \
  --output "$out/pusht-rewards-endpose.hdf5" --goal 355.76,354.97,0.7833 \
  >"$out/pusht-rewards-endpose.log"
for robot in hopper walker2d half_cheetah; do
  [[ -f $out/d4rl/$robot-medium-replay.hdf5 ]] || "$bin/synil_make_d4rl" --robot $robot \
    --out-dir "$out/d4rl" --from-bundle "$here/data/d4rl_sac/$robot" --quiet
done
hopper=$out/d4rl/hopper-medium-replay.hdf5
walker2d=$out/d4rl/walker2d-medium-replay.hdf5
half_cheetah=$out/d4rl/half_cheetah-medium-replay.hdf5
pusht=$out/pusht-rewards.hdf5

score() {  # score NAME DATA ARGS..: one synil_peer_scores run, skipped when its file exists
  local name=$1 data=$2
  shift 2
  [[ -f $out/scores/${name/\{scorer\}/compatibility} ]] && return 0
  echo "[$(date -u +%H:%M:%S)] $name" >&2
  /usr/bin/time -f "$name: %e s wall, %U s user" -a -o "$out/scores/time.txt" \
    "$bin/synil_peer_scores" --input "$data" --output "$out/scores/$name" "$@" \
    2>>"$out/scores/log.txt"
}
# The BC ensemble (compatibility, bc_loss, action_std): 5 folds over episodes, 5 members,
# 1000 steps per fold, seed 0. SPARC at each dataset's rate on all state columns (Push-T also
# on the pointer). DemInf's mutual_information with its VAEs, seed 0. The datasets added on
# 2026-12-25 (Square, walker2d and half_cheetah medium-replay) come first, with the same
# parameters; each dataset's rate: the arm's and Square's 20 Hz, the Gym robots' timestep x
# frame_skip (synil/sim/locomotion_spec.h), door 100 Hz, Push-T 10 Hz.
ens=(--scorer compatibility,bc_loss,action_std --folds 5 --bc-steps 1000 --seed 0)
score square_sparc.csv "$square" --scorer sparc --rate 20
score 'square_{scorer}.csv' "$square" "${ens[@]}"
score walker2d_sparc.csv "$walker2d" --scorer sparc --rate 125
score half_cheetah_sparc.csv "$half_cheetah" --scorer sparc --rate 20
score 'walker2d_{scorer}.csv' "$walker2d" "${ens[@]}"
score 'half_cheetah_{scorer}.csv' "$half_cheetah" "${ens[@]}"
score square_mutual_information.csv "$square" --scorer mutual_information --seed 0
score walker2d_mutual_information.csv "$walker2d" --scorer mutual_information --seed 0
score half_cheetah_mutual_information.csv "$half_cheetah" --scorer mutual_information --seed 0
score 'door_{scorer}.csv' "$door" "${ens[@]}"
score 'pusht_{scorer}.csv' "$pusht" "${ens[@]}"
score arm_sparc.csv "$arm" --scorer sparc --rate 20
score 'arm_{scorer}.csv' "$arm" "${ens[@]}"
score hopper_sparc.csv "$hopper" --scorer sparc --rate 125
score 'hopper_{scorer}.csv' "$hopper" "${ens[@]}"
score arm_mutual_information.csv "$arm" --scorer mutual_information --seed 0
score hopper_mutual_information.csv "$hopper" --scorer mutual_information --seed 0
score door_sparc.csv "$door" --scorer sparc --rate 100
score pusht_sparc.csv "$pusht" --scorer sparc --rate 10
score pusht_sparc_pointer.csv "$pusht" --scorer sparc --rate 10 --dims s_0,s_1
score door_mutual_information.csv "$door" --scorer mutual_information --seed 0
score pusht_mutual_information.csv "$pusht" --scorer mutual_information --seed 0

# The ARS behaviour data (not committed: a d4rl-quick run makes it), with the same parameters.
ars=()
for robot in hopper walker2d half_cheetah; do
  for dir in ${ARS_D4RL:-}; do
    data=$dir/d4rl/$robot/$robot-medium-replay.hdf5
    [[ -f $data ]] || continue
    ars+=("$robot=$data")
    rate=125
    [[ $robot == half_cheetah ]] && rate=20
    score ars_${robot}_sparc.csv "$data" --scorer sparc --rate $rate
    score "ars_${robot}_{scorer}.csv" "$data" "${ens[@]}"
    break
  done
done
for entry in "${ars[@]}"; do
  [[ ${ARS_MUTUAL_INFORMATION:-1} == 0 ]] && break
  score "ars_${entry%%=*}_mutual_information.csv" "${entry#*=}" --scorer mutual_information \
    --seed 0
done

validate() {  # validate NAME DATA PREFIX ARGS..: every score file of PREFIX as a ranking
  local name=$1 data=$2 prefix=$3
  shift 3
  local files=()
  for f in "$out/scores/${prefix}"_*.csv; do
    local scorer=${f##*/${prefix}_}
    files+=(--ranking-file "${scorer%.csv}=$f")
  done
  "$bin/synil_validate" --input "$data" --out-dir "$out/$name" --seed 1 --resamples 2000 \
    "${files[@]}" "$@" --quiet
}
validate arm-tier "$arm" arm --label-from tier
validate square-tier "$square" square --label-from tier
validate hopper-medium-replay "$hopper" hopper --label-from return
validate walker2d-medium-replay "$walker2d" walker2d --label-from return
validate half_cheetah-medium-replay "$half_cheetah" half_cheetah --label-from return
ars_names=()
for entry in "${ars[@]}"; do
  validate "ars-${entry%%=*}-medium-replay" "${entry#*=}" "ars_${entry%%=*}" --label-from return
  ars_names+=("ars-${entry%%=*}-medium-replay")
done
validate door "$door" door
validate pusht "$pusht" pusht --label-from max-reward --path-dims s_0,s_1
validate pusht-endpose "$out/pusht-rewards-endpose.hdf5" pusht --label-from max-reward \
  --path-dims s_0,s_1
/usr/bin/python3 "$here/scripts/peer_scorer_tables.py" "$out" arm-tier square-tier \
  hopper-medium-replay walker2d-medium-replay half_cheetah-medium-replay "${ars_names[@]}" door \
  pusht pusht-endpose >"$out/tables.md"
/usr/bin/python3 "$here/scripts/peer_scorer_tables.py" "$out" arm-tier square-tier \
  hopper-medium-replay walker2d-medium-replay half_cheetah-medium-replay "${ars_names[@]}" door \
  pusht --readme >"$out/readme_table.md"
echo "tables: $out/tables.md; the README's: $out/readme_table.md"
