#!/usr/bin/env bash
# The arm's curation rows for the best peer scorer on the arm, SPARC (the highest Spearman with
# the tier among the peers in docs/results/2026-12-25_peer_scorers/tables.md, +0.75): BC on the
# demos synil_curate keeps by sparc at 1/3 and 2/3, seeds 0-2, with BC's budget and evaluation.
# These are the commands pipeline.curation's stages run (src/pipeline/curation_stages.cpp),
# given by hand: the pipeline's curate stage passes no --rate, which sparc needs, and a profile
# refuses file: rankings. Everything else is the quick run's: its config.yaml, stats.yaml,
# demos and BC row (read, never written).
#   usage: QUICK=<a finished quick run, e.g. a clean clone's results/quick> \
#          docs/results/2026-12-25_peer_curation_arm/run.sh [RUN_DIR]   (default results/peer_curation_arm)
#   FRACTIONS="0.333" SEEDS="0 1": a subset (each policy and evaluation file is kept once made,
#   so a later fuller run resumes).
# One job, one thread.
set -euo pipefail
here=$(cd "$(dirname "$0")/../../.." && pwd)
folder=$(cd "$(dirname "$0")" && pwd)
run=${1:-$here/results/peer_curation_arm}
quick=${QUICK:-$here/results/quick}
bin=${SYNIL_BIN:-$here/build/ws/devel/lib/synil}
fractions=${FRACTIONS:-0.333 0.667} seeds=${SEEDS:-0 1 2}
mkdir -p "$run"/{curated,policies,curves,eval,logs}
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
source "$here/scripts/run_step.sh"  # step LOG OUTPUT CMD..
for f in $fractions; do
  pct=$(/usr/bin/python3 -c "print(round(100 * $f))")
  id=bc_kept${pct}_sparc
  step "$run/logs/curate_$id.log" "$run/curated/$id.csv" "$bin/synil_curate" --input "$quick/demos" \
    --ranking sparc --rate 20 --keep-fraction "$f" --output "$run/curated/$id" \
    --list "$run/curated/$id.csv" --stats-in "$quick/stats.yaml" --horizon 20 --stride 20 --eta 0.05
done
for s in $seeds; do
  for f in $fractions; do
    pct=$(/usr/bin/python3 -c "print(round(100 * $f))")
    id=bc_kept${pct}_sparc
    step "$run/logs/train_${id}_seed$s.log" "$run/policies/${id}_seed$s.pt" \
      "$bin/synil_train_policy" --input "$run/curated/$id" --algo bc --config "$quick/config.yaml" \
      --stats-in "$quick/stats.yaml" --seed "$s" --out "$run/policies/${id}_seed$s.pt" \
      --curve "$run/curves/${id}_seed$s.csv" --curve-episodes 10
    step "$run/logs/eval_${id}_seed$s.log" "$run/eval/${id}_seed$s.json" "$bin/synil_evaluate" \
      --policy "$run/policies/${id}_seed$s.pt" --episodes 50 --seeds 0 \
      --json "$run/eval/${id}_seed$s.json"
  done
done
# The gaps: to BC (the quick run's eval files) and to duration-curation at the same fraction,
# whose per-seed success rates (50 rollouts each, so exact) are read from the committed tables
# of docs/results/2026-12-25_curation_arm into stand-in eval files (its eval files were never
# committed).
/usr/bin/python3 - "$here/docs/results/2026-12-25_curation_arm" "$run/duration/eval" <<'PY'
import json, os, re, sys
src, out = sys.argv[1:]
os.makedirs(out, exist_ok=True)
table = "table.md"
for line in open(os.path.join(src, table)):
    m = re.match(r"\| BC, kept (\d)/3 by duration \(shorter first\) \| [^|]+\| ([\d, ]+) \|", line)
    if m:
        pct = {"1": 33, "2": 67}[m.group(1)]
        for seed, v in enumerate(int(x) for x in m.group(2).split(",")):
            with open(f"{out}/bc_kept{pct}_duration_seed{seed}.json", "w") as f:
                json.dump({"success_mean": v / 100.0, "source": f"{table}, per seed"}, f)
PY
mkdir -p "$run/bc/eval"
cp "$quick"/eval/bc_seed[0-9]*.json "$run/bc/eval/"
for f in $fractions; do
  pct=$(/usr/bin/python3 -c "print(round(100 * $f))")
  /usr/bin/python3 "$here/scripts/method_gaps.py" "$run" "$run/bc" "$run/duration" \
    --methods bc_kept${pct}_sparc --against bc,bc_kept${pct}_duration --out "$folder/gaps_kept$pct.md"
done
/usr/bin/python3 - "$run" "$folder/success.md" <<'PY'
import glob, json, os, re, statistics, sys
run, out = sys.argv[1:]
rows = {}
for d in ("", "bc", "duration"):
    for p in sorted(glob.glob(os.path.join(run, d, "eval", "*_seed*.json"))):
        m = re.match(r"(.+)_seed(\d+)\.json$", os.path.basename(p))
        rows.setdefault(m.group(1), []).append((int(m.group(2)), 100 * json.load(open(p))["success_mean"]))
with open(out, "w") as f:
    f.write("| method | success % (mean ± population std over seeds) | per seed (0, 1, 2) |\n|---|---|---|\n")
    for name, v in sorted(rows.items()):
        v = [x for _, x in sorted(v)]
        f.write(f"| {name} | {statistics.mean(v):.1f} ± {statistics.pstdev(v):.1f} | "
                f"{', '.join(f'{x:.0f}' for x in v)} |\n")
PY
cp "$run"/curated/bc_kept*_sparc.csv "$folder/"
echo "gaps: $folder/gaps_kept*.md, $folder/success.md"
