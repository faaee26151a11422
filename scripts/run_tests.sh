#!/usr/bin/env bash
# Builds and runs every gtest and rostest of synil; the verdict comes from catkin_test_results
# (catkin_make run_tests exits 0 even when tests fail). Last line: "N passed, N failed".
# `run_tests.sh unit`: the plain gtests only (no ROS master), the fast tier of `make test-unit`.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ws="$root/build/ws"
export PATH=/usr/bin:$PATH

if ! "$root/scripts/build_workspace.sh"; then
  echo "error: the build failed, no test ran"
  echo "0 passed, 1 failed"
  exit 1
fi
results="$ws/build/test_results"
rm -rf "$results"  # stale results of an earlier run must not count
cd "$ws"
jobs=${SYNIL_JOBS:-$(nproc)}
# Tests are built in parallel but run one at a time (-j1 for run_tests): rostests start masters.
if ! catkin_make tests -j"$jobs" > "$ws/tests_build.log" 2>&1; then
  tail -n 60 "$ws/tests_build.log"
  echo "error: building the tests failed (log: $ws/tests_build.log)"
  echo "0 passed, 1 failed"
  exit 1
fi
target=run_tests
[[ "${1:-}" == "unit" ]] && target=run_tests_synil_gtest
catkin_make "$target" -j1 > "$ws/run_tests.log" 2>&1
grep -E "^\[ *(RUN|OK|FAILED|PASSED|SKIPPED) *\]|Failure|rostest|SUMMARY|^ \* RESULT" "$ws/run_tests.log" \
  | grep -vE "^\[ *(RUN|OK) *\]" | tail -n 200

# Verdict: catkin_test_results' exit status; counts: the test cases in the XML files.
catkin_test_results --all "$results" 2>&1 | grep -vE "^Skipping|^$" | tail -n 30
verdict=${PIPESTATUS[0]}
read -r passed failed skipped < <(/usr/bin/python3 "$root/scripts/count_test_results.py" "$results")
passed=${passed:-0}; failed=${failed:-0}; skipped=${skipped:-0}
if [[ $verdict -ne 0 && $failed -eq 0 ]]; then failed=1; fi  # catkin saw a failure we did not
echo "full log: $ws/run_tests.log"
if [[ $((passed + failed)) -eq 0 ]]; then
  echo "error: no test ran"
  echo "0 passed, 0 failed"
  exit 1
fi
if [[ $skipped -gt 0 ]]; then
  echo "$passed passed, $failed failed, $skipped skipped"
else
  echo "$passed passed, $failed failed"
fi
[[ $failed -eq 0 && $verdict -eq 0 ]]
