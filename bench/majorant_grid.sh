#!/usr/bin/env bash
# What majorant grids buy: a grid medium's scene (default scenes/smoke.yaml) rendered
# with `majorant_cells: 1` (one bound for the whole grid: its largest density) and with
# the default 16 cells per axis, alternating RUNS times (default 3), at 256x256 and 32
# samples per pixel on 2 threads. Prints each run's time, the medians, their ratio, and
# the two images' mean RGB (the same render in the mean: only the noise differs).
#   bench/majorant_grid.sh [SCENE] [RUNS]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
snell="${SNELL:-$root/build/snell}"
imgstat="${IMGSTAT:-$root/build/bench/snell-imgstat}"
scene="${1:-$root/scenes/smoke.yaml}"
runs="${2:-3}"
work="$(mktemp -d)"
dir="$(cd "$(dirname "$scene")" && pwd)"
trap 'rm -rf "$work" "$dir/.majorant-1-$$.yaml" "$dir/.majorant-16-$$.yaml"' EXIT
for cells in 1 16; do
  # Beside the original, so that relative paths in it still resolve.
  sed "s/^\( *\)type: grid$/&\n\1majorant_cells: $cells/" "$scene" > "$dir/.majorant-$cells-$$.yaml"
  grep -q "majorant_cells: $cells" "$dir/.majorant-$cells-$$.yaml" ||
    { echo "majorant_grid: the scene needs a 'type: grid' line of its own" >&2; exit 2; }
done
for ((r = 0; r < runs; ++r)); do
  for cells in 1 16; do
    "$snell" render "$dir/.majorant-$cells-$$.yaml" --width 256 --height 256 --samples 32 \
      --threads 2 -o "$work/$cells.exr" 2>&1 |
      sed -n 's/.* in \([0-9.]*\) s on .*/\1/p' >> "$work/$cells.times"
  done
done
median() { sort -g "$1" | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
a=$(median "$work/1.times") b=$(median "$work/16.times")
echo "1 cell:      $(tr '\n' ' ' < "$work/1.times")(median $a s)"
echo "16^3 cells:  $(tr '\n' ' ' < "$work/16.times")(median $b s)"
awk -v a=$a -v b=$b 'BEGIN { printf "speed-up: %.2fx\n", a / b }'
echo "1 cell      $("$imgstat" "$work/1.exr" | head -1)"
echo "16^3 cells  $("$imgstat" "$work/16.exr" | head -1)"
