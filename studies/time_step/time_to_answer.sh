#!/usr/bin/env bash
# The time to an answer (issue 13): wall seconds on this machine to F_s at phi = 0.70,
# eps = 0.01 by bisection (three seeds, `wetsweep --jobs` = the cores), at L = 18 and L = 40,
# for the build before issue 13 (a git worktree of --old) and the current build, each at its
# own default dt, taking turns in the same run (L = 18 old, new; L = 40 old, new); then each
# F_s's difference to a reference measured by the current build at --reference-dt, in units
# of the combined standard error over the seeds.
#   bash studies/time_step/time_to_answer.sh [--old REV] [--L 18,40] [--seeds 3] [--reference-dt 2.5e-4]
#                                  [--reference-L 18,40] [--no-reference] [--new-dt LIST]
#                                  [--out DIR]
# --new-dt adds, after each L's old and new rows, the current build at those dt (e.g. 2.5e-3:
# what a larger step would give, beside the default).
# The bisection of every build is the F_s ladder's (studies/time_step/fs_dt_ladder.json, read here): its
# settings and, per L, its zipped bracket and tolerance ([0.004, 0.016] and 0.00025 at L = 18,
# [0.0025, 0.0067] and 0.00015 at L = 40), trials of up to 1000 tau that stop once arrested for
# 200 tau. An L the ladder has no bracket for is refused.
# Prerequisites: scripts/setup.sh (it builds build/, the current build). About an hour with the
# reference at L = 40; the stores stay in DIR, so a second call reuses finished chains.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
old=c34df60  # the last commit before issue 13's first change
sizes=18,40
seeds=3
ref_dt=2.5e-4
ref_sizes=""  # default: every L of --L
new_dts=""
reference=1
out=$root/build/time_to_answer
while [ $# -gt 0 ]; do
  case $1 in
    --old) old=$2; shift 2 ;;
    --L) sizes=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --reference-dt) ref_dt=$2; shift 2 ;;
    --reference-L) ref_sizes=$2; shift 2 ;;
    --new-dt) new_dts=$2; shift 2 ;;
    --no-reference) reference=0; shift ;;
    --out) out=$2; shift 2 ;;
    *) echo "time_to_answer: unknown argument $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"
jobs=$(nproc)

# The current build (what scripts/setup.sh made) and the old one in a worktree of its own.
cmake --build build -j "$jobs" --target wetsim wetsweep > "$out/build_new.log" 2>&1 ||
  { tail -20 "$out/build_new.log"; exit 1; }
if [ ! -d "$out/old-src" ]; then
  git worktree add --detach "$out/old-src" "$old" > "$out/worktree.log" 2>&1 ||
    { cat "$out/worktree.log"; exit 1; }
fi
cmake -S "$out/old-src" -B "$out/old-build" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF \
  > "$out/build_old.log" 2>&1 &&
  cmake --build "$out/old-build" -j "$jobs" --target wetsim wetsweep >> "$out/build_old.log" 2>&1 ||
  { tail -20 "$out/build_old.log"; exit 1; }
new_sweep=$root/build/sweep/wetsweep
old_sweep=$out/old-build/sweep/wetsweep

study() {  # study FILE L [DT]: one bisection chain per seed
  local file=$1 L=$2 dt=${3:-0}
  /usr/bin/python3 - "$file" "$L" "$dt" "$seeds" "$root/studies/time_step/fs_dt_ladder.json" <<'EOF'
import json, sys
path, L, dt, seeds = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
ladder = json.load(open(sys.argv[5]))
zipped = ladder["zip"][0]
if L not in zipped["model.L"]:
    sys.exit(f"time_to_answer: --L {L:g}: studies/time_step/fs_dt_ladder.json has a bracket only for "
             f"L = {', '.join(f'{x:g}' for x in zipped['model.L'])}")
k = zipped["model.L"].index(L)
bisection = dict(ladder["bisection"])
for name in ("low", "high", "tolerance"):
    bisection[name] = zipped["bisection." + name][k]
base = json.loads(json.dumps(ladder["base"]))
base["model"]["L"] = L
if dt > 0:
    base["numerics"] = {"dt": dt}
json.dump({"name": "time_to_answer", "measurement": "F_s_bisection", "base": base,
           "bisection": bisection, "axes": {"preparation.seed": {"from": 1, "to": seeds}}},
          open(path, "w"), indent=1)
EOF
}

