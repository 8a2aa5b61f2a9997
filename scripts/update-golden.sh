#!/usr/bin/env bash
# Renders every example scene into tests/golden/ (160 pixels wide, at most 16 samples
# per pixel) with build/snell.
# Look at every image that changed before committing it.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p tests/golden
for scene in scenes/*.yaml; do
  name=$(basename "$scene" .yaml)
  size=$(./build/snell info "$scene" | sed -n 's/^image: \([0-9]*\)x\([0-9]*\), \([0-9]*\) spp.*/\1 \2 \3/p')
  read -r w h spp <<<"$size"
  spp=$((spp < 16 ? spp : 16))
  ./build/snell render "$scene" --width 160 --height $((160 * h / w)) --samples "$spp" \
    -o "tests/golden/$name.png" --quiet
  echo "tests/golden/$name.png"
done
