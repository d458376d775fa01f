#!/usr/bin/env python3
"""Exit 0 if two run.h5 files hold the same datasets with identical bytes, else print the
first difference and exit 1. Used by the resume tests: bit for bit means every dataset."""
import sys

import h5py
import numpy as np


def datasets(f):
    out = {}

    # visititems stops at the first callback that returns anything but None, so this one
    # returns nothing (a lambda around setdefault returned the value and compared one dataset).
    def take(name, obj):
        if isinstance(obj, h5py.Dataset):
            out[name] = obj[()]

    f.visititems(take)
    return out


def main(a_path, b_path):
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        da, db = datasets(a), datasets(b)
        if sorted(da) != sorted(db):
            print("different dataset names:", sorted(set(da) ^ set(db)))
            return 1
        for name in sorted(da):
            x, y = np.asarray(da[name]), np.asarray(db[name])
            if x.shape != y.shape or x.dtype != y.dtype or x.tobytes() != y.tobytes():
                print(f"{name}: differs (shapes {x.shape} vs {y.shape})")
                return 1
        print(f"{len(da)} datasets identical")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
