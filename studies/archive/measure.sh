#!/usr/bin/env bash
# What wetsweep archive and restore cost: the archive's size against the run folders' (with
# and without snapshots) for the demo and for about 1 GB of run folders, and the peak memory
# (maximum resident set size, GNU time) and wall time of archive and restore at a quarter of
# that gigabyte and at all of it, to show that memory does not grow with the data.
#   bash studies/archive/measure.sh [WORK_DIR]     (default /tmp/archive_measure; needs ~4 GB;
#                                                  the studies there are launched again: nothing new)
# Prints one table; studies/archive/NOTES.md holds what it printed here.
set -euo pipefail
cd "$(dirname "$0")/../.."
work=${1:-/tmp/archive_measure}
mkdir -p "$work/bin"
# The tools copied first: a rebuild of the work tree meanwhile must not change them mid-run.
cp build/sim/wetsim build/sweep/wetsweep "$work/bin/"
S=$work/bin/wetsweep

# "peak_kB wall_s" of a command, from GNU time.
measure() {
  /usr/bin/time -f "%M %e" -o "$work/time.txt" "$@" > "$work/cmd.log" 2>&1 || {
    cat "$work/cmd.log" >&2
    exit 1
  }
  cat "$work/time.txt"
}
folder_mb() { du -sb --exclude='*.sqlite*' "$1" | awk '{printf "%.1f", $1 / 1e6}'; }
file_mb() { stat -c %s "$1" | awk '{printf "%.2f", $1 / 1e6}'; }

"$S" --db "$work/demo/s.sqlite" --jobs 2 launch studies/demo.json > "$work/demo.log" 2>&1
"$S" --db "$work/big/s.sqlite" --jobs 2 launch studies/archive/gigabyte.json > "$work/big.log" 2>&1
"$S" --db "$work/big/s.sqlite" --jobs 2 launch studies/archive/quarter.json >> "$work/big.log" 2>&1

printf "| study | runs | run folders (MB) | archive (MB) | without snapshots (MB) | archive peak (MB) | archive wall (s) | restore peak (MB) | restore wall (s) |\n"
printf "|---|---|---|---|---|---|---|---|---|\n"
row() {  # store study runs
  local db=$1 study=$2 runs=$3
  read -r a_kb a_s < <(measure "$S" --db "$db" archive "$study" --out "$work/$study.wsa")
  "$S" --db "$db" archive "$study" --without-snapshots --out "$work/$study.thin.wsa" > /dev/null
  rm -rf "$work/restored_$study"
  read -r r_kb r_s < <(measure "$S" --db "$work/restored_$study/s.sqlite" restore "$work/$study.wsa")
  local folders
  folders=$(du -sb --exclude='*.sqlite*' --exclude=prepared "$work/restored_$study" | awk '{printf "%.1f", $1 / 1e6}')
  printf "| %s | %s | %s | %s | %s | %.0f | %s | %.0f | %s |\n" "$study" "$runs" "$folders" \
    "$(file_mb "$work/$study.wsa")" "$(file_mb "$work/$study.thin.wsa")" "$((a_kb / 1000))" "$a_s" \
    "$((r_kb / 1000))" "$r_s"
}
row "$work/demo/s.sqlite" demo 6
row "$work/big/s.sqlite" archive_quarter 8
row "$work/big/s.sqlite" archive_gigabyte 32
echo "(run folders: the restored folders' bytes, what the archive carries; the source folders also hold checkpoints of done runs and the prepared packings)"
