#!/usr/bin/env bash
# Benchmark by hand (never run by the test suite): wetsim beside LAMMPS on the same scene, a
# driven a = 3/2 Hertz packing at phi = 0.7. Checks that both codes give the same trajectory
# (repulsion + cosine field, 100 steps at dt = 0.01) and compares particle-steps per second,
# serially, for the repulsion-only scene and for the capillary-bridge scene (LAMMPS emulating
# the bridges by bond/create + bond/break + a constant-force bond table).
# Usage: studies/performance/lammps_side_by_side.sh [--L 40] [--steps 10000] [--wetsim build/sim/wetsim]
#                                       [--out /tmp/lammps_side_by_side] [more: --help]
# Installs Debian's lammps package if `lmp` is missing. Results: OUT/summary.json.
set -euo pipefail
cd "$(dirname "$0")/../.."
if ! command -v lmp > /dev/null 2>&1; then
  echo "lammps_side_by_side: installing lammps"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y --no-install-recommends lammps
fi
export OMP_NUM_THREADS=1
# /usr/bin/python3 explicitly: it has h5py and numpy (a pyenv python3 on PATH may not)
exec /usr/bin/python3 studies/performance/lammps_side_by_side.py "$@"
