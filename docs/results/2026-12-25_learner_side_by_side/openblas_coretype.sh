#!/bin/bash
# The learner benches with OpenBLAS's detected core (Haswell on this Zen 4 VM) and with
# OPENBLAS_CORETYPE=SKYLAKEX (its AVX-512 kernels), alternately.
# Run from the repository root after a build; prints per run: rep, core type, learner, then
# the timed loop's CPU per wall, steps/s, the 1-thread SGEMM rate, and the weights' digest.
set -euo pipefail
B=build/ws/devel/lib/synil
for rep in 1 2 3; do
  for mode in default skylakex; do
    if [ $mode = skylakex ]; then export OPENBLAS_CORETYPE=SKYLAKEX; else unset OPENBLAS_CORETYPE; fi
    for bench in iql sac; do
      extra=""; [ $bench = iql ] && extra="--no-parallel"
      out=$(nice -n 10 $B/synil_bench_$bench --threads 1 --steps 100 --warmup 10 $extra)
      echo "$rep $mode $bench $(echo "$out" | grep -E '^RESULT (synil_steps_per_s_threads_1|sgemm_gflops_1_thread|cpu_per_wall_(iql|sac)_threads_1) ' | awk '{printf "%s=%s ", $2, $3}') $(echo "$out" | grep -E '^DIGEST (iql|sac)_threads_1' | awk '{print $3}')"
    done
  done
done
