#!/usr/bin/env bash
# The ROS figures of `make bench`, each launch in its own private graph (private_graph.sh):
# scoring-node latency at 100 Hz x 30 dims, stride 1, with the client in a separate process and
# with both as nodelets in one manager; and the reward service for 10 000 transitions, with a
# reward model of the quick profile's size (hidden 256) trained for a few epochs on 2 demos.
# Usage: scripts/bench_ros.sh BIN_DIR [SECONDS]   (SECONDS per latency run, default 20)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$1
seconds=${2:-20}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export ROS_HOME="$tmp/ros_home" ROS_LOG_DIR="$tmp/ros_log"
port=$((21000 + RANDOM % 2000))

# roslaunch's own chatter goes to the log; the benchmark clients' result lines to stdout.
launch() {
  local log=$1
  shift
  if ! "$root/scripts/private_graph.sh" "$port" roslaunch -p "$port" synil "$@" > "$log" 2>&1; then
    echo "bench_ros: roslaunch $* failed; its last lines:" >&2
    tail -n 20 "$log" >&2
    return 1
  fi
}

echo "scoring node latency, 100 Hz x 30 dims, stride 1, ${seconds} s per configuration:"
launch "$tmp/remote.log" bench_scoring_latency.launch seconds:="$seconds"
grep -ao "scoring latency (.*" "$tmp/remote.log" || true
launch "$tmp/nodelet.log" bench_scoring_latency_nodelet.launch seconds:="$seconds"
grep -ao "scoring latency (.*" "$tmp/nodelet.log" || true
echo

sed -e 's/^\(  epochs:\).*/\1 3/' "$root/config/quick.yaml" > "$tmp/reward.yaml"
"$bin/synil_collect" --output "$tmp/demos" --operators better_operator_1 --episodes 2 \
  > "$tmp/collect.log" 2>&1
"$bin/synil_train_reward" --input "$tmp/demos" --config "$tmp/reward.yaml" --seed 0 --quiet \
  --out "$tmp/reward.pt" > "$tmp/train.log" 2>&1
launch "$tmp/reward.log" bench_reward_service.launch reward_model:="$tmp/reward.pt"
sed -n '/^reward service/,/largest relative/p' "$tmp/reward.log" | grep -av $'\e\\]2;' || true
