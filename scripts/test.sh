#!/usr/bin/env bash
# Builds snell and runs the whole test suite with CTest.
#   scripts/test.sh             Release build in build/
#   scripts/test.sh --sanitize  AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/
#                               (clang, which is also the fuzzers' compiler: GCC compiled
#                               a large file of the sanitized tree 3.7 times slower; -O1 with
#                               line tables keeps the compile short and the stack traces
#                               exact; without clang, the system's c++)
#   scripts/test.sh --tsan      ThreadSanitizer in build-tsan/ (suppressions: scripts/tsan.supp)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=build
flags=(-DCMAKE_BUILD_TYPE=Release -DSNELL_WERROR=ON)
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan
  cxx=${CXX_SANITIZE:-clang++}
  if ! command -v "$cxx" >/dev/null; then
    echo "test.sh: $cxx not found (apt-get install clang); sanitizing with c++" >&2
    cxx=c++
  fi
  cxx=$(command -v "$cxx")
  lines=-gline-tables-only
  case "$cxx" in *clang*) ;; *) lines=-g1 ;; esac  # GCC's name for line tables
  # A tree configured with another compiler cannot be switched in place.
  if [ -f "$dir/CMakeCache.txt" ] && ! grep -q "^CMAKE_CXX_COMPILER:[A-Z]*=$cxx\$" "$dir/CMakeCache.txt"; then
    rm -rf "$dir"
  fi
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 $lines -DNDEBUG"
         -DCMAKE_CXX_COMPILER="$cxx" -DSNELL_SANITIZE=ON -DSNELL_BENCH=OFF -DSNELL_WERROR=ON)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
elif [ "${1:-}" = "--tsan" ]; then
  dir=build-tsan
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DSNELL_TSAN=ON -DSNELL_MPI=OFF -DSNELL_BENCH=OFF -DSNELL_WERROR=ON)
  # Reports go to files and do not fail a test by themselves; the ones whose top frame
  # is in snell's sources are listed below, for a person to read (docs/reliability.md
  # says why they cannot be a pass/fail check against Debian's uninstrumented TBB).
  rm -rf build-tsan/tsan-reports && mkdir -p build-tsan/tsan-reports
  export TSAN_OPTIONS="exitcode=0 second_deadlock_stack=1 report_atomic_races=0 suppressions=$PWD/scripts/tsan.supp log_path=$PWD/build-tsan/tsan-reports/report"
fi
cmake -S . -B "$dir" "${flags[@]}" >/dev/null
cmake --build "$dir" -j2
ctest --test-dir "$dir" --output-on-failure -j2
if [ "$dir" = build-tsan ]; then
  # A report's SUMMARY names the top frame of the access it reports: in TBB's headers
  # it is TBB's own task handling, synchronized inside the uninstrumented libtbb.
  src="$PWD/src/"
  all=$(cat build-tsan/tsan-reports/report* 2>/dev/null | grep -c '^SUMMARY: ThreadSanitizer' || true)
  ours=$(cat build-tsan/tsan-reports/report* 2>/dev/null | grep '^SUMMARY: ThreadSanitizer' | grep -c " $src" || true)
  echo "tsan: $all reports, $ours with their top frame in snell's sources (build-tsan/tsan-reports/):"
  grep -h '^SUMMARY: ThreadSanitizer' build-tsan/tsan-reports/report* 2>/dev/null | grep " $src" | sort | uniq -c || true
fi
