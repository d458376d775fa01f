#!/usr/bin/env bash
# The large-L study (large_L_intervals.json), carried from machine to machine. Its store lives
# outside the work tree at a fixed path (LARGE_L_STORE, default /work/stores/large_L); the
# repository holds the carry file, one archive without snapshots, replaced at each save.
#   bash studies/large_L/carry.sh save     archive the store into studies/large_L/carry/ (commit it)
#   bash studies/large_L/carry.sh go       restore the carry file if the store is gone, then run
#                                          the study on in the background under nice
#   bash studies/large_L/carry.sh status   where it stands
# The tools are copied beside the store first, so that rebuilding the work tree never changes
# the binaries a running driver and its workers use.
set -euo pipefail
cd "$(dirname "$0")/../.."
store_dir=${LARGE_L_STORE:-/work/stores/large_L}
db=$store_dir/store.sqlite
runs=$store_dir/runs
carry=studies/large_L/carry/large_L.wsa
study=studies/large_L/large_L_intervals.json
bin=$store_dir/bin

tools() {
  mkdir -p "$bin"
  if [ ! -x "$bin/wetsweep" ] || ! pgrep -f "^$bin/wetsweep" > /dev/null; then
    cp build/sim/wetsim build/sweep/wetsweep "$bin/"
  fi
}

case "${1:-}" in
  save)
    tools
    "$bin/wetsweep" --db "$db" archive large_L_intervals --without-snapshots --out "$carry"
    ls -l "$carry"
    ;;
  go)
    tools
    if [ ! -f "$db" ]; then
      if [ -f "$carry" ]; then
        "$bin/wetsweep" --db "$db" --runs "$runs" restore "$carry"
      else
        mkdir -p "$store_dir"
      fi
    fi
    if pgrep -f "^$bin/wetsweep --db $db" > /dev/null; then
      echo "carry.sh: a driver runs on $db already"
      exit 0
    fi
    nohup nice -n 19 "$bin/wetsweep" --db "$db" --runs "$runs" --jobs 2 launch "$study" \
      >> "$store_dir/driver.log" 2>&1 &
    echo "carry.sh: the study runs on in the background (log: $store_dir/driver.log)"
    ;;
  status)
    "$bin/wetsweep" --db "$db" status large_L_intervals
    ;;
  *)
    echo "usage: carry.sh save|go|status" >&2
    exit 2
    ;;
esac
