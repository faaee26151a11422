#!/usr/bin/env bash
# The length baseline pointed the right way on the SAC medium-expert datasets: BC on the episodes
# synil_curate keeps by duration_longer_first at 1/3 and 2/3, seeds 0-2, with the D4RL curation
# rows' BC budget and evaluation, beside that run's BC, mean xi, shorter-first duration and return
# oracle rows. These are the commands pipeline.curation's stages run
# (src/pipeline/curation_stages.cpp), given by hand against a finished run of
# config/d4rl_sac_quick_curation.yaml (docs/results/2026-12-25_curation_d4rl_rows/run.sh): its
# datasets, statistics, config.yaml and reference returns are read, never written, and its
# evaluations are the compared rows. (Rerunning that profile with a new ranking list would
# rebuild its datasets and every stage after them.)
# The pipeline plans this: pipeline.curation.rankings: [duration_longer_first] (or "file:<a CSV>").
#   usage: D4RL_RUN=<that run, default results/d4rl_sac_quick_curation> \
#          docs/results/2026-12-25_curation_longer_first_me/run.sh [RUN_DIR]  (default results/curation_longer_first_me)
# One job, one thread. Each policy and evaluation file is kept once made (the run resumes).
set -euo pipefail
here=$(cd "$(dirname "$0")/../../.." && pwd)
folder=$(cd "$(dirname "$0")" && pwd)
run=${1:-$here/results/curation_longer_first_me}
d4rl=${D4RL_RUN:-$here/results/d4rl_sac_quick_curation}
bin=${SYNIL_BIN:-$here/build/ws/devel/lib/synil}
robots=${ROBOTS:-hopper walker2d half_cheetah}
fractions=${FRACTIONS:-0.333 0.667} seeds=${SEEDS:-0 1 2}
ranking=duration_longer_first
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
source "$here/scripts/run_step.sh"  # step LOG OUTPUT CMD..
mkdir -p "$run/logs" "$run/compared"
for robot in $robots; do
  data=$robot-medium-expert
  for f in "$d4rl/d4rl/$robot/$data.hdf5" "$d4rl/stats/$data.yaml" "$d4rl/config.yaml" \
    "$d4rl/eval/$data/bc_seed0.json"; do
    [[ -f $f ]] || { echo "error: $f missing: D4RL_RUN must be a finished run of config/d4rl_sac_quick_curation.yaml with the medium-expert datasets" >&2; exit 2; }
  done
  mkdir -p "$run"/{curated,policies,eval}/$data "$run/compared/eval/$data"
  for f in $fractions; do
    pct=$(/usr/bin/python3 -c "print(round(100 * $f))")
    id=bc_kept${pct}_$ranking
    step "$run/logs/curate_${id}_$data.log" "$run/curated/$data/$id.csv" "$bin/synil_curate" \
      --input "$d4rl/d4rl/$robot/$data.hdf5" --ranking $ranking --keep-fraction "$f" \
      --output "$run/curated/$data/$id.hdf5" --list "$run/curated/$data/$id.csv" \
      --stats-in "$d4rl/stats/$data.yaml" --horizon 200 --stride 100 --eta 0.05
  done
  for s in $seeds; do
    for f in $fractions; do
      pct=$(/usr/bin/python3 -c "print(round(100 * $f))")
      id=bc_kept${pct}_$ranking
      step "$run/logs/train_${id}_${data}_seed$s.log" "$run/policies/$data/${id}_seed$s.pt" \
        "$bin/synil_train_policy" --input "$run/curated/$data/$id.hdf5" --algo bc \
        --config "$d4rl/config.yaml" --stats-in "$d4rl/stats/$data.yaml" --seed "$s" \
        --out "$run/policies/$data/${id}_seed$s.pt" --quiet
      step "$run/logs/eval_${id}_${data}_seed$s.log" "$run/eval/$data/${id}_seed$s.json" \
        "$bin/synil_evaluate" --policy "$run/policies/$data/${id}_seed$s.pt" --task "$robot" \
        --reference "$d4rl/d4rl/$robot/reference_returns.json" --episodes 10 --seeds 0 \
        --json "$run/eval/$data/${id}_seed$s.json"
    done
  done
  # The compared rows: copies of that run's evaluations of this dataset.
  cp "$d4rl/eval/$data/"bc_seed[0-9]*.json "$d4rl/eval/$data/"bc_kept*_mean_xi_seed*.json \
    "$d4rl/eval/$data/"bc_kept*_duration_seed*.json \
    "$d4rl/eval/$data/"bc_kept*_oracle_return_seed*.json "$run/compared/eval/$data/"
done
for f in $fractions; do
  pct=$(/usr/bin/python3 -c "print(round(100 * $f))")
  /usr/bin/python3 "$here/scripts/method_gaps.py" "$run" "$run/compared" \
    --methods bc_kept${pct}_${ranking},bc_kept${pct}_mean_xi,bc_kept${pct}_oracle_return \
    --against bc,bc_kept${pct}_${ranking} --out "$folder/gaps_kept$pct.md"
done
/usr/bin/python3 "$here/scripts/eval_returns_table.py" "$run" "$run/compared" --out "$folder/returns.md"
for robot in $robots; do  # the kept lists, one per dataset and fraction
  for c in "$run/curated/$robot-medium-expert/"bc_kept*_$ranking.csv; do
    cp "$c" "$folder/$robot-medium-expert_$(basename "$c")"
  done
done
echo "gaps: $folder/gaps_kept*.md, $folder/returns.md"
