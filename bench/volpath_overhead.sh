#!/usr/bin/env bash
# The cost of participating-media support: `path` against `volpath` on a scene without
# media (default scenes/cornell.yaml), alternating RUNS times (default 3), at 256x256
# and 32 samples per pixel on 2 threads. Prints each run's render time, the medians and
# their ratio, and checks that the two images are the same.
#   bench/volpath_overhead.sh [SCENE] [RUNS]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
snell="${SNELL:-$root/build/snell}"
scene="${1:-$root/scenes/cornell.yaml}"
runs="${2:-3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for ((r = 0; r < runs; ++r)); do
  for integ in path volpath; do
    "$snell" render "$scene" --width 256 --height 256 --samples 32 --threads 2 \
      --integrator $integ -o "$work/$integ.exr" 2>&1 |
      sed -n 's/.* in \([0-9.]*\) s on .*/\1/p' >> "$work/$integ.times"
  done
done
median() { sort -g "$1" | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
p=$(median "$work/path.times") v=$(median "$work/volpath.times")
echo "path:    $(tr '\n' ' ' < "$work/path.times")(median $p s)"
echo "volpath: $(tr '\n' ' ' < "$work/volpath.times")(median $v s)"
awk -v p=$p -v v=$v 'BEGIN { printf "volpath / path time: %.3f\n", v / p }'
if cmp -s "$work/path.exr" "$work/volpath.exr"; then
  echo "images: identical"
else
  echo "images: differ"
fi
