#!/usr/bin/env python3
"""Python binding benchmark: windows/s through synil.score against the C++ benchmark tool
(synil_bench_synergy) on the same windows, in this one command, and what a call costs on top of
the scoring itself, for a single window and for a batch of 10 000.

The windows (float64, C-contiguous, so the binding scores them in place) are written to a file
the tool reads; both score them with the same batch scorer at the same thread count, and the
score sums must agree. Overhead per call = the call's time minus the tool's time for as many
windows at its measured rate; the empty call (no window) is the fixed cost of crossing into C++.
"""
import argparse
import json
import os
import subprocess
import tempfile
import time

import numpy as np

import synil


def run_json(command):
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def binding_rate(windows, threads, min_seconds):
    synil.score(windows, threads=threads)  # the scorer (and its thread pool) is built once
    scored, start = 0, time.perf_counter()
    while True:
        result = synil.score(windows, threads=threads)
        scored += len(windows)
        elapsed = time.perf_counter() - start
        if elapsed >= min_seconds:
            return scored / elapsed, float(np.nansum(np.where(result["valid"], result["score"], 0)))


def seconds_per_call(windows, threads, min_seconds):
    synil.score(windows, threads=threads)
    calls, start = 0, time.perf_counter()
    while True:
        synil.score(windows, threads=threads)
        calls += 1
        elapsed = time.perf_counter() - start
        if elapsed >= min_seconds:
            return elapsed / calls


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--bench-bin", required=True, help="path of synil_bench_synergy")
    parser.add_argument("--windows", type=int, default=10000)
    parser.add_argument("--min-seconds", type=float, default=2.0)
    args = parser.parse_args()
    print(time.strftime("Python binding benchmark, %Y-%m-%d %H:%M UTC", time.gmtime()),
          f"(synil {synil.__version__}, {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.1f} at the start)")
    rng = np.random.default_rng(0)
    print("\nwindows/s on the same windows: synil.score vs the C++ tool (synil_bench_synergy)")
    print(f"{'H':>5} {'N':>4} {'threads':>7} {'C++ tool':>10} {'binding':>10} {'binding/C++':>12}"
          "  agree")
    per_window = {}
    with tempfile.TemporaryDirectory() as tmp:
        for h, n in ((20, 30), (200, 23)):
            count = args.windows if h == 20 else max(args.windows // 10, 1)
            latent = rng.normal(size=(count, h, 3))
            windows = latent @ rng.normal(size=(3, n)) + 0.3 * rng.normal(size=(count, h, n))
            windows = np.ascontiguousarray(windows, dtype="<f8")
            path = os.path.join(tmp, f"windows_{h}_{n}.f64")
            windows.tofile(path)
            for threads in (1, 2):
                tool = run_json([args.bench_bin, "--horizon", str(h), "--dims", str(n),
                                 "--windows-file", path, "--threads", str(threads),
                                 "--min-seconds", str(args.min_seconds)])
                rate, total = binding_rate(windows, threads, args.min_seconds)
                agree = abs(total - tool["score_sum"]) <= 1e-9 * abs(tool["score_sum"])
                print(f"{h:>5} {n:>4} {threads:>7} {tool['windows_per_s']:>10.0f} {rate:>10.0f} "
                      f"{rate / tool['windows_per_s']:>11.2f}x  {'yes' if agree else 'NO'}")
                if not agree:
                    raise SystemExit(f"score sums differ: binding {total!r}, tool "
                                     f"{tool['score_sum']!r}")
                per_window[(h, n, threads, count)] = 1.0 / tool["windows_per_s"]
            if h == 20:
                batch = windows
                # The tool on the single first window too: a lone window still fills a SIMD lane
                # group, so its C++ cost is not 1/rate of a large batch.
                single = os.path.join(tmp, "one_window.f64")
                windows[:1].tofile(single)
                for threads in (1, 2):
                    tool = run_json([args.bench_bin, "--horizon", str(h), "--dims", str(n),
                                     "--windows-file", single, "--threads", str(threads),
                                     "--min-seconds", str(args.min_seconds / 2)])
                    per_window[(h, n, threads, 1)] = 1.0 / tool["windows_per_s"]

    h, n = 20, 30
    print(f"\noverhead per call (H {h}, N {n}): the call's time minus the C++ tool's time per call "
          "of as many windows")
    print(f"{'call':>22} {'threads':>7} {'us/call':>10} {'C++ part us':>12} {'overhead us':>12} "
          f"{'overhead %':>11}")
    for label, windows in (("empty (0 windows)", batch[:0]), ("1 window", batch[:1]),
                           (f"batch of {len(batch)}", batch)):
        for threads in (1, 2):
            call = seconds_per_call(windows, threads, args.min_seconds / 2)
            cpp = len(windows) * per_window[(h, n, threads, len(windows))] if len(windows) else 0.0
            overhead = call - cpp
            print(f"{label:>22} {threads:>7} {call * 1e6:>10.2f} {cpp * 1e6:>12.2f} "
                  f"{overhead * 1e6:>12.2f} {100 * overhead / call:>10.1f}%")


if __name__ == "__main__":
    main()
