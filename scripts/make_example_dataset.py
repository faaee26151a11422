#!/usr/bin/env python3
"""Writes synil's built-in example dataset: teleoperated reaches of a 7-joint arm.

Six operators in three tiers (better/okay/worse, two each) each demonstrate EPISODES reaches.
State = 7 joint positions + 7 joint velocities, action = 7 joint velocity commands, 20 Hz.
Skill shows only as motor behaviour: better operators make one minimum-jerk movement with all
joints on one time course; okay operators move in stop-and-go sub-movements with mild tremor;
worse operators add band-limited tremor per joint, hesitations and an overshoot with a corrective
sub-movement. Also one episode where the arm never moves and one too short to score.
The tier is in the episode name for evaluation only; synil_score never reads it.
"""
import argparse
import csv

import numpy as np

JOINTS = 7
RATE_HZ = 20.0


def minimum_jerk(s):
    s = np.clip(s, 0.0, 1.0)
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def band_limited_noise(rng, steps, amplitude, cutoff_hz):
    """White noise through a one-pole low-pass filter: tremor, not sensor noise."""
    alpha = 1.0 - np.exp(-2 * np.pi * cutoff_hz / RATE_HZ)
    white = rng.normal(size=(steps, JOINTS))
    out = np.zeros_like(white)
    for t in range(1, steps):
        out[t] = out[t - 1] + alpha * (white[t] - out[t - 1])
    return amplitude * out / max(out.std(), 1e-12)


def reach(rng, tier):
    start = rng.uniform(-1.0, 1.0, JOINTS)
    goal = start + rng.uniform(-0.8, 0.8, JOINTS)
    if tier == "better":
        steps = int(rng.integers(60, 80))
        path = start + np.outer(minimum_jerk(np.linspace(0, 1, steps)), goal - start)
    else:
        # Sub-movements towards the goal, each joint starting at its own lag (poor coordination),
        # separated by pauses; the worse tier overshoots and corrects.
        pieces, current = [], start.copy()
        targets = [start + f * (goal - start) for f in (0.4, 0.75)]
        if tier == "worse":
            targets.append(goal + rng.uniform(0.15, 0.3, JOINTS) * np.sign(goal - start))
        targets.append(goal)
        for target in targets:
            n = int(rng.integers(30, 45))
            lag = rng.uniform(0.0, 0.35 if tier == "worse" else 0.15, JOINTS)
            s = (np.linspace(0, 1, n)[:, None] - lag) / (1 - lag)
            pieces.append(current + minimum_jerk(s) * (target - current))
            pause = int(rng.integers(4, 10) if tier == "okay" else rng.integers(10, 25))
            pieces.append(np.tile(target, (pause, 1)))
            current = target
        path = np.vstack(pieces)
        steps = len(path)
        tremor = 0.004 if tier == "okay" else 0.012
        path = path + band_limited_noise(rng, steps, tremor, cutoff_hz=3.0)
    velocity = np.gradient(path, 1.0 / RATE_HZ, axis=0)
    command = np.roll(velocity, -1, axis=0)  # the action leads the state by one step
    command[-1] = 0.0
    return np.hstack([path, velocity]), command + 0.002 * rng.normal(size=command.shape)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--output", required=True)
    parser.add_argument("--episodes", type=int, default=5, help="per operator (default 5)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    rows = []
    for tier in ("better", "okay", "worse"):
        for op in (1, 2):
            for e in range(args.episodes):
                states, actions = reach(rng, tier)
                name = f"{tier}_operator_{op}_ep{e}"
                rows += [[name] + list(s) + list(a) for s, a in zip(states, actions)]
    idle = rng.uniform(-1, 1, JOINTS)
    rows += [["idle_ep0"] + list(idle) + [0.0] * JOINTS + [0.0] * JOINTS for _ in range(60)]
    rows += [["short_ep0"] + list(rng.normal(size=2 * JOINTS + JOINTS)) for _ in range(8)]
    with open(args.output, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["episode"] + [f"s_{i}" for i in range(2 * JOINTS)] +
                   [f"a_{i}" for i in range(JOINTS)])
        for row in rows:
            w.writerow([row[0]] + [f"{v:.10g}" for v in row[1:]])
    print(f"wrote {args.output}: {6 * args.episodes + 2} episodes, {len(rows)} steps")


if __name__ == "__main__":
    main()
