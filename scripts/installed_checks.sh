#!/usr/bin/env bash
# The checks of an installed synil that must run with the checkout and the build tree out of
# sight (scripts/check_install.sh copies this file out of the checkout and runs it inside a
# mount namespace of its own). In that namespace: tmpfs over the checkout and the build tree,
# tmpfs over the prefix's parent directory with the staged prefix bound at the prefix, so the
# tools run from exactly the files that were installed (or unpacked from the .deb), at the path
# they were built for, and nothing else of synil exists.
# Environment: SYNIL_STAGE (staged prefix), SYNIL_PREFIX (e.g. /opt/synil), SYNIL_HIDE (paths to
# hide, colon-separated), SYNIL_CHECK_TMP (scratch directory, with the tiny profiles in it),
# SYNIL_CHECK_D4RL (0: leave out the tiny D4RL pipeline).
# Last line: "N passed, N failed".
set -uo pipefail
shopt -s nullglob
stage=$SYNIL_STAGE
prefix=$SYNIL_PREFIX
tmp=$SYNIL_CHECK_TMP
IFS=: read -r -a hide <<< "$SYNIL_HIDE"
passed=0
failed=0
# shellcheck source=install_check_lib.sh
source "$(dirname "$0")/install_check_lib.sh"

# Hide, then put the staged prefix in place.
for dir in "${hide[@]}"; do
  [[ -d "$dir" ]] && mount -t tmpfs -o size=1m,mode=0755 synil-hidden "$dir"
done
parent=$(dirname "$prefix")
mkdir -p "$parent"
mount -t tmpfs -o mode=0755 synil-prefix "$parent" && mkdir -p "$prefix" &&
  mount --bind "$stage" "$prefix" || {
  echo "install check FAILED: cannot bind $stage at $prefix"
  echo "0 passed, 1 failed"
  exit 1
}
hidden() {
  local dir
  for dir in "${hide[@]}"; do
    [[ -z "$(ls -A "$dir")" ]] || return 1
  done
}
check trees_hidden hidden

# Only the install space: no devel space, no source tree on any ROS path.
in_install() {
  env -i HOME="$tmp" PATH=/usr/bin:/bin ROS_LOG_DIR="$tmp/ros_log" LANG=C.UTF-8 \
    bash -c "source '$prefix/setup.bash' && $1"
}
share="$prefix/share/synil"
check rospack_find in_install "test \"\$(rospack find synil)\" = '$share'"
check package_xml test -f "$share/package.xml" -a ! -L "$share/package.xml"

# Every launch file resolves (roslaunch --nodes also runs its <param command=...>). A required
# argument gets a placeholder value: the check is that the file and its includes resolve.
launch_nodes() {  # launch_nodes FILE: retries with each arg roslaunch says is required
  local args="" out
  for _ in 1 2 3 4 5 6; do
    if out=$(in_install "roslaunch --nodes synil $1 $args" 2>&1); then
      echo "$out"
      return 0
    fi
    local arg
    arg=$(sed -n "s/.*requires the '\([^']*\)' arg to be set.*/\1/p" <<< "$out" | head -n 1)
    [[ -n "$arg" ]] || {
      echo "$out"
      return 1
    }
    args+=" $arg:=placeholder"
  done
  return 1
}
launches=("$share"/launch/*.launch)
check launch_files_present test "${#launches[@]}" -eq "${SYNIL_LAUNCH_COUNT:-0}"
for file in "${launches[@]}"; do
  check "launch_$(basename "$file" .launch)" launch_nodes "$(basename "$file")"
done
# The nodelets: pluginlib finds synil's plugin description in the install space, and the
# libraries it names are installed.
check nodelet_plugins in_install "rospack plugins --attrib=plugin nodelet | grep -qx \"synil $share/nodelet_plugins.xml\" && for l in \$(sed -n 's/.*library path=\"\\([^\"]*\\)\".*/\\1/p' '$share/nodelet_plugins.xml'); do test -f '$prefix/'\$l.so || exit 1; done"
# The Python binding (issue 34): `import synil` from the prefix alone.
check python_import in_install "cd '$tmp' && /usr/bin/python3 -c 'import synil, numpy; assert synil.__file__.startswith(\"$prefix/\"), synil.__file__; assert synil.score(numpy.random.default_rng(0).normal(size=(4, 20, 6)))[\"valid\"].all(); print(synil.__version__)'"
check keyboard_teleop in_install "test -x \"\$(catkin_find --first-only --libexec synil keyboard_teleop.py)\""
# The command of issue 35's report: a tool run through rosrun finds config/ in the prefix.
check rosrun_collect in_install \
  "rosrun synil synil_collect --output '$tmp/collect' --episodes 1 --operators better_operator_1"

# The tiny pipelines end to end from the installed tools (robots' MJCF, plot scripts: share/).
no_hidden_paths() {  # no_hidden_paths DIR: no log names the checkout or the build tree
  local dir
  [[ -d "$1" ]] || return 1
  for dir in "${hide[@]}"; do
    ! grep -rlF "$dir/" "$1" || return 1
  done
}
check tiny_pipeline in_install \
  "'$prefix/lib/synil/synil_pipeline' --profile '$tmp/tiny.yaml' --results '$tmp/results' --run-id tiny"
check no_source_paths no_hidden_paths "$tmp/results/tiny/logs"
[[ "${SYNIL_CHECK_D4RL:-1}" == 1 ]] || {
  echo "$passed passed, $failed failed"
  [[ $failed -eq 0 ]]
  exit
}
check tiny_d4rl_pipeline in_install \
  "'$prefix/lib/synil/synil_pipeline' --profile '$tmp/tiny_d4rl.yaml' --results '$tmp/results' --run-id tiny_d4rl"
check d4rl_no_source_paths no_hidden_paths "$tmp/results/tiny_d4rl/logs"

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
