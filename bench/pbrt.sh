#!/usr/bin/env bash
# snell against pbrt-v4 on pbrt-v4 files: renders each FILE with pbrt-v4 (PBRT: its
# binary, built from its public source) and with snell (spectral, as the file maps and
# as pbrt-v4 renders; and in RGB, --spectral off), at SPP samples (default 128) on 2
# threads, and prints each time and the
# mean RGB differences against pbrt-v4's image (CROP: an optional "x0 y0 x1 y1").
#   PBRT=/path/to/pbrt bench/pbrt.sh SPP FILE... [-- CROP]
# docs/performance.md ("Spectral transport") has the table it made, for
# scenes/cornell.pbrt and bench/pbrt/prism-wall.pbrt.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
snell="${SNELL:-$root/build/snell}"
imgstat="${IMGSTAT:-$root/build/bench/snell-imgstat}"
: "${PBRT:?set PBRT to the pbrt-v4 binary}"
spp="${1:-128}"
shift || true
files=()
crop=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--" ]; then shift; crop=(--crop "$@"); break; fi
  files+=("$1"); shift
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for f in "${files[@]}"; do
  name=$(basename "$f" .pbrt)
  start=$(date +%s.%N)
  "$PBRT" --nthreads 2 --spp "$spp" --outfile "$work/$name-pbrt.exr" "$f" >/dev/null 2>&1
  t_pbrt=$(echo "$(date +%s.%N) - $start" | bc)
  # snell: the file as it maps (spectral, as pbrt-v4 renders), and in RGB.
  for mode in spectral rgb; do
    start=$(date +%s.%N)
    "$snell" render "$f" --spectral $([ $mode = rgb ] && echo off || echo on) \
      --samples "$spp" --threads 2 -o "$work/$name-$mode.exr" --quiet
    t=$(echo "$(date +%s.%N) - $start" | bc)
    echo "$name snell $mode: $t s (pbrt-v4 $t_pbrt s, wall times)"
    "$imgstat" "$work/$name-$mode.exr" "$work/$name-pbrt.exr" "${crop[@]}" | sed 's/^/  /'
  done
done
