#!/usr/bin/env python3
"""Synergy scorer benchmark: synil's batch and streaming scorers against a NumPy reference.

For each (H, N) the same random windows are scored by synil_bench_synergy and by a batched NumPy
implementation of docs/method.md §4 (covariance by matmul, numpy.linalg.eigvalsh on the stack),
in this one command; the two score sums are compared and the throughput ratio printed.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

ETA = 0.05
DEGENERATE_MEAN_VARIANCE = 1e-12


def numpy_scores(windows):
    """Batched reference: windows (W, H, N) -> scores (W,)."""
    h = windows.shape[1]
    centred = windows - windows.mean(axis=1, keepdims=True)
    cov = np.matmul(centred.transpose(0, 2, 1), centred) / h
    lam = np.linalg.eigvalsh(cov)[:, ::-1].clip(min=0.0)
    r2 = np.cumsum(lam, axis=1) / lam.sum(axis=1, keepdims=True)
    zeta = r2.mean(axis=1)
    variances = np.einsum("whn,whn->wn", centred, centred) / h
    sigma = np.sqrt(variances).mean(axis=1)
    valid = variances.mean(axis=1) > DEGENERATE_MEAN_VARIANCE
    return np.where(valid, np.log(zeta) + ETA * np.log(sigma), 0.0)


def time_numpy(windows, min_seconds):
    scored, start = 0, time.perf_counter()
    while True:
        scores = numpy_scores(windows)
        scored += len(windows)
        elapsed = time.perf_counter() - start
        if elapsed >= min_seconds:
            return scored / elapsed, float(scores.sum())


def run_json(command, env=None):
    out = subprocess.run(command, check=True, capture_output=True, text=True, env=env).stdout
    return json.loads(out.strip().splitlines()[-1])


def numpy_worker(path, h, n, min_seconds):
    """Runs in its own process, so that OPENBLAS_NUM_THREADS takes effect before numpy loads."""
    windows = np.fromfile(path, dtype="<f8").reshape(-1, h, n)
    rate, total = time_numpy(windows, min_seconds)
    print(json.dumps({"windows_per_s": rate, "score_sum": total}))


def time_numpy_both(path, h, n, min_seconds):
    """NumPy with OpenBLAS's default threads and with one thread (faster for small matrices on
    2 cores); the faster of the two is the reference."""
    command = [sys.executable, __file__, "--numpy-worker", path, str(h), str(n), str(min_seconds)]
    default = run_json(command)
    single = run_json(command, env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
    return default, single


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--bench-bin", help="path of synil_bench_synergy")
    parser.add_argument("--numpy-worker", nargs=4, metavar=("FILE", "H", "N", "SECONDS"),
                        help=argparse.SUPPRESS)
    parser.add_argument("--windows", type=int, default=4000)
    parser.add_argument("--min-seconds", type=float, default=2.0)
    args = parser.parse_args()
    if args.numpy_worker:
        path, h, n, seconds = args.numpy_worker
        return numpy_worker(path, int(h), int(n), float(seconds))
    if not args.bench_bin:
        parser.error("--bench-bin is required")

    rng = np.random.default_rng(0)
    print("synergy scorer: windows/s, synil (one thread) vs NumPy batched eigvalsh, same windows")
    print("(numpy: OpenBLAS default threads / one thread; the ratio is against the faster)")
    print(f"{'H':>5} {'N':>4} {'path':>11} {'synil':>10} {'numpy':>10} {'numpy-1t':>10} "
          f"{'ratio':>7}  agree")
    with tempfile.TemporaryDirectory() as tmp:
        for h, n in ((20, 30), (200, 23)):
            windows = args.windows if h == 20 else max(args.windows // 4, 1)
            latent = rng.normal(size=(windows, h, 3))
            data = latent @ rng.normal(size=(3, n)) + 0.3 * rng.normal(size=(windows, h, n))
            path = os.path.join(tmp, f"windows_{h}_{n}.f64")
            np.ascontiguousarray(data, dtype="<f8").tofile(path)
            synil = run_json([args.bench_bin, "--horizon", str(h), "--dims", str(n),
                              "--windows-file", path, "--min-seconds", str(args.min_seconds)])
            default, single = time_numpy_both(path, h, n, args.min_seconds)
            numpy_rate = max(default["windows_per_s"], single["windows_per_s"])
            numpy_sum = single["score_sum"]
            agree = abs(synil["score_sum"] - numpy_sum) <= 1e-9 * abs(numpy_sum)
            print(f"{h:>5} {n:>4} {synil['path']:>11} {synil['windows_per_s']:>10.0f} "
                  f"{default['windows_per_s']:>10.0f} {single['windows_per_s']:>10.0f} "
                  f"{synil['windows_per_s'] / numpy_rate:>6.1f}x  {'yes' if agree else 'NO'}")
            if not agree:
                raise SystemExit(f"score sums differ: synil {synil['score_sum']!r}, "
                                 f"numpy {numpy_sum!r}")
    print("\nstreaming scorer, stride 1 (one window scored per sample):")
    print(f"{'H':>5} {'N':>4} {'samples/s':>12} {'us/sample':>10} {'core at 1 kHz':>14}")
    for h, n in ((20, 30), (200, 30)):
        s = run_json([args.bench_bin, "--streaming", "--horizon", str(h), "--dims", str(n),
                      "--stride", "1", "--samples", "100000"])
        print(f"{h:>5} {n:>4} {s['samples_per_s']:>12.0f} {s['us_per_sample']:>10.2f} "
              f"{100 * s['core_share_at_1kHz']:>13.2f}%")


if __name__ == "__main__":
    main()
