# Sourced by the results folders' hand-run scripts (docs/results/*/run.sh): `step`, which makes
# one output of a pipeline command unless it exists, so a run cut short resumes.
# step LOG OUTPUT CMD..: run CMD unless OUTPUT exists, the command line first in LOG; on failure
# print the log's tail and exit 1.
step() {
  local log=$1 output=$2
  shift 2
  [[ -e $output ]] && return 0
  echo "[$(date -u +%H:%M:%S)] ${log##*/}" >&2
  { echo "\$ $*"; "$@"; } >"$log" 2>&1 || { tail -20 "$log" >&2; exit 1; }
}
