#!/usr/bin/python3
"""Writes a small file in D4RL's HDF5 schema with h5py, the way D4RL's datasets are stored
(float32 observations/actions/rewards, bool terminals/timeouts, next_observations), plus the
expectation for synil's import (JSON).

usage: write_d4rl_h5py.py OUT.hdf5 EXPECTED.json
Episodes: lengths 7 (terminal), 5 (timeout), 4 (terminal), then a partial tail of 3 steps
(neither flag), which synil keeps as the last episode.
"""
import json
import sys

import h5py
import numpy as np


def main():
    out, expected_path = sys.argv[1], sys.argv[2]
    rng = np.random.default_rng(7)
    lengths = [7, 5, 4, 3]
    ends = ["terminal", "timeout", "terminal", None]
    n = sum(lengths)
    obs_dim, act_dim = 11, 3  # hopper's sizes
    observations = rng.standard_normal((n, obs_dim)).astype(np.float32)
    next_observations = rng.standard_normal((n, obs_dim)).astype(np.float32)
    actions = rng.uniform(-1, 1, (n, act_dim)).astype(np.float32)
    rewards = rng.uniform(0, 3, n).astype(np.float32)
    terminals = np.zeros(n, dtype=bool)
    timeouts = np.zeros(n, dtype=bool)
    episodes = []
    start = 0
    for length, end in zip(lengths, ends):
        last = start + length - 1
        if end == "terminal":
            terminals[last] = True
        elif end == "timeout":
            timeouts[last] = True
        episodes.append({
            "steps": length,
            "success": end == "terminal",
            "states": observations[start:last + 1].astype(np.float64).tolist(),
            "actions": actions[start:last + 1].astype(np.float64).tolist(),
            "rewards": rewards[start:last + 1].astype(np.float64).tolist(),
            "final_state": next_observations[last].astype(np.float64).tolist(),
        })
        start += length
    with h5py.File(out, "w") as f:
        f.create_dataset("observations", data=observations)
        f.create_dataset("next_observations", data=next_observations)
        f.create_dataset("actions", data=actions)
        f.create_dataset("rewards", data=rewards)
        f.create_dataset("terminals", data=terminals)
        f.create_dataset("timeouts", data=timeouts)
        f.create_dataset("infos/qpos", data=np.zeros((n, 6), dtype=np.float32))  # ignored
        f.attrs["env"] = "hopper-synthetic-v2"
    with open(expected_path, "w") as f:
        json.dump({"state_dim": obs_dim, "action_dim": act_dim, "episodes": episodes}, f)
    print("wrote %s: %d steps, %d episodes" % (out, n, len(episodes)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
