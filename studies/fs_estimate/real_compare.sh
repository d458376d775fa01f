#!/usr/bin/env bash
# The design against per-seed bisection on real runs (issue 33, item 6): at phi 0.70, eps 0.01
# and L = 18 or 40, each on both cores in turn (design, bisection, design, bisection), each in a
# fresh store under ROOT, the bisection with seeds 1..SEEDS (the fewest whose interval is within
# 2 %, found from a 16-seed run by `prefix`). Prints per run: wall seconds, trials, worker-tau (the
# trials' simulated time, arrested ones to their quiet window) and the threshold model's interval.
# Usage: studies/fs_estimate/real_compare.sh L SEEDS ROOT [BUILD_DIR] [TURNS]
#        studies/fs_estimate/real_compare.sh prefix TRIALS_CSV   # interval per seed prefix
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
worker_tau() {  # trials CSV -> the trials' simulated time
  awk -F, 'NR > 1 { t = $5 == 1 ? $6 + 200 : $4; if (t > $4) t = $4; s += t } END { printf "%.0f", s }' "$1"
}
interval() {  # trials CSV -> "F_s [low, high] +-h %"
  "$build/sweep/wetsweep" estimate "$1" |
    awk '$1 == "-" { hull = /NO STATISTICAL/ ? " (no statistical interval: the brackets\x27 hull)" : ""
                      gsub(/[\[\],]/, " ")
                      printf "%s [%s, %s] +-%.2f %%%s", $2, $3, $4, 50 * ($4 - $3) / $2, hull }'
}
if [ "${1:-}" = prefix ]; then
  build=${3:-build}
  csv=$2
  for n in $(awk -F, 'NR > 1 { print $2 }' "$csv" | sort -n | uniq); do
    awk -F, -v n="$n" 'NR == 1 || $2 <= n' "$csv" > "$csv.prefix"
    echo "seeds 1-$n: worker-tau $(worker_tau "$csv.prefix"), $(interval "$csv.prefix")"
  done
  rm -f "$csv.prefix"
  exit 0
fi
L=$1 seeds=$2 root=$3 build=${4:-build} turns=${5:-2}
wetsweep="$build/sweep/wetsweep"
mkdir -p "$root"
python3 - "$here/bisection_L$L.json" "$seeds" "$root/bisection_L${L}_seeds.json" <<'PY'
import json, sys
study = json.load(open(sys.argv[1]))
study["axes"]["preparation.seed"]["to"] = int(sys.argv[2])
study.pop("$schema", None)
json.dump(study, open(sys.argv[3], "w"), indent=1)
PY
for turn in $(seq 1 "$turns"); do
  for method in design bisection; do
    study_file="$here/design_L$L.json"
    [ "$method" = bisection ] && study_file="$root/bisection_L${L}_seeds.json"
    name=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["name"])' "$study_file")
    db="$root/${method}_L${L}_turn$turn/store.sqlite"
    rm -rf "$(dirname "$db")"
    start=$(date +%s.%N)
    "$wetsweep" --db "$db" --jobs 2 launch "$study_file" > "$root/${method}_L${L}_turn$turn.log" 2>&1
    end=$(date +%s.%N)
    "$wetsweep" --db "$db" results "$name" --trials > "$root/${method}_L${L}_turn$turn.csv"
    printf '%s L %s turn %s: wall %.1f s, %d trials, worker-tau %s, F_s %s\n' "$method" "$L" "$turn" \
      "$(echo "$end - $start" | bc)" "$(($(wc -l < "$root/${method}_L${L}_turn$turn.csv") - 1))" \
      "$(worker_tau "$root/${method}_L${L}_turn$turn.csv")" "$(interval "$root/${method}_L${L}_turn$turn.csv")"
  done
done
