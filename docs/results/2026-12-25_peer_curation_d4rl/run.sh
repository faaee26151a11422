#!/usr/bin/env bash
# D4RL curation rows for the best peer scorer on D4RL, DemInf's mutual_information (the highest
# Spearman with the return among the peers on hopper medium-replay, +0.92, and the only one with
# information beyond length there, +0.46 given duration; docs/results/2026-12-25_peer_scorers/
# tables.md): BC on the episodes synil_curate keeps by its committed per-episode scores
# (scores/hopper_mutual_information.csv, seed 0) at 1/3 and 2/3, seeds 0-2, with the D4RL
# curation rows' BC budget and evaluation. The commands are those of pipeline.curation's stages
# (src/pipeline/curation_stages.cpp), given by hand with a file: ranking, which a profile
# refuses. DemInf was scored on hopper only (its VAEs cost ~10 min of CPU per dataset), so this
# is one dataset.
# The pipeline now plans this: pipeline.curation.rankings: ["file:<the CSV>"] or [mutual_information].
# Everything else is a finished run of config/d4rl_sac_quick_curation_length_peer.yaml on the
# medium-replay datasets (docs/results/2026-12-25_curation_length_peer_d4rl/run.sh): its
# hopper-medium-replay file, statistics, config.yaml and reference returns (read, never
# written), and its BC, duration (both directions) and oracle evaluations for the gaps.
#   usage: D4RL_RUN=<that run, default results/d4rl_sac_quick_curation_length_peer> \
#          docs/results/2026-12-25_peer_curation_d4rl/run.sh [RUN_DIR]  (default results/peer_curation_d4rl)
# One job, one thread. Each policy and evaluation file is kept once made (the run resumes).
set -euo pipefail
here=$(cd "$(dirname "$0")/../../.." && pwd)
folder=$(cd "$(dirname "$0")" && pwd)
run=${1:-$here/results/peer_curation_d4rl}
d4rl=${D4RL_RUN:-$here/results/d4rl_sac_quick_curation_length_peer}
bin=${SYNIL_BIN:-$here/build/ws/devel/lib/synil}
scores=$here/docs/results/2026-12-25_peer_scorers/scores/hopper_mutual_information.csv
data=hopper-medium-replay
fractions=${FRACTIONS:-0.333 0.667} seeds=${SEEDS:-0 1 2}
for f in "$d4rl/d4rl/hopper/$data.hdf5" "$d4rl/stats/$data.yaml" "$d4rl/config.yaml" \
  "$d4rl/eval/$data/bc_seed0.json"; do
  [[ -f $f ]] || { echo "error: $f missing: D4RL_RUN must be a finished medium-replay run of config/d4rl_sac_quick_curation_length_peer.yaml" >&2; exit 2; }
done
mkdir -p "$run"/{curated/$data,policies/$data,eval/$data,logs}
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
source "$here/scripts/run_step.sh"  # step LOG OUTPUT CMD..
for f in $fractions; do
  pct=$(/usr/bin/python3 -c "print(round(100 * $f))")
  id=bc_kept${pct}_mutual_information
  step "$run/logs/curate_${id}_$data.log" "$run/curated/$data/$id.csv" "$bin/synil_curate" \
    --input "$d4rl/d4rl/hopper/$data.hdf5" --ranking "file:$scores" --keep-fraction "$f" \
    --output "$run/curated/$data/$id.hdf5" --list "$run/curated/$data/$id.csv" \
    --stats-in "$d4rl/stats/$data.yaml" --horizon 200 --stride 100 --eta 0.05
done
for s in $seeds; do
  for f in $fractions; do
    pct=$(/usr/bin/python3 -c "print(round(100 * $f))")
    id=bc_kept${pct}_mutual_information
    step "$run/logs/train_${id}_${data}_seed$s.log" "$run/policies/$data/${id}_seed$s.pt" \
      "$bin/synil_train_policy" --input "$run/curated/$data/$id.hdf5" --algo bc \
      --config "$d4rl/config.yaml" --stats-in "$d4rl/stats/$data.yaml" --seed "$s" \
      --out "$run/policies/$data/${id}_seed$s.pt" --quiet
    step "$run/logs/eval_${id}_${data}_seed$s.log" "$run/eval/$data/${id}_seed$s.json" \
      "$bin/synil_evaluate" --policy "$run/policies/$data/${id}_seed$s.pt" --task hopper \
      --reference "$d4rl/d4rl/hopper/reference_returns.json" --episodes 10 --seeds 0 \
      --json "$run/eval/$data/${id}_seed$s.json"
  done
done
# The comparison rows: copies of the length-peer run's hopper evaluations.
mkdir -p "$run/compared/eval/$data"
cp "$d4rl/eval/$data/"bc_seed[0-9]*.json "$d4rl/eval/$data/"bc_kept*_duration*_seed*.json \
  "$d4rl/eval/$data/"bc_kept*_oracle_return_seed*.json "$run/compared/eval/$data/"
for f in $fractions; do
  pct=$(/usr/bin/python3 -c "print(round(100 * $f))")
  /usr/bin/python3 "$here/scripts/method_gaps.py" "$run" "$run/compared" \
    --methods bc_kept${pct}_mutual_information \
    --against bc,bc_kept${pct}_duration_longer_first,bc_kept${pct}_duration,bc_kept${pct}_oracle_return \
    --out "$folder/gaps_kept$pct.md"
done
/usr/bin/python3 "$here/scripts/eval_returns_table.py" "$run" "$run/compared" --out "$folder/returns.md"
cp "$run/curated/$data/"bc_kept*_mutual_information.csv "$folder/"
echo "gaps: $folder/gaps_kept*.md, $folder/returns.md"
