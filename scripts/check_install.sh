#!/usr/bin/env bash
# The install space on its own: `catkin_make install` (into build/ws/install), then, in an
# environment that knows only the install space, rospack finds the package there, the launch
# files resolve, and the tiny pipeline (collect, score, reward, train, evaluate, report, plots)
# runs from the installed tools, scripts and config. No stage may read the source tree.
# Last line: "N passed, N failed" (one check each).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ws="$root/build/ws"
export PATH=/usr/bin:$PATH
passed=0
failed=0
check() {  # check NAME COMMAND...
  local name=$1
  shift
  if "$@" > "$tmp/$name.log" 2>&1; then
    passed=$((passed + 1))
    echo "install check ok: $name"
  else
    failed=$((failed + 1))
    echo "install check FAILED: $name (log tail below)"
    tail -n 15 "$tmp/$name.log"
  fi
}
tmp=$(mktemp -d /tmp/synil_install_check_XXXXXX)
trap 'rm -rf "$tmp"' EXIT

cd "$ws" || exit 1
if ! catkin_make install -j"${SYNIL_JOBS:-$(nproc)}" > "$tmp/install.log" 2>&1; then
  tail -n 40 "$tmp/install.log"
  echo "error: catkin_make install failed"
  echo "0 passed, 1 failed"
  exit 1
fi
prefix="$ws/install"

# Only the install space: no devel space, no source tree on any ROS path.
in_install() {
  env -i HOME="$tmp" PATH=/usr/bin:/bin ROS_LOG_DIR="$tmp/ros_log" LANG=C.UTF-8 \
    bash -c "source '$prefix/setup.bash' && $1"
}
check rospack_find in_install "test \"\$(rospack find synil)\" = '$prefix/share/synil'"
check package_xml test -f "$prefix/share/synil/package.xml"
for launch in sim collect_mh record score_live demo "policy policy:=p.pt" \
  "reward_service reward_model:=r.pt" state_action_pairing; do
  read -r name args <<< "$launch"
  check "launch_$name" in_install "roslaunch --nodes synil $name.launch $args"
done
# The nodelets: pluginlib finds synil's plugin description in the install space, and the library
# it names is installed.
check nodelet_plugins in_install "rospack plugins --attrib=plugin nodelet | grep -qx \"synil $prefix/share/synil/nodelet_plugins.xml\" && test -f '$prefix/lib/libsynil_nodelets.so'"
check keyboard_teleop in_install "test -x \"\$(catkin_find --first-only --libexec synil keyboard_teleop.py)\""
profile="$tmp/tiny.yaml"
cp "$root/test/data/tiny_pipeline.yaml" "$profile"
check tiny_pipeline in_install \
  "'$prefix/lib/synil/synil_pipeline' --profile '$profile' --results '$tmp/results' --run-id tiny"
# Every stage's command (the first line of its log) ran installed tools and scripts only.
check no_source_paths bash -c "! grep -l '$root/\\(config\\|scripts\\|build/ws/devel\\)' '$tmp'/results/tiny/logs/*"
# The D4RL pipeline from the install space too (robots' MJCF and the plot script from share/).
cp "$root/test/data/tiny_d4rl.yaml" "$tmp/tiny_d4rl.yaml"
check tiny_d4rl_pipeline in_install \
  "'$prefix/lib/synil/synil_pipeline' --profile '$tmp/tiny_d4rl.yaml' --results '$tmp/results' --run-id tiny_d4rl"
check d4rl_no_source_paths bash -c "! grep -l '$root/\\(config\\|scripts\\|build/ws/devel\\)' '$tmp'/results/tiny_d4rl/logs/*"

# --- Python binding (issue 34): `import synil` from the install space alone ---
check python_import in_install "cd '$tmp' && /usr/bin/python3 -c 'import synil, numpy; assert synil.__file__.startswith(\"$prefix/\"), synil.__file__; assert synil.score(numpy.random.default_rng(0).normal(size=(4, 20, 6)))[\"valid\"].all(); print(synil.__version__)'"
# --- end Python binding ---

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
