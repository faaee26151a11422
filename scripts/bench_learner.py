"""What scripts/bench_iql.py and scripts/bench_sac.py share: the command line, the synil
benchmark's RESULT lines, and the per-thread-count table against PyTorch (each PyTorch
measurement in a fresh interpreter with OpenBLAS's own pool limited as synil limits it)."""
import argparse
import os
import re
import subprocess
import sys


def parse_args(doc, bin_name):
    parser = argparse.ArgumentParser(description=doc,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--synil-bin", help="path of " + bin_name)
    parser.add_argument("--pytorch-only", type=int, metavar="THREADS",
                        help=argparse.SUPPRESS)  # internal: one PyTorch measurement
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--warmup", type=int, default=30)
    args = parser.parse_args()
    if not args.pytorch_only and not args.synil_bin:
        parser.error("--synil-bin is required")
    args.thread_counts = [int(t) for t in args.threads.split(",")]
    return args


def synil_results(args):
    """The synil benchmark's `RESULT name value` lines as a dict."""
    out = subprocess.run([args.synil_bin, "--threads", args.threads, "--steps", str(args.steps),
                          "--warmup", str(args.warmup)], check=True, capture_output=True,
                         text=True).stdout
    return dict((m.group(1), float(m.group(2)))
                for m in re.finditer(r"^RESULT (\S+) (\S+)$", out, re.MULTILINE))


def thread_table(args, results, script):
    """Prints synil's and PyTorch's steps/s per thread count and their ratio; returns both as
    {threads: steps/s}."""
    print(f"{'threads':>7} {'synil steps/s':>14} {'PyTorch steps/s':>16} {'ratio':>6}")
    ours, pytorch = {}, {}
    for n in args.thread_counts:
        ours[n] = results[f"synil_steps_per_s_threads_{n}"]
        # OPENBLAS_NUM_THREADS must be set before torch loads: a fresh interpreter each time.
        env = dict(os.environ, OPENBLAS_NUM_THREADS=str(n), OMP_NUM_THREADS=str(n))
        pytorch[n] = float(subprocess.run(
            [sys.executable, script, "--pytorch-only", str(n), "--steps", str(args.steps),
             "--warmup", str(args.warmup)], check=True, capture_output=True, text=True,
            env=env).stdout.strip().splitlines()[-1])
        print(f"{n:>7} {ours[n]:>14.1f} {pytorch[n]:>16.1f} {ours[n] / pytorch[n]:>6.2f}")
    return ours, pytorch


def floor_line(results, what):
    """Prints the step's FLOPs and the 2-core floor; returns the floor [steps/s]."""
    floor = results["floor_steps_per_s_2_cores"]
    print(f"{what} {results['step_gflop']:.3f} GFLOP; SGEMM "
          f"{results['sgemm_gflops_1_thread']:.1f} GFLOP/s on 1 thread; 2-core floor "
          f"{floor:.1f} steps/s")
    return floor
