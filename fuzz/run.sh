#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, ASan + UBSan) in build-fuzz/ and runs each for
# SECONDS (default 30): CI runs it so; run it for hours to go deeper.
#   fuzz/run.sh [SECONDS] [TARGET...]       targets: scene ply obj bpt image checkpoint gltf pbrt mitsuba serialized bsdf vol vdb
# Seeds: fuzz/seeds/TARGET and fuzz/regressions/TARGET (committed), plus the example
# scenes and their assets; what a run learns stays in build-fuzz/corpus/TARGET. A
# finding (crash, sanitizer report, timeout, memory blow-up) is written to
# build-fuzz/findings/TARGET/ and makes the script fail. Prints one line per target:
# executions, coverage (edges) and corpus size, for docs/reliability.md.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
targets=("$@")
# Run by hand only (fuzz/run.sh 600 vdb), not in CI: OpenVDB 10 itself leaks a tree node
# when a damaged file's topology fails to read, and spends seconds on many damaged inputs
# (docs/reliability.md); snell's reader cannot keep the library from either.
manual_targets=(vdb)
[ ${#targets[@]} -gt 0 ] || targets=(scene ply obj bpt image checkpoint gltf pbrt mitsuba serialized bsdf vol)
cxx=${CXX_FUZZ:-clang++}
command -v "$cxx" >/dev/null || { echo "fuzz: $cxx not found (apt-get install clang)" >&2; exit 1; }
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DSNELL_FUZZ=ON -DSNELL_BENCH=OFF >/dev/null
cmake --build build-fuzz -j2 --target $(printf 'fuzz-%s ' "${targets[@]}") >/dev/null

seed_dir() {  # target -> a folder of seeds gathered from the tree
  local t=$1 d=build-fuzz/seeds/$1
  rm -rf "$d"; mkdir -p "$d"
  cp fuzz/seeds/"$t"/* fuzz/regressions/"$t"/* "$d"/
  case $t in
    scene) cp scenes/*.yaml tests/data/*.yaml "$d"/ ;;
    ply) cp scenes/assets/*.ply tests/data/*.ply "$d"/ ;;
    obj) for o in scenes/assets/*.obj tests/data/*.obj; do
           m=${o%.obj}.mtl
           { cat "$o"; if [ -f "$m" ]; then printf '\n#mtl\n'; cat "$m"; fi; } > "$d/$(basename "$o")"
         done ;;
    bpt) cp scenes/assets/*.bpt "$d"/ ;;
    checkpoint) ;;
    gltf) cp tests/data/gltf/*.gltf tests/data/gltf/*.glb "$d"/ ;;
    pbrt) cp scenes/*.pbrt "$d"/ ;;
    mitsuba) cp scenes/*.xml "$d"/ ;;
    image) cp scenes/assets/*.png tests/data/*.png tests/data/*.hdr "$d"/
           printf "version: 1\nimage: {width: 3, height: 2}\ncamera: {position: [0, 0, 5], look_at: [0, 0, 0]}\nobjects: [{type: sphere}]\n" | build/snell render - -o "$d/small.exr" --quiet 2>/dev/null || true ;;
  esac
  echo "$d"
}

dict_of() { case $1 in scene) echo fuzz/dict/scene.dict ;; ply) echo fuzz/dict/ply.dict ;;
  obj) echo fuzz/dict/obj.dict ;; pbrt) echo fuzz/dict/pbrt.dict ;; *) echo "" ;; esac; }

status=0
for t in "${targets[@]}"; do
  seeds=$(seed_dir "$t")
  corpus=build-fuzz/corpus/$t findings=build-fuzz/findings/$t
  mkdir -p "$corpus" "$findings"
  dict=$(dict_of "$t")
  log=build-fuzz/$t.log
  args=(-max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=65536
        -artifact_prefix="$findings/" -print_final_stats=1)
  [ -n "$dict" ] && args+=(-dict="$dict")
  if ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 \
     UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
     build-fuzz/fuzz/fuzz-"$t" "${args[@]}" "$corpus" "$seeds" >"$log" 2>&1; then
    result=ok
  else
    result="FINDING (see $log and $findings/)"
    status=1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1 || true)
  cov=$( (grep -o 'cov: [0-9]*' "$log" || true) | tail -1 | cut -d' ' -f2)
  echo "fuzz $t: ${runs:-?} executions in ${seconds} s, coverage ${cov:-?} edges, corpus $(ls "$corpus" | wc -l) inputs: $result"
done
exit $status
