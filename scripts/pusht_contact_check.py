#!/usr/bin/env python3
"""Which reading of Push-T's block pose is the physical one (docs/real_human.md): the pointer
(radius 15 px) can touch the T but not enter it, so under the right reading its distance to the
T is rarely below 14 px and often 14-17 px (contact). Also prints where the demos end.

usage: pusht_contact_check.py data/real_human/pusht_human/pusht-human.hdf5
"""
import sys

import h5py
import numpy as np

RECTS = [(-60, 60, 0, 30), (-15, 15, 30, 120)]  # add_tee's bar and stem, body axes [px]
COG = np.array([0.0, 45.0])  # the mean of the two shapes' centres of gravity


def dist_to_t(local):
    d = np.full(len(local), np.inf)
    for x0, x1, y0, y1 in RECTS:
        dx = np.maximum(np.maximum(x0 - local[:, 0], local[:, 0] - x1), 0)
        dy = np.maximum(np.maximum(y0 - local[:, 1], local[:, 1] - y1), 0)
        d = np.minimum(d, np.hypot(dx, dy))
    return d


def rotate(th, v):
    return np.stack([np.cos(th) * v[0] - np.sin(th) * v[1], np.sin(th) * v[0] + np.cos(th) * v[1]], 1)


def main():
    f = h5py.File(sys.argv[1], "r")
    demos = sorted(f["data"].keys(), key=lambda k: int(k.split("_")[1]))
    agent = np.concatenate([f[f"data/{d}/obs/agent_pos"][:] for d in demos])
    block = np.concatenate([f[f"data/{d}/obs/block_pose"][:] for d in demos])
    th = block[:, 2]
    readings = {
        "origin at (x, y)": block[:, :2],
        "origin at (x, y) + c - R c (add_tee's order)": block[:, :2] + COG - rotate(th, COG),
        "centre of gravity at (x, y)": block[:, :2] - rotate(th, COG),
    }
    for name, origin in readings.items():
        rel = agent - origin
        local = np.stack([np.cos(th) * rel[:, 0] + np.sin(th) * rel[:, 1],
                          -np.sin(th) * rel[:, 0] + np.cos(th) * rel[:, 1]], 1)
        d = dist_to_t(local)
        print(f"{name:48s} closer than 14 px: {np.mean(d < 14):.3f}  "
              f"at 14-17 px (contact): {np.mean((d >= 14) & (d < 17)):.3f}")
    end = np.array([f[f"data/{d}/obs/block_pose"][-1] for d in demos])
    print("end pose median x, y: %.2f %.2f (std %.2f %.2f); angle mod 2 pi median %.4f" % (
        np.median(end[:, 0]), np.median(end[:, 1]), end[:, 0].std(), end[:, 1].std(),
        np.median(np.mod(end[:, 2], 2 * np.pi))))


if __name__ == "__main__":
    main()
