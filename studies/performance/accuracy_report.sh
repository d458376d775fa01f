#!/usr/bin/env bash
# The accuracy ladder in one command (issue 5): builds if needed, runs `wetsim bench accuracy`
# (both integrators, both exponents, dt from 1e-2 to 2.5e-4; about 4 minutes on one core, L =
# 18, 1000 tau per capillary rung), writes OUT/accuracy_ladder.{txt,csv,png} and prints the
# table with its verdict: the dt each integrator and exponent needs for 1 % in <Delta v_y> and
# in the energy balance, beside the engine's default.
# Usage: studies/performance/accuracy_report.sh [--out DIR (runs/accuracy)] [--quick] [more bench args]
# `--out docs` refreshes the committed ladder (tests/test_ladder_verdict.cpp then checks that
# the engine's default dt still follows it).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=runs/accuracy
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
[ -x build/sim/wetsim ] || bash scripts/setup.sh
mkdir -p "$out"
build/sim/wetsim bench accuracy --csv "$out/accuracy_ladder.csv" "${args[@]}" | tee "$out/accuracy_ladder.txt"
/usr/bin/python3 studies/performance/accuracy_plot.py "$out/accuracy_ladder.csv" "$out/accuracy_ladder.png"
