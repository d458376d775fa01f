#!/usr/bin/env bash
# The F_s ladder (issue 13): runs studies/time_step/fs_dt_ladder.json (F_s by bisection at phi 0.70,
# eps 0.01, L = 18 and 40, dt = 5e-3 ... 5e-4, four seeds each) and writes its table, one row
# per (L, dt): the seeds with an F_s, their mean and standard error, the bisection tolerance,
# the trials that failed, the worst energy-balance residual of the trials (arrested ones
# included, over the guard's throughput: injected + drag + |bridge loss| + N eps, from each
# run.h5) and the worker seconds. tests/test_ladder_verdict.cpp reads the committed
# tests/data/fs_dt_ladder.csv.
#   bash studies/time_step/fs_dt_ladder.sh [--db STORE] [--csv FILE] [--jobs N]
# About 45 min on this 2-core machine; interrupted, the same command resumes the study.
# Prerequisites: scripts/setup.sh (it builds build/ and installs python3-h5py).
set -euo pipefail
cd "$(dirname "$0")/../.."
db=build/fs_dt_ladder/store.sqlite
csv=tests/data/fs_dt_ladder.csv
jobs=$(nproc)
while [ $# -gt 0 ]; do
  case $1 in
    --db) db=$2; shift 2 ;;
    --csv) csv=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    *) echo "fs_dt_ladder: unknown argument $1" >&2; exit 2 ;;
  esac
done
sweep=build/sweep/wetsweep
# launch exits 1 when a run failed: at the largest steps trials stop on the energy guard, and
# those failures are part of the ladder (the rung's `failed`); the table below still follows.
rc=0
"$sweep" --db "$db" --jobs "$jobs" launch studies/time_step/fs_dt_ladder.json || rc=$?
if [ "$rc" -ne 0 ] && [ "$rc" -ne 1 ]; then exit "$rc"; fi
"$sweep" --db "$db" results fs_dt_ladder --json > "$csv.json"
/usr/bin/python3 - "$csv.json" "$db.runs" > "$csv.tmp" <<'PY'
import json, os, sys
from collections import defaultdict
import h5py
import numpy as np
r = json.load(open(sys.argv[1]))
runs_dir = sys.argv[2]  # the store's run folders: <store>.runs/
key = lambda point: json.dumps(point, sort_keys=True)
tol = {key(c["point"]): c["tolerance"] for c in r["bisection_chains"]}
eps = {key(p["point"]): p["epsilon"] for p in r["points"]}  # the N eps of the guard's throughput
failed, worst = defaultdict(int), defaultdict(float)
for run in r["runs"]:
    k = key(run["point"])
    if run["state"] == "failed":
        failed[k] += 1
    if run["state"] != "done":
        continue
    folder = os.path.join(runs_dir, run["run_id"])
    n = json.load(open(os.path.join(folder, "result.json")))["n_disks"]
    with h5py.File(os.path.join(folder, "run.h5"), "r") as f:
        s = f["observables/series"]
        through = (s["injected"][:] + s["drag_dissipated"][:] + np.abs(s["bridge_loss"][:]) +
                   n * eps[k])
        worst[k] = max(worst[k], float(np.max(np.abs(s["energy_residual"][:]) / through)))
print("L,dt,n,Fs,Fs_se,tolerance,failed,worst_balance,worker_seconds")
rows = []
for p in r["points"]:
    k = key(p["point"])
    n = p.get("n_Fs", 0)
    cell = lambda v: "" if v is None or not n else repr(v)
    rows.append((p["L"], p["point"]["numerics.dt"], n, cell(p.get("Fs_mean")),
                 cell(p.get("Fs_se")), tol[k], failed[k], worst[k], p.get("wall_seconds", 0)))
for L, dt, n, fs, se, t, nf, wb, w in sorted(rows):
    print(f"{L:g},{dt:g},{n},{fs},{se},{t:g},{nf},{wb:.4g},{w:.1f}")
PY
rm -f "$csv.json"
mv "$csv.tmp" "$csv"
cat "$csv"
