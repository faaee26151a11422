#!/bin/bash
# Rebuilds this folder: BC on the episodes synil_curate keeps of each SAC medium-replay dataset by
# duration_longer_first and by sparc (the curate stage passes each robot's control rate), at keep
# 1/3 and 2/3, beside BC on every episode, duration (shorter first) and the return oracle, with
# d4rl_sac_quick's BC budget, seeds and evaluation (config/d4rl_sac_quick_curation_length_peer.yaml,
# which differs from d4rl_sac_quick_curation.yaml in its rankings only), into
# results/d4rl_sac_quick_curation_length_peer; then copies table.md, the gap tables and each
# dataset's synil_validate report here.
# CPU comes first to what matters most, in three passes over the one run directory (a stage's key
# names its own dataset, row and seed, not the lists, so each pass reuses the last one's stages
# and a run cut short resumes): (1) hopper and walker2d, the new rankings only; (2) half_cheetah
# too; (3) the whole profile, adding duration (shorter first) and the oracle. Each pass ends with
# its own table and gaps, copied here. PASSES="3" runs only the last (the same result).
# One job at nice 10. DATASETS=medium-replay,medium-expert also runs the medium-expert datasets.
set -euo pipefail
root=$(cd "$(dirname "$0")/../../.." && pwd)
out=$(cd "$(dirname "$0")" && pwd)
set +u; source "$root/build/ws/devel/setup.bash"; set -u
run_id=d4rl_sac_quick_curation_length_peer
profile=$root/config/$run_id.yaml
run=$root/results/$run_id
mkdir -p "$root/results"
copy_results() {
  cp "$run/table.md" "$out/table.md"
  cp "$run/curation/"gaps_kept*.md "$out/"
  for dir in "$run/curation/"*/; do
    name=$(basename "$dir")
    [[ -e $dir/validate.md ]] || continue
    mkdir -p "$out/validate/$name"
    cp "$dir/validate.md" "$out/validate/$name/"
    cp "$dir/"*.png "$out/validate/$name/" 2>/dev/null || true
  done
  # Every other row at a fraction against longer-first duration (its own Holm family).
  for pct in 33 67; do
    methods=$(ls "$run/eval/"*/ 2>/dev/null | sed -n "s/^\(bc_kept${pct}_[a-z_0-9]*\)_seed[0-9]*\.json$/\1/p" |
      sort -u | grep -v "_duration_longer_first$" | paste -sd, -)
    [[ -n $methods ]] || continue
    /usr/bin/python3 "$root/scripts/method_gaps.py" "$run" --methods "$methods" \
      --against "bc_kept${pct}_duration_longer_first" --out "$out/gaps_vs_longer_first_kept$pct.md"
  done
  # The kept lists of the new rows (which episodes each trained on).
  mkdir -p "$out/kept"
  for f in "$run/curated/"*/bc_kept*_{duration_longer_first,sparc}.csv; do
    [[ -e $f ]] && cp "$f" "$out/kept/$(basename "$(dirname "$f")")_$(basename "$f")"
  done
  # The reports name paths relative to the repository.
  sed -i "s|$root/||g" "$out/table.md" "$out/"gaps_*.md "$out/validate/"*/validate.md
  /usr/bin/python3 "$out/summary.py" > /dev/null  # kept_lengths.md, from kept/
}
for pass in ${PASSES:-1 2 3}; do
  case $pass in
    1) sed -e 's/^  robots: \[.*\]/  robots: [hopper, walker2d]/' \
         -e 's/^    rankings: \[.*\]/    rankings: [duration_longer_first, sparc]/' "$profile" ;;
    2) sed -e 's/^    rankings: \[.*\]/    rankings: [duration_longer_first, sparc]/' "$profile" ;;
    3) cat "$profile" ;;
  esac > "$run.pass$pass.yaml"
  echo "[$(date -u +%H:%M:%S)] pass $pass" >&2
  nice -n 10 "$root/build/ws/devel/lib/synil/synil_pipeline" --profile "$run.pass$pass.yaml" \
    --run-id "$run_id" --jobs 1 --datasets "${DATASETS:-medium-replay}"
  copy_results
done
# Mean xi, synil_doctor's score, the SSRR sum and the random draws against longer-first duration:
# their rows are the committed D4RL curation run's (docs/results/2026-12-25_curation_d4rl_rows,
# whose run.sh writes results/d4rl_sac_quick_curation; XI_RUN names another copy). Its BC-all,
# duration and oracle evaluations are bit-identical to this run's (README), so its rows are
# on the same footing. Skipped when that run is not there.
xi_run=${XI_RUN:-$root/results/d4rl_sac_quick_curation}
if compgen -G "$xi_run/eval/*-medium-replay/bc_kept33_mean_xi_seed0.json" > /dev/null; then
  rows=$run.xi_rows
  rm -rf "$rows"
  for dir in "$xi_run/eval/"*-medium-replay; do
    mkdir -p "$rows/eval/$(basename "$dir")"
    cp "$dir/"bc_kept*_{mean_xi,doctor_score,ssrr_reward_sum,random[0-9]}_seed*.json \
      "$rows/eval/$(basename "$dir")/"
  done
  for pct in 33 67; do
    methods=bc_kept${pct}_mean_xi,bc_kept${pct}_doctor_score,bc_kept${pct}_ssrr_reward_sum
    methods+=,bc_kept${pct}_random0,bc_kept${pct}_random1,bc_kept${pct}_random2
    /usr/bin/python3 "$root/scripts/method_gaps.py" "$run" "$rows" --methods "$methods" \
      --against "bc_kept${pct}_duration_longer_first" --out "$out/gaps_xi_vs_longer_first_kept$pct.md"
  done
  sed -i "s|$root/||g" "$out/"gaps_xi_*.md
fi
