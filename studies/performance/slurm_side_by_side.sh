#!/usr/bin/env bash
# The same studies on both backends, and what a Slurm job costs. Starts a one-node Slurm on
# localhost (scripts/slurm_cluster.sh, in its own folder), runs each study once with the local
# backend and once with --backend slurm into two fresh stores, and checks that `results --csv`
# and every run's run.h5 datasets agree. Then one run of 20000 tau at L = 18 under a
# 1-minute time limit, which must chain across allocations, gives the overhead per
# allocation from its worker.log: submission to start (the store's started_at against the
# batch script's first line) and signal to checkpoint (Slurm's warning against wetsim's exit
# 75). Prints the wall times and those numbers; exits non-zero if any result differs.
#   bash studies/performance/slurm_side_by_side.sh [OUT] [STUDY.json ...]
#   (default OUT runs/slurm-side-by-side; studies: studies/demo.json studies/paper_figures/fig3_bisection.json)
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
out=$(realpath -m "${1:-runs/slurm-side-by-side}")
shift || true
studies=("$@")
[ ${#studies[@]} -gt 0 ] || studies=(studies/demo.json studies/paper_figures/fig3_bisection.json)
build=$(realpath -m "${BUILD:-build}")  # BUILD=folder: another build
sweep=$build/sweep/wetsweep
wetsim=$build/sim/wetsim
[ -x "$sweep" ] && [ -x "$wetsim" ] || { echo "build first (scripts/setup.sh)" >&2; exit 2; }
cluster=$out/slurm
rm -rf "$out"
mkdir -p "$out"
bash scripts/slurm_cluster.sh start "$cluster"
trap 'bash scripts/slurm_cluster.sh stop "$cluster"' EXIT
export SLURM_CONF=$cluster/slurm.conf
status=0
for study in "${studies[@]}"; do
  name=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["name"])' "$study")
  for backend in local slurm; do
    start=$(date +%s.%N)
    "$sweep" --db "$out/$backend/wetsweep.sqlite" --backend "$backend" --poll-seconds 2 \
      launch "$study" > "$out/$name.$backend.log" 2>&1 || status=$?
    end=$(date +%s.%N)
    printf '%-16s %-5s %6.1f s wall\n' "$name" "$backend" "$(awk "BEGIN { print $end - $start }")"
    "$sweep" --db "$out/$backend/wetsweep.sqlite" results "$name" --csv > "$out/$name.$backend.csv"
  done
  if cmp -s "$out/$name.local.csv" "$out/$name.slurm.csv"; then
    echo "$name: results --csv identical on both backends"
  else
    echo "$name: results DIFFER"; diff "$out/$name.local.csv" "$out/$name.slurm.csv" || true
    status=1
  fi
done
differ=0 runs=0
for dir in "$out"/local/????????????????; do
  id=$(basename "$dir")
  [ -f "$dir/run.h5" ] || continue
  runs=$((runs + 1))
  /usr/bin/python3 tests/h5_compare.py "$dir/run.h5" "$out/slurm/$id/run.h5" > /dev/null ||
    { echo "run $id: run.h5 differs"; differ=$((differ + 1)); }
done
echo "run.h5 of $runs runs compared: $differ differ"
[ "$differ" -eq 0 ] || status=1

# One run across one-minute allocations: the overhead of each.
long=$out/long.json
cat > "$long" <<'JSON'
{"name": "long", "measurement": "fixed",
 "base": {"model": {"L": 18},
          "forcing": {"schedule": "fixed", "F_e": 0.02, "duration": 20000},
          "output": {"series_every": 10, "snapshot_every": 2000},
          "checkpoint": {"every_seconds": 600}},
 "axes": {"preparation.seed": [1]},
 "slurm": {"time": "1", "signal_seconds": 45}}
JSON
"$sweep" --db "$out/long/wetsweep.sqlite" --backend slurm --poll-seconds 1 launch "$long" \
  > "$out/long.log" 2>&1 || status=$?
/usr/bin/python3 - "$out/long" <<'PY'
import glob, re, sqlite3, sys
store = sys.argv[1]
log = open(glob.glob(store + "/????????????????/worker.log")[0]).read()
starts = [float(t) for t in re.findall(r"allocation \S+ on \S+ started at ([0-9.]+)", log)]
signals = [float(t) for t in re.findall(r"SIGUSR1 at ([0-9.]+)", log)]
exits = [(int(c), float(t)) for c, t in re.findall(r"wetsim exited (\d+) at ([0-9.]+)", log)]
ckpt = [t - s for s, (c, t) in zip(signals, [e for e in exits if e[0] == 75])]
print(f"long run: {len(starts)} allocations, exits {[c for c, _ in exits]}")
print("signal to checkpoint and exit 75 (s): " + ", ".join(f"{x:.2f}" for x in ckpt))
print("allocation length before the signal (s): " +
      ", ".join(f"{g - s:.1f}" for s, g in zip(starts, signals)))
PY
grep -h "started at" "$out"/slurm/????????????????/worker.log > /dev/null 2>&1 && /usr/bin/python3 - "$out/slurm" <<'PY'
import glob, re, sqlite3, statistics, sys
# Submission to start: the store's started_at is set when sbatch returned; the script's first
# line when the task began (a run's last attempt only: the store keeps the latest start).
store = sys.argv[1]
db = sqlite3.connect(store + "/wetsweep.sqlite")
lat = []
for run_id, started in db.execute("SELECT run_id, started_at FROM runs WHERE job IS NOT NULL"):
    log = open(f"{store}/{run_id}/worker.log").read()
    t = re.findall(r"started at ([0-9.]+)", log)
    if t:
        lat.append(float(t[-1]) - started)
lat.sort()
print(f"submission to start over {len(lat)} runs (s): median {statistics.median(lat):.2f}, "
      f"min {lat[0]:.2f}, max {lat[-1]:.2f} (the latest tasks waited for a free CPU)")
PY
exit "$status"
