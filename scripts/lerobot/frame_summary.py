#!/usr/bin/env python3
"""A LeRobot dataset's frame numbering and time stamps, checked apart from synil_doctor, and its
exactly repeated rows, which no doctor rule counts; from the converter's output
(lerobot_to_synil.mjs).

usage: frame_summary.py CONVERTED_DIR    (demonstrations.csv, steps.csv, dataset.json)

Prints one markdown table: per check, how many episodes and frames it concerns. Checks:
frame_index not 0..T-1 in order; a time-stamp step other than 1/fps (beyond float32 rounding);
consecutive frames whose whole state row, whole action row, or both repeat exactly; the longest
such run of repeated states.
"""
import csv
import json
import sys


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    root = argv[0]
    with open(f"{root}/dataset.json") as f:
        summary = json.load(f)
    period = 1.0 / summary["fps"]
    state_dim = len(summary["state_names"])
    episodes = {}
    with open(f"{root}/demonstrations.csv", newline="") as f:
        reader = csv.reader(f)
        next(reader)
        for row in reader:
            episodes.setdefault(row[0], []).append((tuple(row[1:1 + state_dim]), tuple(row[1 + state_dim:])))
    frames = {}
    with open(f"{root}/steps.csv", newline="") as f:
        for row in csv.DictReader(f):
            frames.setdefault(row["episode"], []).append((int(row["frame_index"]), float(row["timestamp"])))

    counts = {k: [0, 0] for k in ("frame_index not 0..T-1", "time step not 1/fps",
                                  "state row repeats the previous", "action row repeats the previous",
                                  "state and action both repeat")}
    longest = (0, None)
    for name, rows in episodes.items():
        numbered = frames[name]
        bad = sum(1 for t, (i, _) in enumerate(numbered) if i != t)
        # float32 stamps: 1/fps steps differ from the exact period by a few ulps of the stamp.
        off = sum(1 for (_, a), (_, b) in zip(numbered, numbered[1:]) if abs((b - a) - period) > 1e-4)
        same_s = [rows[t][0] == rows[t - 1][0] for t in range(1, len(rows))]
        same_a = [rows[t][1] == rows[t - 1][1] for t in range(1, len(rows))]
        both = [s and a for s, a in zip(same_s, same_a)]
        for key, n in (("frame_index not 0..T-1", bad), ("time step not 1/fps", off),
                       ("state row repeats the previous", sum(same_s)),
                       ("action row repeats the previous", sum(same_a)),
                       ("state and action both repeat", sum(both))):
            counts[key][0] += n > 0
            counts[key][1] += n
        run = best = 0
        for s in same_s:
            run = run + 1 if s else 0
            best = max(best, run)
        if best > longest[0]:
            longest = (best, name)
    total = sum(len(r) for r in episodes.values())
    print(f"{len(episodes)} episodes, {total} frames, fps {summary['fps']}\n")
    print("| check | episodes | frames |")
    print("|---|---|---|")
    for key, (eps, n) in counts.items():
        print(f"| {key} | {eps} | {n} |")
    print(f"\nlongest run of repeated state rows: {longest[0]} frames"
          + (f" (episode {longest[1]})" if longest[1] is not None else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
