#!/usr/bin/python3
"""Reads a robomimic-layout HDF5 file written by synil with h5py (Debian's python3-h5py) and checks
it against an expectation written by the C++ test (JSON: every array, attribute and filter key).

usage: check_robomimic_h5py.py FILE.hdf5 EXPECTED.json
exit 0 if h5py finds exactly the expected content, 1 otherwise (the mismatches are printed).
"""
import json
import sys

import h5py
import numpy as np


def main():
    path, expected_path = sys.argv[1], sys.argv[2]
    with open(expected_path) as f:
        expected = json.load(f)
    errors = []

    def check(cond, what):
        if not cond:
            errors.append(what)

    with h5py.File(path, "r") as f:
        data = f["data"]
        check(int(data.attrs["total"]) == expected["total"], "data.attrs['total']")
        env = json.loads(data.attrs["env_args"])
        check(env.get("env_name") == expected["env_name"], "env_args env_name: %r" % env)
        demos = sorted(data.keys(), key=lambda d: int(d[5:]))
        check(demos == sorted(expected["demos"].keys(), key=lambda d: int(d[5:])),
              "demo names: %r" % demos)
        for name, exp in expected["demos"].items():
            g = data[name]
            check(int(g.attrs["num_samples"]) == exp["num_samples"], name + " num_samples")
            for key, values in exp["obs"].items():
                arr = g["obs"][key]
                check(arr.dtype == np.float64, "%s/obs/%s dtype %s" % (name, key, arr.dtype))
                check(np.array_equal(arr[()], np.array(values, dtype=np.float64)),
                      "%s/obs/%s values" % (name, key))
                check(g["next_obs"][key].shape == arr.shape, "%s/next_obs/%s shape" % (name, key))
            check(sorted(g["obs"].keys()) == sorted(exp["obs"].keys()), name + " obs keys")
            check(np.array_equal(g["actions"][()], np.array(exp["actions"])), name + " actions")
            check(np.array_equal(g["rewards"][()], np.array(exp["rewards"])), name + " rewards")
            check(np.array_equal(g["dones"][()], np.array(exp["dones"])), name + " dones")
            check(g["states"].shape == (exp["num_samples"], exp["state_dim"]), name + " states")
            for attr, value in exp["attrs"].items():
                got = g.attrs[attr]
                got = got.decode() if isinstance(got, bytes) else got
                check(got == value, "%s attr %s: %r != %r" % (name, attr, got, value))
        masks = {k: sorted(x.decode() for x in f["mask"][k][()]) for k in f["mask"].keys()}
        want = {k: sorted(v) for k, v in expected["masks"].items()}
        check(masks == want, "masks: %r != %r" % (masks, want))

    for e in errors:
        print("MISMATCH:", e)
    print("checked %d demos, %d masks: %s" % (len(expected["demos"]), len(expected["masks"]),
                                              "ok" if not errors else "FAILED"))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
