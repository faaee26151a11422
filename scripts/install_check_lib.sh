# Sourced by scripts/check_install.sh and scripts/installed_checks.sh (copied beside the latter
# into the check's temporary directory): one named check, counted in $passed / $failed, its
# output in $tmp/NAME.log and its tail shown when it fails.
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
