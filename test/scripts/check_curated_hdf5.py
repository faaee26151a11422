#!/usr/bin/python3
"""synil_curate's HDF5 outputs read back with h5py (Debian's python3-h5py).

usage:
  check_curated_hdf5.py make-d4rl OUT.hdf5
      a D4RL-schema file the way D4RL stores them, plus what a real one carries besides: float32
      and float64 per-step data, bool flags, int32 infos, a 2-D per-step info, a metadata group
      whose datasets are not per-step, attributes on the root, a group and a dataset. Episodes
      (lengths 6, 4, 5, 3) end on terminals or timeouts; the rows are random.
  check_curated_hdf5.py d4rl IN.hdf5 OUT.hdf5 FIRST:COUNT[,FIRST:COUNT..]
      every per-step dataset of OUT equals IN's rows of the spans, in order, byte for byte and
      with the same dtype and shape; every other dataset and every attribute equal IN's.
  check_curated_hdf5.py robomimic IN.hdf5 OUT.hdf5 MASK DEMO[,DEMO..]
      OUT's mask/MASK holds exactly the byte strings b"DEMO" (dtype S); every other dataset,
      mask and attribute of OUT equals IN's, and IN has no mask/MASK.
exit 0 if everything holds (prints "curated hdf5 check passed"), 1 otherwise (the mismatches).
"""
import sys

import h5py
import numpy as np


def items(f):
    found = {}
    f.visititems(lambda name, obj: found.__setitem__(name, obj))
    return found


def same_attrs(a, b):
    if set(a.attrs.keys()) != set(b.attrs.keys()):
        return False
    for k in a.attrs.keys():
        va, vb = a.attrs[k], b.attrs[k]
        if isinstance(va, np.ndarray) or isinstance(vb, np.ndarray):
            if not np.array_equal(np.asarray(va), np.asarray(vb)):
                return False
        elif va != vb:
            return False
    return True


def same_dataset(a, b):
    x, y = a[()], b[()]
    if isinstance(x, np.ndarray):
        return x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()
    return x == y


def make_d4rl(path):
    rng = np.random.default_rng(11)
    lengths, ends = [6, 4, 5, 3], ["terminal", "timeout", "terminal", "timeout"]
    n = sum(lengths)
    terminals = np.zeros(n, dtype=bool)
    timeouts = np.zeros(n, dtype=bool)
    last = np.cumsum(lengths) - 1
    for i, end in zip(last, ends):
        (terminals if end == "terminal" else timeouts)[i] = True
    with h5py.File(path, "w") as f:
        f.create_dataset("observations", data=rng.standard_normal((n, 5)).astype(np.float32))
        f.create_dataset("next_observations", data=rng.standard_normal((n, 5)).astype(np.float32))
        f.create_dataset("actions", data=rng.uniform(-1, 1, (n, 2)))
        f.create_dataset("rewards", data=rng.uniform(0, 3, n).astype(np.float32))
        f.create_dataset("terminals", data=terminals)
        f.create_dataset("timeouts", data=timeouts)
        f.create_dataset("infos/qpos", data=rng.standard_normal((n, 3, 2)).astype(np.float32))
        f.create_dataset("infos/step", data=np.arange(n, dtype=np.int32) * 7)
        f["infos"].attrs["note"] = "per-step extras"
        f.create_dataset("metadata/policy_weights", data=rng.standard_normal((4, 3)))
        f.create_dataset("metadata/algorithm", data=np.bytes_("SAC"))
        f.attrs["env"] = "synthetic-v0"
        f.attrs["version"] = np.int64(3)
        f["rewards"].attrs["scale"] = np.float64(0.5)
    print("wrote %s: %d rows" % (path, n))
    return 0


def check_d4rl(inp, out, spans, errors):
    rows = np.concatenate([np.arange(a, a + c) for a, c in spans])
    with h5py.File(inp, "r") as fi, h5py.File(out, "r") as fo:
        n = fi["observations"].shape[0]
        a, b = items(fi), items(fo)
        if set(a) != set(b):
            errors.append("objects differ: %s vs %s" % (sorted(a), sorted(b)))
        if not same_attrs(fi, fo):
            errors.append("root attributes differ")
        for name, obj in a.items():
            other = b.get(name)
            if other is None:
                continue
            if not same_attrs(obj, other):
                errors.append("attributes of %s differ" % name)
            if not isinstance(obj, h5py.Dataset):
                continue
            if obj.shape and obj.shape[0] == n:
                want = obj[()][rows]
                got = other[()]
                if got.dtype != want.dtype or got.shape != want.shape or \
                        got.tobytes() != want.tobytes():
                    errors.append("%s: not the rows %s of the input" % (name, rows.tolist()))
            elif not same_dataset(obj, other):
                errors.append("%s: differs from the input" % name)


def check_robomimic(inp, out, mask, demos, errors):
    with h5py.File(inp, "r") as fi, h5py.File(out, "r") as fo:
        key = "mask/" + mask
        if key in fi:
            errors.append("the input has %s" % key)
        if key not in fo:
            errors.append("the output has no %s" % key)
            return
        got = fo[key][()]
        if got.dtype.kind != "S":
            errors.append("%s dtype %s, not byte strings" % (key, got.dtype))
        want = [d.encode() for d in demos]
        if list(got) != want:
            errors.append("%s = %r, expected %r" % (key, list(got), want))
        a, b = items(fi), items(fo)
        if set(b) - set(a) != {key}:
            errors.append("new objects: %s" % sorted(set(b) - set(a)))
        for name, obj in a.items():
            other = b.get(name)
            if other is None:
                errors.append("%s missing from the output" % name)
            elif not same_attrs(obj, other):
                errors.append("attributes of %s differ" % name)
            elif isinstance(obj, h5py.Dataset) and not same_dataset(obj, other):
                errors.append("%s differs" % name)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    if sys.argv[1] == "make-d4rl":
        return make_d4rl(sys.argv[2])
    errors = []
    if sys.argv[1] == "d4rl":
        spans = [tuple(int(v) for v in s.split(":")) for s in sys.argv[4].split(",")]
        check_d4rl(sys.argv[2], sys.argv[3], spans, errors)
    elif sys.argv[1] == "robomimic":
        check_robomimic(sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5].split(","), errors)
    else:
        sys.exit(__doc__)
    for e in errors:
        print("mismatch:", e)
    if errors:
        return 1
    print("curated hdf5 check passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
