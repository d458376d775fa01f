#!/usr/bin/env bash
# The test suite under the sanitizers: AddressSanitizer + UndefinedBehaviorSanitizer over every
# test but the Slurm ones (their jobs run the sanitized wetsim under a cluster whose daemons
# are not), and ThreadSanitizer over the engine's tests (the threaded pair loop and runs on
# several threads). Each in its own build folder; any report fails the run (halt_on_error).
# TSan builds with clang and LLVM's OpenMP runtime, whose Archer tool tells TSan about the
# runtime's fork, barriers and join: GCC's libgomp is not instrumented, so under it every hand-off
# between a parallel region's threads reads as a race (the pair loop's part sums across the
# implicit barrier, and the region's own argument block at the fork).
#   bash scripts/run_sanitizers.sh [asan|tsan|all] [extra ctest arguments, e.g. -R Spec]
# Prerequisites: scripts/setup.sh (the same Debian packages; gcc's sanitizer runtimes come
# with g++); for tsan also clang-14 and libomp-14-dev, installed here when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
shift || true
jobs=$(nproc)

build() {  # build DIR FLAGS CMAKE_ARGS [TARGET...]
  local dir=$1 flags=$2 extra=$3
  shift 3
  # shellcheck disable=SC2086  # extra is a list of cmake arguments
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo $extra \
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
  build build-asan "-fsanitize=address,undefined -fno-sanitize-recover=undefined" ""
  export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer (build-asan)"
  (cd build-asan && ctest -j "$jobs" --timeout 1800 -E 'Slurm|slurm' --output-on-failure "$@") ||
    status=1
fi
if [ "$which" = tsan ] || [ "$which" = all ]; then
  archer=/usr/lib/llvm-14/lib/libarcher.so
  for p in clang-14 libomp-14-dev; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || {
      echo "run_sanitizers: installing $p"
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "$p"
    }
  done
  [ -f "$archer" ] || { echo "run_sanitizers: $archer missing (libomp-14-dev)"; exit 1; }
  # shellcheck disable=SC2086  # one target per test
  build build-tsan "-fsanitize=thread" \
    "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14" wetsim wetsweep $sim_tests
  export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:ignore_noninstrumented_modules=1
  export OMP_TOOL_LIBRARIES=$archer ARCHER_OPTIONS=verbose=1
  echo "== ThreadSanitizer with Archer (build-tsan, clang): the engine's tests"
  failed=0
  for t in $sim_tests; do
    if "build-tsan/tests/$t" --gtest_brief=1 > "build-tsan/$t.log" 2>&1; then
      # Archer starts with the OpenMP runtime, at a test's first parallel region; a test that
      # runs none never loads it (and has nothing for it to see).
      if grep -q "Archer detected OpenMP application with TSan" "build-tsan/$t.log"; then
        echo "passed under TSan: $t (Archer active)"
      else
        echo "passed under TSan: $t (no parallel region)"
      fi
    else
      echo "FAILED under TSan: $t (build-tsan/$t.log)"
      tail -30 "build-tsan/$t.log"
      failed=1
    fi
  done
  # Without Archer the runtime's synchronisation is invisible and a pass would mean little:
  # test_checkpoint runs threaded runs (numerics.threads = 3), so Archer must have been there.
  grep -q "Archer detected" build-tsan/test_checkpoint.log ||
    { echo "Archer was not active in test_checkpoint (build-tsan/test_checkpoint.log)"; failed=1; }
  [ "$failed" -eq 0 ] && echo "ThreadSanitizer: every engine test passed" || status=1
fi
exit "$status"
