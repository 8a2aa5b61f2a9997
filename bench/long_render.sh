#!/usr/bin/env bash
# Long-run hygiene: peak resident memory of renders of 100 and 10,000 samples per pixel
# (one pass, passes with checkpoints every pass), which must not grow with the sample
# count. Prints a Markdown table for docs/performance.md.
#   bench/long_render.sh [SCENE]     default: scenes/cornell.yaml at 64x64
set -euo pipefail
cd "$(dirname "$0")/.."
scene=${1:-scenes/cornell.yaml}
snell=build/snell
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| mode | samples per pixel | seconds | peak RSS |"
echo "|---|---:|---:|---:|"
for spp in 100 10000; do
  for mode in plain checkpoint; do
    extra=()
    [ "$mode" = checkpoint ] && extra=(--checkpoint "$tmp/c.ckpt" --checkpoint-every 0)
    /usr/bin/time -f "%e %M" -o "$tmp/t" "$snell" render "$scene" --width 64 --height 64 \
      --samples "$spp" -o "$tmp/out.exr" --quiet "${extra[@]}"
    read -r secs kib < "$tmp/t"
    echo "| $mode | $spp | $secs | $((kib / 1024)) MiB |"
  done
done
