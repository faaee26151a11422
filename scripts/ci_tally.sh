# Sourced by .ci/run (and its test): the CI verdict, step by step. Each step prints a last line
# "N passed, N failed" (optionally ", N skipped"); tally adds it to the totals, and does not
# believe a step that contradicts itself:
# - a step that exits non-zero with no failure counted adds one named failure;
# - a step that prints no count line, or counts nothing at all, adds one named failure;
# - skipped cases are counted and listed as skipped, never as passed.
# ci_verdict prints the skips and the last line "N passed, N failed"; its status is non-zero on
# any failure or when nothing passed.

ci_passed=0
ci_failed=0
ci_skipped=0
ci_problems=()

# tally NAME COMMAND...: runs COMMAND (its output shown as it runs) and counts its last line.
tally() {
  local name=$1
  shift
  local log status line p f s
  log=$(mktemp)
  "$@" 2>&1 | tee "$log"
  status=${PIPESTATUS[0]}
  line=$(grep -E '^[0-9]+ passed, [0-9]+ failed' "$log" | tail -n 1)
  rm -f "$log"
  if [[ -z $line ]]; then
    ci_failed=$((ci_failed + 1))
    ci_problems+=("$name printed no 'N passed, N failed' line (exit status $status)")
    return
  fi
  read -r p f s < <(sed -E 's/^([0-9]+) passed, ([0-9]+) failed(, ([0-9]+) skipped)?.*/\1 \2 \4/' \
    <<< "$line")
  s=${s:-0}
  if [[ $status -ne 0 && $f -eq 0 ]]; then
    f=1
    ci_problems+=("$name exited with status $status but counted no failure")
  fi
  if [[ $((p + f)) -eq 0 ]]; then
    f=1
    ci_problems+=("$name ran no test")
  fi
  ci_passed=$((ci_passed + p))
  ci_failed=$((ci_failed + f))
  ci_skipped=$((ci_skipped + s))
}

# check NAME COMMAND...: a step that is one check; it passes when COMMAND exits 0.
check() {
  local name=$1
  shift
  if "$@"; then
    ci_passed=$((ci_passed + 1))
    echo "$name ok"
  else
    ci_failed=$((ci_failed + 1))
    ci_problems+=("$name failed")
  fi
}

# check_format [FILE...]: every file as .clang-format says; the formatter must be there
# (CLANG_FORMAT names it, default clang-format): a missing formatter is a failure, not a pass.
check_format() {
  local formatter=${CLANG_FORMAT:-clang-format}
  if [[ $# -eq 0 ]]; then
    echo "clang-format check FAILED: no file to check"
    return 1
  fi
  if ! command -v "$formatter" > /dev/null 2>&1; then
    echo "clang-format check FAILED: $formatter is not installed (scripts/install_deps.sh installs it)"
    return 1
  fi
  local out
  if ! out=$("$formatter" --dry-run "$@" 2>&1); then
    [[ -n $out ]] && echo "$out" | head -n 20
    echo "clang-format check FAILED: $formatter --dry-run exited non-zero"
    return 1
  fi
  local lines
  lines=$(grep -c 'warning:' <<< "$out")
  if [[ $lines -ne 0 ]]; then
    grep 'warning:' <<< "$out" | head -n 20
    echo "clang-format check FAILED: $lines lines differ ($formatter --dry-run)"
    return 1
  fi
}

ci_verdict() {
  local problem
  for problem in "${ci_problems[@]}"; do
    echo "ci: FAILED: $problem"
  done
  [[ $ci_skipped -gt 0 ]] && echo "ci: $ci_skipped skipped (not counted as passed; listed above as SKIPPED)"
  echo "$ci_passed passed, $ci_failed failed"
  [[ $ci_failed -eq 0 && $ci_passed -gt 0 ]]
}
