#!/usr/bin/env bash
# make fuzz [SECONDS=N] [TARGETS="csv bag ..."]: builds the libFuzzer targets with clang-14 and
# ASan + UBSan in build/fuzz-ws (apart from the ordinary build) and runs each for N seconds
# (default 60), two at a time, from the seeds in test/fuzz/seeds/<target>/ plus the corpus it
# grew before (build/fuzz/corpus/<target>/). An input that crashes a reader is written to
# build/fuzz/artifacts/; fix the reader, then keep the input in test/fuzz/regressions/<target>/
# so test_fuzz_regressions replays it in `make test`.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
targets=${2:-"csv bag hdf5 profile topics"}
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz: SECONDS must be a whole number, got '$seconds'" >&2; exit 2; }
command -v clang++-14 >/dev/null || { echo "fuzz: clang++-14 is missing (apt install clang-14 libfuzzer-14-dev)" >&2; exit 2; }

ws="$root/build/fuzz-ws"
names=()
for t in $targets; do names+=("fuzz_$t"); done
echo "fuzz: building ${names[*]} with clang-14, ASan + UBSan in $ws"
SYNIL_WS="$ws" "$root/scripts/build_workspace.sh" -DSYNIL_FUZZ=ON \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DCATKIN_ENABLE_TESTING=OFF \
  "${names[@]}"

out="$root/build/fuzz"
mkdir -p "$out/artifacts" "$out/logs"
# Leaks count as findings; those inside a library synil calls, each shown by a kept input, are
# listed in test/fuzz/lsan.supp. An impossible allocation returns null, as glibc's malloc does
# outside the sanitizer (libhdf5 asks for petabytes on a damaged header, then handles the null).
# Allocation stacks are unwound the slow way: libhdf5 has no frame pointers, and with the fast
# unwinder a leak inside it shows two frames, too few for a suppression to name the function.
# libhdf5's own reads past its buffers on a damaged file: test/fuzz/asan.supp.
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:allocator_may_return_null=1:fast_unwind_on_malloc=0:suppressions=$root/test/fuzz/asan.supp
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$root/test/fuzz/lsan.supp
run_one() {
  local t=$1
  mkdir -p "$out/corpus/$t"
  "$ws/build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$out/artifacts/$t-" \
    "$out/corpus/$t" "$root/test/fuzz/seeds/$t" > "$out/logs/$t.log" 2>&1
}
pids=() failed=()
for t in $targets; do
  echo "fuzz: $t for ${seconds}s (log: $out/logs/$t.log)"
  run_one "$t" &
  pids+=($!)
  # Two at a time: the machine has two cores.
  if (( ${#pids[@]} >= 2 )); then wait "${pids[0]}" || true; pids=("${pids[@]:1}"); fi
done
wait || true
for t in $targets; do
  log="$out/logs/$t.log"
  runs=$(grep -o "stat::number_of_executed_units: *[0-9]*" "$log" | grep -o "[0-9]*$" || echo "?")
  if grep -qE "ERROR: (AddressSanitizer|libFuzzer|UndefinedBehaviorSanitizer)|runtime error:|SUMMARY: " "$log"; then
    failed+=("$t")
    echo "fuzz: $t FOUND A CRASH after $runs runs: $(grep -m1 -E "ERROR|runtime error" "$log")"
  else
    echo "fuzz: $t clean, $runs runs in ${seconds}s"
  fi
done
echo "artifacts: $out/artifacts"
if (( ${#failed[@]} )); then echo "fuzz: crashes in: ${failed[*]}" >&2; exit 1; fi
