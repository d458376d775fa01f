"""Checks that a wetsim run.h5 opens with h5py and follows the H5MD layout.

usage: h5md_check.py RUN_H5 FRAMES N SERIES STEPS BINS   (exit 0 when all checks pass)
"""
import json
import sys

import h5py
import numpy as np

SERIES = ["t", "F_e", "dvy", "dvy_harmonic", "bridges", "rupture_rate_per_disk", "v_com_x", "v_com_y", "kinetic", "potential",
          "injected", "dissipated", "drag_dissipated", "bridge_loss", "energy_residual"]
STEPS = ["stage", "kind", "F_e", "t_start", "t_end", "dvy", "dvy_harmonic", "rupture_rate_per_disk",
         "arrested"]
PROFILES = ["v_y", "dvy_dx", "n_small", "n_large"]


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def main():
    path = sys.argv[1]
    frames, n, series, steps, bins = (int(a) for a in sys.argv[2:7])
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)

    with h5py.File(path, "r") as f:
        check(text(f.attrs["creator"]) == "wetsim", "root creator attribute")
        json.loads(text(f.attrs["spec"]))
        check(list(f["h5md"].attrs["version"]) == [1, 1], "h5md version [1,1]")
        check(text(f["h5md/author"].attrs["name"]) != "", "h5md/author name")
        check(text(f["h5md/creator"].attrs["name"]) == "wetsim", "h5md/creator name")
        check("version" in f["h5md/creator"].attrs, "h5md/creator version")
        box = f["particles/all/box"]
        check(int(np.asarray(box.attrs["dimension"]).ravel()[0]) == 2, "box dimension 2")
        check([text(b) for b in box.attrs["boundary"]] == ["periodic", "periodic"],
              "box boundary periodic")
        edges = box["edges"][()]
        check(edges.shape == (2,) and edges[0] == edges[1] and edges[0] > 0, "box edges [L, L]")
        for name, dtype in [("radius", np.float64), ("species", np.int32), ("id", np.int32)]:
            d = f["particles/all/" + name]
            check(d.shape == (n,) and d.dtype == dtype, f"particles/all/{name} shape/type")
        check(list(f["particles/all/id"][()]) == list(range(n)), "ids 0..N-1")
        for name, dtype in [("position", np.float64), ("velocity", np.float64),
                            ("image", np.int64)]:
            g = f["particles/all/" + name]
            check(g["value"].shape == (frames, n, 2) and g["value"].dtype == dtype,
                  f"{name}/value shape (F,N,2)")
            check(g["step"].shape == (frames,) and g["time"].shape == (frames,),
                  f"{name} step/time")
            check(g["value"].maxshape[0] is None, f"{name}/value extendible")
        br = f["connectivity/bridges"]
        offset = br["offset"][()]
        check(offset.shape == (frames + 1,) and offset[0] == 0, "bridges offset")
        check(br["value"].shape == (int(offset[-1]), 2), "bridges value rows = offset[-1]")
        check(np.all(np.diff(offset) >= 0), "bridges offset nondecreasing")
        check("description" in br.attrs, "bridges description")
        for c in SERIES:
            check(f["observables/series/" + c].shape == (series,), f"series/{c} length")
        for c in STEPS:
            check(f["observables/steps/" + c].shape == (steps,), f"steps/{c} length")
        check(f["observables/profiles/x"].shape == (bins,), "profiles/x")
        for c in PROFILES:
            check(f["observables/profiles/" + c].shape == (steps, bins), f"profiles/{c} shape")

    for what in failures:
        print("h5md_check: FAILED:", what, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
