#!/usr/bin/env bash
# The test suite under the sanitizers: AddressSanitizer + UndefinedBehaviorSanitizer over every
# test but the Slurm ones (their jobs run the sanitized wetsim under a cluster whose daemons
# are not), and ThreadSanitizer over the engine's tests (the threaded pair loop and runs on
# several threads). Each in its own build folder; any report fails the run (halt_on_error).
#   bash scripts/run_sanitizers.sh [asan|tsan|all] [extra ctest arguments, e.g. -R Spec]
# Prerequisites: scripts/setup.sh (the same Debian packages; gcc's sanitizer runtimes come
# with g++).
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
shift || true
jobs=$(nproc)

build() {  # build DIR FLAGS
  cmake -S . -B "$1" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS="$2 -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="$2" > "$1.configure.log" 2>&1 ||
    { cat "$1.configure.log"; exit 1; }
  cmake --build "$1" -j "$jobs" > "$1.build.log" 2>&1 || { tail -50 "$1.build.log"; exit 1; }
}

status=0
if [ "$which" = asan ] || [ "$which" = all ]; then
  build build-asan "-fsanitize=address,undefined -fno-sanitize-recover=undefined"
  export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer (build-asan)"
  (cd build-asan && ctest -j "$jobs" --timeout 1800 -E 'Slurm|slurm' --output-on-failure "$@") ||
    status=1
fi
if [ "$which" = tsan ] || [ "$which" = all ]; then
  build build-tsan "-fsanitize=thread"
  export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
  echo "== ThreadSanitizer (build-tsan): the engine's tests"
  # The engine's test executables are the ones linking sim (tests/CMakeLists.txt SIM_TESTS).
  sim_tests=$(sed -n '/^set(SIM_TESTS/,/)/p' tests/CMakeLists.txt | tr -d '()' |
              sed 's/set SIM_TESTS//' | tr -s ' \n' '\n' | grep '^test_' | paste -sd'|')
  failed=0
  for t in $(echo "$sim_tests" | tr '|' ' '); do
    "build-tsan/tests/$t" --gtest_brief=1 > "build-tsan/$t.log" 2>&1 ||
      { echo "FAILED under TSan: $t (build-tsan/$t.log)"; tail -30 "build-tsan/$t.log"; failed=1; }
  done
  [ "$failed" -eq 0 ] && echo "ThreadSanitizer: every engine test passed" || status=1
fi
exit "$status"
