#!/usr/bin/env python3
"""Two trainings side by side against one alone (issue #48, item 2): does each of two parallel
learner processes get one core, without oversubscribing them?

Runs a learner benchmark (synil_bench_iql, synil_bench_sac) at --threads 1, so under the
threading policy (applyComputeThreads: torch, OpenMP and OpenBLAS at one thread each), alone and
as two copies started together, --reps times each, alternately (alone first on odd reps, the
pair first on even ones), so both see the same load. No thread variables are set in the
environment: the binaries' own policy is what is measured.

Per run it prints the timed update rate (RESULT synil_steps_per_s_threads_1), the process's CPU
time over the wall time of that timed loop (RESULT cpu_per_wall_iql_threads_1 or
cpu_per_wall_sac_threads_1; over the whole process if the binary does not print it; above 1.0
the process kept more than one core busy), the
rate per core it used (rate / (CPU / wall): steps per CPU-second, what a fork/join pool spinning
on a busy core would lower) and the most threads it had (sampled from /proc, with their names).
Then the median over the reps of
  pair / alone: each pair member's rate over the alone rate of the same rep;
  pair total / alone: both members' rates summed, over the alone rate;
  per core, pair / alone: the same for the rate per core used.
On an idle 2-core machine, one core each means pair / alone near 1 and pair total / alone near 2;
oversubscription (pools of several threads competing for the two cores) shows as CPU / wall
above 1 and a rate per core below the alone run's. On a machine other processes load, the
scheduler decides the shares: Linux's autogroup gives one session (this script and both its
children) one share, so the pair splits what one alone gets and pair total / alone reads ~1
there; the rate per core is what still compares. The load average before and after is printed.

  scripts/bench_side_by_side.py --bench build/ws/devel/lib/synil/synil_bench_iql --reps 3 \\
      -- --steps 150 --warmup 20 --no-parallel
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import time


def thread_names(pid):
    names = []
    try:
        for task in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{task}/comm") as comm:
                names.append(comm.read().strip())
    except OSError:  # the process (or a thread) just ended
        pass
    return sorted(names)


def run_together(command, copies):
    """Starts `copies` processes of `command` at once; per process its rate, CPU / wall and
    most threads seen."""
    started = time.monotonic()
    procs = [subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(copies)]
    threads = {p.pid: [] for p in procs}
    outcome = {}

    def fail(message):
        for other in procs:  # the copies this call started, not yet reaped
            if other.pid not in outcome and other.poll() is None:
                other.kill()
        sys.exit(message)

    while len(outcome) < copies:
        for p in procs:
            if p.pid in outcome:
                continue
            names = thread_names(p.pid)
            if len(names) > len(threads[p.pid]):
                threads[p.pid] = names
            pid, status, usage = os.wait4(p.pid, os.WNOHANG)
            if pid == 0:
                continue
            wall = time.monotonic() - started
            out, err = p.stdout.read(), p.stderr.read()
            if os.waitstatus_to_exitcode(status) != 0:
                outcome[p.pid] = None
                fail(f"error: {' '.join(command)} failed:\n{err}")
            rate = re.search(r"^RESULT synil_steps_per_s_threads_1 (\S+)$", out, re.MULTILINE)
            if rate is None:
                outcome[p.pid] = None
                fail(f"error: {command[0]} printed no 'RESULT synil_steps_per_s_threads_1'")
            timed = re.search(r"^RESULT cpu_per_wall_(?:iql|sac)_threads_1 (\S+)$", out,
                              re.MULTILINE)
            cpu = float(timed.group(1)) if timed else (usage.ru_utime + usage.ru_stime) / wall
            outcome[p.pid] = (float(rate.group(1)), cpu, threads[p.pid])
        time.sleep(0.1)
    return [outcome[p.pid] for p in procs]


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bench", required=True,
                        help="the learner benchmark binary (synil_bench_iql or synil_bench_sac)")
    parser.add_argument("--reps", type=int, default=3, help="alone and pair runs each (default 3)")
    parser.add_argument("extra", nargs="*",
                        help="further arguments for the binary (after --), e.g. --steps 150")
    args = parser.parse_args()
    if args.reps < 1:
        parser.error("--reps must be >= 1")
    if not os.access(args.bench, os.X_OK):
        parser.error(f"--bench {args.bench}: not an executable file")
    command = [args.bench, "--threads", "1"] + args.extra
    load_before = os.getloadavg()[0]
    alone, pairs = [], []
    print(f"{'run':<12} {'steps/s':>9} {'CPU/wall':>9} {'per core':>9} {'threads':>8}  names")
    for rep in range(args.reps):
        for copies in (1, 2) if rep % 2 == 0 else (2, 1):
            result = run_together(command, copies)
            (alone if copies == 1 else pairs).append(result)
            for i, (rate, cpu, threads) in enumerate(result):
                name = f"{'alone' if copies == 1 else 'pair ' + 'ab'[i]} {rep + 1}"
                print(f"{name:<12} {rate:>9.1f} {cpu:>9.2f} {rate / cpu:>9.1f} {len(threads):>8}  "
                      f"{','.join(threads)}", flush=True)
    load_after = os.getloadavg()[0]
    each = [member[0] / a[0][0] for a, pair in zip(alone, pairs) for member in pair]
    total = [sum(m[0] for m in pair) / a[0][0] for a, pair in zip(alone, pairs)]
    per_core = [(m[0] / m[1]) / (a[0][0] / a[0][1]) for a, pair in zip(alone, pairs)
                for m in pair]
    cpu = [m[1] for run in alone + pairs for m in run]
    print(f"{os.path.basename(args.bench)} at --threads 1, {args.reps} rep(s) "
          f"(load average {load_before:.1f} before, {load_after:.1f} after, "
          f"{os.cpu_count()} CPUs)")
    print(f"pair / alone (each member):  median {statistics.median(each):.3f}, "
          f"range {min(each):.3f}..{max(each):.3f}  (one core each, idle machine: ~1)")
    print(f"pair total / alone:          median {statistics.median(total):.3f}, "
          f"range {min(total):.3f}..{max(total):.3f}  (idle machine: ~2)")
    print(f"per core, pair / alone:      median {statistics.median(per_core):.3f}, "
          f"range {min(per_core):.3f}..{max(per_core):.3f}  (no oversubscription: ~1)")
    print(f"CPU / wall of any process:   max {max(cpu):.2f}  (one core or less: <= 1)")
    print(f"RESULT side_by_side_each_over_alone {statistics.median(each):.4f}")
    print(f"RESULT side_by_side_total_over_alone {statistics.median(total):.4f}")
    print(f"RESULT side_by_side_per_core_each_over_alone {statistics.median(per_core):.4f}")
    print(f"RESULT side_by_side_max_cpu_over_wall {max(cpu):.4f}")


if __name__ == "__main__":
    main()