measure() {  # measure NAME SWEEP L [DT]: runs the study, appends a line to $out/rows.tsv
  local name=$1 sweep=$2 L=$3 dt=${4:-0}
  local dir=$out/$name-L$L
  mkdir -p "$dir"
  study "$dir/study.json" "$L" "$dt"
  echo "== $name, L = $L${4:+, dt = $dt}: $(date -u +%H:%M:%S)"
  local t0 t1
  t0=$(date +%s.%N)
  "$sweep" --db "$dir/store/wetsweep.sqlite" --jobs "$jobs" launch "$dir/study.json" \
    > "$dir/launch.log" 2>&1 || { tail -20 "$dir/launch.log"; exit 1; }
  t1=$(date +%s.%N)
  "$sweep" --db "$dir/store/wetsweep.sqlite" results time_to_answer --json > "$dir/results.json"
  /usr/bin/python3 - "$dir" "$name" "$L" "$t0" "$t1" >> "$out/rows.tsv" <<'EOF'
import json, os, sys
d, name, L, t0, t1 = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), float(sys.argv[5])
r = json.load(open(os.path.join(d, "results.json")))
p = r["points"][0]
run = r["runs"][0]["run_id"]
dt = json.load(open(os.path.join(d, "store", run, "result.json")))["dt"]
worker = sum(x.get("wall_seconds", 0) for x in r["runs"])
print(f"{name}\t{L}\t{dt}\t{t1 - t0:.1f}\t{worker:.1f}\t{p.get('n_Fs', 0)}\t"
      f"{p.get('Fs_mean', float('nan'))}\t{p.get('Fs_se', float('nan'))}")
EOF
}

: > "$out/rows.tsv"
for L in ${sizes//,/ }; do
  measure old "$old_sweep" "$L"
  measure new "$new_sweep" "$L"
  for dt in ${new_dts//,/ }; do measure "new-dt$dt" "$new_sweep" "$L" "$dt"; done
done
if [ "$reference" = 1 ]; then
  ref_sizes=${ref_sizes:-$sizes}
  for L in ${ref_sizes//,/ }; do measure reference "$new_sweep" "$L" "$ref_dt"; done
fi

/usr/bin/python3 - "$out/rows.tsv" "$old" <<'EOF' | tee "$out/time_to_answer.txt"
import math, sys
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1]) if l.strip()]
ref = {r[1]: (float(r[6]), float(r[7])) for r in rows if r[0] == "reference"}
print(f"time to F_s (phi 0.70, eps 0.01, bisection, seeds averaged); old = {sys.argv[2]}")
print(f"{'build':<12} {'L':>4} {'dt':>8} {'wall_s':>8} {'worker_s':>9} {'n':>2} "
      f"{'F_s':>9} {'+-':>8} {'F_s - ref':>10} {'/ se':>6}")
wall = {}
for name, L, dt, w, worker, n, fs, se in rows:
    fs, se = float(fs), float(se)
    wall[(name, L)] = float(w)
    diff = sig = ""
    if L in ref and name != "reference":
        d = fs - ref[L][0]
        s = math.hypot(se, ref[L][1])
        diff, sig = f"{d:+.6f}", (f"{d / s:+.1f}" if s > 0 else "-")
    print(f"{name:<12} {L:>4} {float(dt):>8.2e} {float(w):>8.1f} {float(worker):>9.1f} {n:>2} "
          f"{fs:>9.6f} {se:>8.6f} {diff:>10} {sig:>6}")
for L in sorted({r[1] for r in rows}, key=float):
    if ("old", L) in wall and ("new", L) in wall:
        print(f"L = {L}: new is {wall[('old', L)] / wall[('new', L)]:.2f}x faster than old")
EOF
