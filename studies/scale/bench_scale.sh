#!/usr/bin/env bash
# The driver at scale: a fixed-force study of N runs (seeds 1..N) whose worker is the test
# suite's fake wetsim (build/tests/fake_wetsim: it answers a fixed-force trial from a synthetic
# threshold law at once, writing spec.json and a checksummed result.json as wetsim would, and
# hands every other verb, spec --batch included, to the real wetsim), so that what is timed is
# the driver and the store, not the physics. Prints wall seconds (and the driver's peak memory)
# of: registration (launch --register-only: planning, wetsim's verdict on every spec, the
# store's rows), the run (resume: N workers started and ingested), status, status STUDY,
# status STUDY --runs, results (table and --json), verify, ingest alone (the registered store
# again, every run folder already finished: resume books them all without a worker), and the
# store's size. REGISTER_ONLY=1 stops after registration and status (a study of 10^6 runs
# registered, not run).
#
#   bash studies/scale/bench_scale.sh N [WORK] [BUILD]     e.g. 10000 /tmp/scale build
set -euo pipefail
n=${1:?usage: bench_scale.sh N [WORK] [BUILD]}
work=${2:-/tmp/wetsweep_scale}
build=${3:-build}
S=$(realpath "$build")/sweep/wetsweep
fake=$(realpath "$build")/tests/fake_wetsim
rm -rf "$work" && mkdir -p "$work"
# One axis holds at most 10^5 values: above that, N/10 seeds at each of 10 forces.
if [ "$n" -gt 100000 ]; then
  [ $((n % 10)) -eq 0 ] || { echo "N above 100000 must be a multiple of 10" >&2; exit 2; }
  axes="\"preparation.seed\": {\"from\": 1, \"to\": $((n / 10)), \"step\": 1},
          \"forcing.F_e\": [0.005, 0.006, 0.007, 0.008, 0.009, 0.010, 0.011, 0.012, 0.013, 0.014]"
else
  axes="\"preparation.seed\": {\"from\": 1, \"to\": $n, \"step\": 1}"
fi
cat > "$work/scale.json" <<JSON
{"name": "scale", "measurement": "fixed",
 "base": {"model": {"L": 12}, "preparation": {"protocol": "I"},
          "forcing": {"schedule": "fixed", "F_e": 0.01, "duration": 100, "early_stop": true,
                      "arrested_time": 20}},
 "axes": {$axes}}
JSON
db="$work/store/w.sqlite"
export FAKE_FS=0.01 FAKE_SIGMA=0.001 FAKE_SALT=1
timed() {  # label, command...: wall seconds and peak RSS (MB) of the command
  local label=$1; shift
  local rc=0
  /usr/bin/time -f "%e %M" -o "$work/time.txt" "$@" > "$work/$label.out" 2> "$work/$label.err" || rc=$?
  read -r secs kb < <(tail -n 1 "$work/time.txt")  # after "Command exited with ..." if it failed
  printf '%-22s %9.2f s  %8.1f MB peak%s\n' "$label" "$secs" "$(echo "$kb / 1024" | bc -l)" \
    "$([ $rc -eq 0 ] || echo "  (exit $rc: $(tail -n 1 "$work/$label.err"))")"
}
echo "N = $n runs; store $db; $(nproc) cores"
timed register "$S" --db "$db" --wetsim "$fake" launch --register-only "$work/scale.json"
timed status "$S" --db "$db" status
echo "store after registration: $(du -k "$db" | cut -f1) kB"
[ "${REGISTER_ONLY:-0}" = 1 ] && exit 0
snapshot() { for f in "$1" "$1-wal" "$1-shm"; do [ -f "$f" ] && cp "$f" "$2${f#"$1"}"; done; true; }
restore() { rm -f "$2" "$2-wal" "$2-shm"; snapshot "$1" "$2"; }
snapshot "$db" "$work/registered.sqlite"
timed run "$S" --db "$db" --wetsim "$fake" resume
timed status_study "$S" --db "$db" status scale
timed status_runs "$S" --db "$db" status scale --runs
timed results "$S" --db "$db" --wetsim "$fake" results scale
timed results_json "$S" --db "$db" --wetsim "$fake" results scale --json
timed verify "$S" --db "$db" --wetsim "$fake" verify scale
echo "runs booked as finished in the run's log: $(grep -c 'finished' "$work/run.err" || true)"
# Ingest alone: every folder holds its result; /bin/false as wetsim proves no worker starts.
restore "$work/registered.sqlite" "$db"
timed ingest "$S" --db "$db" --wetsim /bin/false resume
echo "ingest: $(grep -c 'finished' "$work/ingest.err" || true) booked; $("$S" --db "$db" status | grep -o 'done [0-9]*')"
echo "store: $(du -k "$db" | cut -f1) kB ($(du -sk "$work/store" | cut -f1) kB with the run folders)"
tail -1 "$work/verify.out"
