#!/usr/bin/env bash
# The fault campaign's long form (docs/reliability.md): 60 random kill -9 over four
# small studies, 60 flipped bytes per file kind, a 1e5-tau run interrupted 60 times, and the
# checkpoint cost against run.h5's size. Seeds are fixed here so the table can be rerun; each
# part prints its replay command. About 35 min on 2 cores.
#   bash studies/reliability/fault_campaign.sh [WORK (default /tmp/wetgranular_fault_campaign)] [BUILD (default build)]
set -euo pipefail
cd "$(dirname "$0")/../.."
work=${1:-/tmp/wetgranular_fault_campaign}
build=${2:-build}
py=/usr/bin/python3  # Debian's, with h5py (python3-h5py)
rm -rf "$work"
mkdir -p "$work"
status=0
$py studies/reliability/fault_campaign.py kill --build "$build" --work "$work/kill" --seed 2026 --kills 60 \
  --scale 2 || status=1
$py studies/reliability/fault_campaign.py corrupt --build "$build" --work "$work/kill" --seed 2026 --flips 60 ||
  status=1
$py studies/reliability/fault_campaign.py month --build "$build" --work "$work/month" --seed 12 \
  --interruptions 60 --mean-gap 8 --every 2 || status=1
"$build/sim/wetsim" bench checkpoint --dir "$work" || status=1
exit "$status"
