#!/usr/bin/env bash
# The long form of the F_s coverage check (tests/test_fs_coverage.cpp): 2000 synthetic studies
# per case (fake worker, known F_s and sigma), per-seed bisection and the sequential design,
# 2, 3, 4 and 8 seeds, sigma small and large against the bisection tolerance. Prints one
# "coverage ..." line per case. Usage: studies/fs_estimate/coverage.sh [BUILD_DIR] [STUDIES]
set -euo pipefail
build=${1:-build}
studies=${2:-2000}
exe="$build/tests/test_fs_coverage"
[ -x "$exe" ] || { echo "coverage.sh: $exe not built (cmake --build $build)" >&2; exit 2; }
WETSWEEP_COVERAGE_STUDIES=$studies "$exe" | grep -E '^coverage|FAILED'
