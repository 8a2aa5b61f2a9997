#!/usr/bin/env bash
# The cost of spectral transport: the same scene (default scenes/cornell.yaml, whose
# render block it edits) rendered in RGB and with render.spectral: true, alternating
# RUNS times (default 3), at 256x256 and 64 samples per pixel on 2 threads, under the
# integrator the scene names. Prints each run's time, the medians, their ratio, and the
# two images' mean RGB (they differ where colours interreflect: a product of spectra is
# not the product of their RGB).
#   bench/spectral_overhead.sh [SCENE] [RUNS]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
snell="${SNELL:-$root/build/snell}"
imgstat="${IMGSTAT:-$root/build/bench/snell-imgstat}"
scene="${1:-$root/scenes/cornell.yaml}"
runs="${2:-3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
dir="$(cd "$(dirname "$scene")" && pwd)"
for mode in false true; do
  # Beside the original, so that relative paths in it still resolve.
  sed "s/^render: {/render: {spectral: $mode, /" "$scene" > "$dir/.spectral-$mode-$$.yaml"
  grep -q "spectral: $mode" "$dir/.spectral-$mode-$$.yaml" ||
    { echo "spectral_overhead: the scene needs a one-line 'render: {...}' block" >&2; exit 2; }
done
trap 'rm -rf "$work" "$dir/.spectral-false-$$.yaml" "$dir/.spectral-true-$$.yaml"' EXIT
for ((r = 0; r < runs; ++r)); do
  for mode in false true; do
    "$snell" render "$dir/.spectral-$mode-$$.yaml" --width 256 --height 256 --samples 64 \
      --threads 2 -o "$work/$mode.exr" 2>&1 |
      sed -n 's/.* in \([0-9.]*\) s on .*/\1/p' >> "$work/$mode.times"
  done
done
median() { sort -g "$1" | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
a=$(median "$work/false.times") b=$(median "$work/true.times")
echo "rgb:      $(tr '\n' ' ' < "$work/false.times")(median $a s)"
echo "spectral: $(tr '\n' ' ' < "$work/true.times")(median $b s)"
awk -v a=$a -v b=$b 'BEGIN { printf "spectral / rgb time: %.3f\n", b / a }'
echo "rgb      $("$imgstat" "$work/false.exr" | head -1)"
echo "spectral $("$imgstat" "$work/true.exr" | head -1)"
