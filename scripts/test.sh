#!/usr/bin/env bash
# Builds snell and runs the whole test suite with CTest.
#   scripts/test.sh             Release build in build/
#   scripts/test.sh --sanitize  AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/
#   scripts/test.sh --tsan      ThreadSanitizer in build-tsan/ (suppressions: scripts/tsan.supp)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=build
flags=(-DCMAKE_BUILD_TYPE=Release -DSNELL_WERROR=ON)
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DSNELL_SANITIZE=ON -DSNELL_BENCH=OFF -DSNELL_WERROR=ON)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
elif [ "${1:-}" = "--tsan" ]; then
  dir=build-tsan
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DSNELL_TSAN=ON -DSNELL_MPI=OFF -DSNELL_BENCH=OFF -DSNELL_WERROR=ON)
  export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 report_atomic_races=0 suppressions=$PWD/scripts/tsan.supp"
fi
cmake -S . -B "$dir" "${flags[@]}" >/dev/null
cmake --build "$dir" -j2
ctest --test-dir "$dir" --output-on-failure -j2
