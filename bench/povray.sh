#!/usr/bin/env bash
# snell against POV-Ray 3.7 on the chapter's kind of scenes (bench/povray/: a Whitted
# scene, 1,000 spheres, CSG, deep glass recursion, a mesh; each written in both
# languages, the same images to within a few pixels, as tests/povray_test.cpp checks).
#
#   bench/povray.sh [BUNNY.obj] [--runs N] [--width W --height H] [--threads T]
#
# With BUNNY.obj the mesh scene uses it (converted by make_mesh.py) instead of the
# committed torus knot. Renders each scene RUNS times (default 3) in each renderer,
# alternating, and prints the medians: snell's render time (its own figure, without
# loading and building) against POV-Ray's reported trace time (likewise without parsing
# and bounding), and both programs' wall-clock times. Defaults: 1920x1440, 2 threads, no
# antialiasing (one ray through each pixel's centre in both).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
snell="${SNELL:-$root/build/snell}"
runs=3 width=1920 height=1440 threads=2 bunny=""
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --width) width="$2"; shift 2 ;;
    --height) height="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    -*) echo "povray.sh: unknown option $1" >&2; exit 2 ;;
    *) bunny="$1"; shift ;;
  esac
done
command -v povray >/dev/null || { echo "povray.sh: needs povray (apt-get install povray)" >&2; exit 2; }
[ -x "$snell" ] || { echo "povray.sh: build snell first ($snell)" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$root"/bench/povray/*.pov "$root"/bench/povray/*.yaml "$root"/bench/povray/mesh.obj \
  "$root"/bench/povray/mesh.inc "$work"/
mesh="torus knot (1,920 triangles)"
if [ -n "$bunny" ]; then
  python3 "$root/bench/povray/make_mesh.py" "$bunny" --out "$work"
  mesh="$(basename "$bunny") ($(grep -c '^f ' "$work/mesh.obj") triangles)"
fi
cd "$work"
export HOME="$work"  # POV-Ray looks for a user configuration there
now() { date +%s.%N; }
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
echo "$("$snell" --version 2>/dev/null | head -1), $(povray --version 2>&1 | grep -m1 'POV-Ray'), ${width}x${height}, $threads threads, $runs runs each, mesh: $mesh"
echo
echo "| scene | POV-Ray trace s | snell render s | POV-Ray / snell (render) | POV-Ray wall s | snell wall s | POV-Ray / snell (wall) |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for scene in whitted spheres csg glass mesh; do
  : > pov_trace; : > pov_wall; : > snell_render; : > snell_wall
  for ((r = 0; r < runs; ++r)); do
    t0=$(now)
    log=$(povray +I$scene.pov +Opov.png +W$width +H$height -A +FN8 File_Gamma=sRGB -D +WT$threads 2>&1)
    t1=$(now)
    echo "$log" | sed -n 's/.*Trace Time:.*(\([0-9.]*\) seconds).*/\1/p' >> pov_trace
    awk "BEGIN { print $t1 - $t0 }" >> pov_wall
    t0=$(now)
    log=$("$snell" render $scene.yaml --width $width --height $height --threads $threads -o snell.png 2>&1)
    t1=$(now)
    echo "$log" | sed -n 's/.* in \([0-9.]*\) s on .*/\1/p' >> snell_render
    awk "BEGIN { print $t1 - $t0 }" >> snell_wall
  done
  pt=$(median < pov_trace) pw=$(median < pov_wall) st=$(median < snell_render) sw=$(median < snell_wall)
  awk -v s=$scene -v pt=$pt -v st=$st -v pw=$pw -v sw=$sw 'BEGIN {
    printf "| %s | %.3f | %.3f | %.2fx | %.3f | %.3f | %.2fx |\n", s, pt, st, pt / st, pw, sw, pw / sw }'
done
