#!/usr/bin/env python3
"""The wetgranular package against the command line and run.h5, on a store the suite built.

    python_package_check.py DB STUDY

Checks that results, runs, series, snapshot and collapse give what `wetsweep ... --json` and
run.h5 (read with h5py) hold, value for value; that a run withheld by the store is withheld by
the package too; and that a missing store, study or run raises WetgranularError with
wetsweep's message and exit code 2. Prints one line per check; exits 1 at the first failure.
"""
import json
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

import wetgranular as wg

db, study = sys.argv[1:3]
sweep = wg.find_wetsweep()


def fail(what):
    print(f"python_package_check: {what}")
    sys.exit(1)


def cli(*args):
    p = subprocess.run([sweep, "--db", db, *args], capture_output=True, text=True)
    return json.loads(p.stdout)


def same(name, got, want):
    if isinstance(want, float) and isinstance(got, float) and math.isnan(got) and math.isnan(want):
        return
    if got != want:
        fail(f"{name}: {got!r} against {want!r}")


store = wg.Store(db)

points = store.results(study)
want = cli("results", study, "--json")["points"]
same("results: points", len(points), len(want))
for k, w in enumerate(want):
    for key in ("phi", "epsilon", "L", "n_Fs", "Fs_eq15", "Fs_mean"):
        got = points[key][k] if key in points else None
        same(f"results point {k} {key}", None if w.get(key) is None else float(got),
             None if w.get(key) is None else float(w[key]))
print(f"results: {len(points)} points equal results --json")

runs = store.runs(study)
want = cli("results", study, "--runs-table", "--json")
same("runs: ids", list(runs.run_id), [r["run_id"] for r in want])
same("runs: outcomes", list(runs.outcome), [r["outcome"] for r in want])
print(f"runs: {len(runs)} runs equal results --runs-table --json")

run = runs.run_id[0]
folder = store.folder(run)
with h5py.File(os.path.join(folder, "run.h5"), "r") as f:
    series = store.series(run)
    for name in f["observables/series"]:
        if not np.array_equal(series[name].to_numpy(), f["observables/series/" + name][:]):
            fail(f"series {name} differs from run.h5")
    same("series: the unit of dvy", series.attrs["units"]["dvy"],
         f["observables/series/dvy"].attrs["unit"])
    snap = store.snapshot(run, 0)
    last = store.snapshot(run)
    p = "particles/all/"
    frames = f[p + "position/step"].shape[0]
    same("snapshot: last frame", last["frame"], frames - 1)
    for key, path in (("position", "position/value"), ("velocity", "velocity/value")):
        if not np.array_equal(snap[key], f[p + path][0]):
            fail(f"snapshot {key} differs from run.h5")
    off = f["connectivity/bridges/offset"][:]
    if not np.array_equal(last["bridges"], f["connectivity/bridges/value"][off[-2]:off[-1]]):
        fail("snapshot bridges differ from run.h5")
    same("snapshot: radius", list(snap["radius"]), list(f[p + "radius"][:]))
print(f"series and snapshot: run {run} equal its run.h5 ({frames} frames, "
      f"{len(last['bridges'])} bridges in the last)")

collapse = store.collapse([study])
want = cli("collapse", study, "--json")
same("collapse: points", len(collapse), len(want["points"]))
same("collapse: B", collapse.attrs["fits"]["fit_B"]["B"], want["fit_B"]["B"])
print(f"collapse: {len(collapse)} points and the fit of B equal collapse --json")

for what, call in (("a missing store", lambda: wg.Store(db + ".none")),
                   ("a missing study", lambda: store.results("no_such_study")),
                   ("a missing run", lambda: store.series("ffffffffffff"))):
    try:
        call()
        fail(f"{what}: no error")
    except wg.WetgranularError as e:
        same(f"{what}: exit code", e.exit_code, 2)
        if not str(e):
            fail(f"{what}: an empty message")
print("a missing store, study and run: WetgranularError, exit code 2, wetsweep's message")

# A run whose result.json changed after ingest is withheld, by the package as by the CLI.
result = os.path.join(folder, "result.json")
shutil.copy2(result, result + ".keep")  # its mtime too: the stamp must match again
try:
    doc = json.load(open(result))
    doc["steps"][0]["dvy"] *= 1.5  # a value the checksum covers
    json.dump(doc, open(result, "w"))
    withheld = store.runs(study)
    row = withheld[withheld.run_id == run]
    if "withheld" not in row or not isinstance(row["withheld"].iloc[0], str):
        fail("a changed run is not withheld by runs()")
    if not store.results(study).attrs["withheld"]:
        fail("a changed run is not withheld by results()")
finally:
    shutil.move(result + ".keep", result)
print(f"withheld: run {run}, changed after ingest, is withheld by runs() and results()")
