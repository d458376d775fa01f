#!/usr/bin/env bash
# The long form of the F_s coverage check (tests/test_fs_coverage.cpp): 2000 synthetic studies
# per case (fake worker, known F_s and sigma), per-seed bisection and the sequential design,
# 2, 3, 4 and 8 seeds, sigma small and large against the bisection tolerance. Prints one
# "coverage ..." line per case; then the trials each planner needs to reach a 2 % interval at
# sigma = 1 % and 3 % of F_s (tests/fs_design_compare.cpp), STUDIES / 10 studies each.
# Usage: studies/fs_estimate/coverage.sh [BUILD_DIR] [STUDIES]
set -euo pipefail
build=${1:-build}
studies=${2:-2000}
exe="$build/tests/test_fs_coverage"
[ -x "$exe" ] || { echo "coverage.sh: $exe not built (cmake --build $build)" >&2; exit 2; }
WETSWEEP_COVERAGE_STUDIES=$studies "$exe" --gtest_filter='Seeds*:Coverage*' | grep -E '^coverage|FAILED'
for sigma in 0.01 0.03; do
  "$build/tests/fs_design_compare" "$sigma" $((studies / 10))
done
