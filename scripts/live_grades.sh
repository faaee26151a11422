#!/usr/bin/env bash
# usage: scripts/live_grades.sh STATS.yaml REFERENCE.csv [OPERATOR ...]
# One whole live demonstration per scripted operator (default: both better and both worse ones)
# through the scoring node with a reference, on a private master; prints a Markdown table of
# each demonstration's median percentile and grade from `live_monitor --plain` (docs/live_feedback.md).
set -euo pipefail
[[ $# -ge 2 ]] || { sed -n 2,5p "$0"; exit 2; }
stats=$(realpath "$1") reference=$(realpath "$2")
shift 2
operators=("$@")
[[ ${#operators[@]} -gt 0 ]] || operators=(better_operator_1 better_operator_2 worse_operator_1 worse_operator_2)
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/build/ws/devel/setup.bash"
export PATH=/usr/bin:$PATH
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ROS_HOME=$work/ros_home ROS_MASTER_URI=http://localhost:${SYNIL_LIVE_PORT:-11391}
for op in "${operators[@]}"; do
  roscore -p "${ROS_MASTER_URI##*:}" > "$work/roscore.log" 2>&1 &
  core=$!
  sleep 4
  rosrun synil live_monitor --plain > "$work/$op.lines" 2> "$work/$op.err" &
  monitor=$!
  sleep 2
  roslaunch "$root/launch/live_grades.launch" operator:="$op" stats:="$stats" \
    reference:="$reference" > "$work/$op.launch.log" 2>&1
  sleep 2
  kill -INT $monitor; wait $monitor || true
  kill -INT $core; wait $core || true
  echo "$op: $(wc -l < "$work/$op.lines") lines" >&2
done
/usr/bin/python3 - "$work" "${operators[@]}" <<'PY'
import statistics, sys
work, operators = sys.argv[1], sys.argv[2:]
order = ["low", "middle", "high"]
print("| operator | windows | median percentile | median grade | low / middle / high windows | median xi |")
print("|---|---|---|---|---|---|")
for op in operators:
    rows = [dict(kv.split("=", 1) for kv in line.split() if "=" in kv)
            for line in open(f"{work}/{op}.lines")]
    if not rows:
        print(f"| {op} | 0 | - | - | - | - |")
        continue
    rows = [r for r in rows if r["episode"] == rows[-1]["episode"] and r["valid"] == "1"]
    grades = sorted(order.index(r["grade"]) for r in rows)
    counts = " / ".join(str(grades.count(k)) for k in range(3))
    print(f"| {op} | {len(rows)} | {statistics.median(float(r['p']) for r in rows):.1f} | "
          f"{order[grades[len(grades) // 2]]} | {counts} | "
          f"{statistics.median(float(r['xi']) for r in rows):.3f} |")
PY
