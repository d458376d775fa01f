#!/usr/bin/env bash
# Quick start, command 1: set up, build, then run the main job: the demo study
# (studies/demo.json: F_s by ramp down at eps = 0.01, L = 18, phi = 0.70 and 0.75, four
# seeds each) on the embedded SQLite store runs/wetsweep.sqlite, using every core, and print
# its F_s table beside the paper's Eq. (15). Interrupt it with Ctrl-C and run this again (or
# `build/sweep/wetsweep resume`) to continue; finished runs are never recomputed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh main
status=0
build/sweep/wetsweep --db runs/wetsweep.sqlite launch studies/demo.json || status=$?
build/sweep/wetsweep --db runs/wetsweep.sqlite results demo
exit "$status"
