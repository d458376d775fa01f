#!/usr/bin/python3
"""What bounds the time step at a = 1/2: how fast Verlet heats an arrested packing (issue 13).

Reads the runs of studies/time_step/arrested_heating.json (fixed force, no early stop, energy guard
lifted) from a wetsweep store and, from each run's run.h5, the energy-balance series over a
window after arrest (default t = 200 ... 600 tau since the force was switched on):
  heating  = the slope of energy_residual (kinetic + potential + bridge loss + drag work -
             injected; positive = energy the integrator made), per tau and per disk;
  rupture  = the slope of bridge_loss (the energy ruptures took out), per tau and per disk;
  kinetic  = the mean kinetic energy per disk in the window;
  state    = the run's verdict (arrested / fluid) at its end.
The forcing phase has no drag, so an arrested packing keeps its vibrations and loses energy
only at ruptures: what the integrator makes, ruptures take out, and the balance's residual
grows steadily. Prints one row per (a, L, dt), the mean over seeds, and the order of the
heating between successive dt (log of the ratio of rates over log of the ratio of steps).

  studies/time_step/arrested_heating.py --db STORE [--study arrested_heating] [--window 200,600]
                              [--csv FILE] [--wetsweep build/sweep/wetsweep]
"""
import argparse
import csv
import json
import math
import os
import sys

import h5py
import numpy as np

from study_results import study_results


def runs_of(wetsweep, db, study):
    return study_results("arrested_heating", wetsweep, db, study)["runs"]


def series(path):
    with h5py.File(path, "r") as f:
        s = f["observables/series"]
        return {k: np.asarray(s[k]["value"] if isinstance(s[k], h5py.Group) else s[k])
                for k in ("t", "energy_residual", "bridge_loss", "kinetic")}


def slope(t, y):
    return float(np.polyfit(t, y, 1)[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--db", required=True)
    ap.add_argument("--study", default="arrested_heating")
    ap.add_argument("--window", default="200,600", help="t from,to (tau since the force began)")
    ap.add_argument("--csv", help="one row per run")
    ap.add_argument("--wetsweep", default=os.path.join(os.path.dirname(__file__), "..", "..", "build",
                                                       "sweep", "wetsweep"))
    args = ap.parse_args()
    try:
        t0, t1 = (float(x) for x in args.window.split(","))
    except ValueError:
        sys.exit(f"arrested_heating: --window {args.window}: give two numbers, from,to")
    root = os.path.dirname(os.path.abspath(args.db))
    rows = []
    for run in runs_of(args.wetsweep, args.db, args.study):
        folder = os.path.join(root, run["run_id"])
        if run["state"] != "done":
            print(f"arrested_heating: {run['run_id']} is {run['state']}, left out", file=sys.stderr)
            continue
        try:
            spec = json.load(open(os.path.join(folder, "spec.json")))
            result = json.load(open(os.path.join(folder, "result.json")))
            s = series(os.path.join(folder, "run.h5"))
        except (OSError, ValueError, KeyError) as e:
            sys.exit(f"arrested_heating: {folder}: {e}")
        w = (s["t"] >= t0) & (s["t"] <= t1)
        if w.sum() < 3:
            sys.exit(f"arrested_heating: {folder}: fewer than 3 series rows in t = {t0:g} ... "
                     f"{t1:g}")
        n = result["n_disks"]
        rows.append({"a": spec["model"]["exponent"], "L": spec["model"]["L"],
                     "dt": spec["numerics"]["dt"], "seed": spec["preparation"]["seed"],
                     "F_e": spec["forcing"]["schedule"][0]["F_e"],
                     "heating": slope(s["t"][w], s["energy_residual"][w]) / n,
                     "rupture": slope(s["t"][w], s["bridge_loss"][w]) / n,
                     "kinetic": float(np.mean(s["kinetic"][w])) / n,
                     "state": result["steps"][-1]["state"]})
    if not rows:
        sys.exit(f"arrested_heating: no finished runs of {args.study} in {args.db}")
    if args.csv:
        try:
            with open(args.csv, "w", newline="") as f:
                wr = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
                wr.writeheader()
                wr.writerows(rows)
        except OSError as e:
            sys.exit(f"arrested_heating: --csv {args.csv}: {e.strerror}")
    groups = {}
    for r in rows:
        groups.setdefault((r["a"], r["L"]), {}).setdefault(r["dt"], []).append(r)
    print(f"Verlet's heating of arrested packings, t = {t0:g} ... {t1:g} tau (per disk, per tau; "
          "mean over seeds)")
    print(f"{'a':>4} {'L':>4} {'F_e':>7} {'dt':>8} {'seeds':>5} {'heating':>10} {'order':>6} "
          f"{'rupture loss':>12} {'kinetic':>9}  states")
    for (a, L), by_dt in sorted(groups.items()):
        previous = None
        for dt, rs in sorted(by_dt.items()):
            h = sum(r["heating"] for r in rs) / len(rs)
            order = ""
            if previous and previous[1] > 0 and h > 0:
                order = f"{math.log(h / previous[1]) / math.log(dt / previous[0]):.2f}"
            previous = (dt, h)
            states = ",".join(sorted(r["state"] for r in rs))
            print(f"{a:4g} {L:4g} {rs[0]['F_e']:7g} {dt:8.2e} {len(rs):5d} {h:10.3e} {order:>6} "
                  f"{sum(r['rupture'] for r in rs) / len(rs):12.3e} "
                  f"{sum(r['kinetic'] for r in rs) / len(rs):9.3e}  {states}")


if __name__ == "__main__":
    main()
