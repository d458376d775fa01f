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

build() {  # build DIR FLAGS [TARGET...]
  local dir=$1 flags=$2
  shift 2
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS="$flags -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="$flags" > "$dir.configure.log" 2>&1 ||
    { cat "$dir.configure.log"; exit 1; }
  local targets=()
  for t in "$@"; do targets+=(--target "$t"); done
  cmake --build "$dir" -j "$jobs" "${targets[@]}" > "$dir.build.log" 2>&1 ||
    { tail -50 "$dir.build.log"; exit 1; }
}

# The engine's test executables: the ones linking sim (tests/CMakeLists.txt SIM_TESTS).
sim_tests=$(sed -n '/^set(SIM_TESTS/,/)/p' tests/CMakeLists.txt | tr -d '()' |
            sed 's/set SIM_TESTS//' | tr -s ' \n' '\n' | grep '^test_' | paste -sd' ')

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
  # shellcheck disable=SC2086  # one target per test
  build build-tsan "-fsanitize=thread" wetsim wetsweep $sim_tests
  export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
  echo "== ThreadSanitizer (build-tsan): the engine's tests"
  failed=0
  for t in $sim_tests; do
    "build-tsan/tests/$t" --gtest_brief=1 > "build-tsan/$t.log" 2>&1 ||
      { echo "FAILED under TSan: $t (build-tsan/$t.log)"; tail -30 "build-tsan/$t.log"; failed=1; }
  done
  [ "$failed" -eq 0 ] && echo "ThreadSanitizer: every engine test passed" || status=1
fi
exit "$status"
