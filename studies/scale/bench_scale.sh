#!/usr/bin/env bash
# The driver at scale: a fixed-force study of N runs (seeds 1..N) whose worker is the test
# suite's fake wetsim (build/tests/fake_wetsim: it answers a fixed-force trial from a synthetic
# threshold law at once, writing spec.json and a checksummed result.json as wetsim would, and
# hands every other verb, spec --batch included, to the real wetsim), so that what is timed is
# the driver and the store, not the physics. Prints wall seconds (and the driver's peak memory)
# of: launch (registration, N workers started and ingested), status, status STUDY,
# status STUDY --runs, results (table and --json), verify, and the store's size.
#
#   bash studies/scale/bench_scale.sh N [WORK] [BUILD]     e.g. 10000 /tmp/scale build
set -euo pipefail
n=${1:?usage: bench_scale.sh N [WORK] [BUILD]}
work=${2:-/tmp/wetsweep_scale}
build=${3:-build}
S=$(realpath "$build")/sweep/wetsweep
fake=$(realpath "$build")/tests/fake_wetsim
rm -rf "$work" && mkdir -p "$work"
cat > "$work/scale.json" <<JSON
{"name": "scale", "measurement": "fixed",
 "base": {"model": {"L": 12}, "preparation": {"protocol": "I"},
          "forcing": {"schedule": "fixed", "F_e": 0.01, "duration": 100, "early_stop": true,
                      "arrested_time": 20}},
 "axes": {"preparation.seed": {"from": 1, "to": $n, "step": 1}}}
JSON
db="$work/store/w.sqlite"
export FAKE_FS=0.01 FAKE_SIGMA=0.001 FAKE_SALT=1
timed() {  # label, command...: wall seconds and peak RSS (MB) of the command
  local label=$1; shift
  /usr/bin/time -f "%e %M" -o "$work/time.txt" "$@" > "$work/$label.out" 2> "$work/$label.err" || true
  read -r secs kb < "$work/time.txt"
  printf '%-22s %9.2f s  %8.1f MB peak\n' "$label" "$secs" "$(echo "$kb / 1024" | bc -l)"
}
echo "N = $n runs; store $db; $(nproc) cores"
timed launch "$S" --db "$db" --wetsim "$fake" launch "$work/scale.json"
timed status "$S" --db "$db" status
timed status_study "$S" --db "$db" status scale
timed status_runs "$S" --db "$db" status scale --runs
timed results "$S" --db "$db" --wetsim "$fake" results scale
timed results_json "$S" --db "$db" --wetsim "$fake" results scale --json
timed verify "$S" --db "$db" --wetsim "$fake" verify scale
launch_s=$(grep -c 'finished' "$work/launch.err" || true)
echo "runs booked as finished in the launch log: $launch_s"
echo "store: $(du -k "$db" | cut -f1) kB ($(du -sk "$work/store" | cut -f1) kB with the run folders)"
tail -1 "$work/verify.out"
