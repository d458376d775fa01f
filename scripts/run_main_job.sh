#!/usr/bin/env bash
# Quick start, command 1: set up, build, then run the main job: a ramp down of the field at
# phi = 0.7, eps = 0.01, L = 18 (1000 tau at F_e = 0.02, then steps of 0.0005 held 300 tau,
# ending at the first arrested step) and print F_s beside the paper's 8.7e-3.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh

out=runs/main_job
if [ -f "$out/result.json" ]; then
  echo "main job: $out already finished (delete it to run again)"
elif [ -f "$out/checkpoint.bin" ]; then
  build/sim/wetsim run --resume "$out"
else
  rm -rf "$out"
  build/sim/wetsim run specs/ramp_down_L18.json --out "$out"
fi
python3 scripts/print_result.py "$out/result.json"
