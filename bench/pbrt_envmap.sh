#!/usr/bin/env bash
# snell against pbrt-v4 under an equal-area environment image: converts
# scenes/assets/hdri/studio.exr with pbrt-v4's `imgtool makeequiarea` (IMGTOOL, default
# beside PBRT), then runs bench/pbrt.sh on bench/pbrt/envmap.pbrt at SPP samples
# (default 256), whole image and three crops (sky, floor, a ball).
#   PBRT=/path/to/pbrt bench/pbrt_envmap.sh [SPP]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
: "${PBRT:?set PBRT to the pbrt-v4 binary}"
imgtool="${IMGTOOL:-$(dirname "$PBRT")/imgtool}"
spp="${1:-256}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$imgtool" makeequiarea --resolution 256 --outfile "$work/studio-equal-area.exr" \
  "$root/scenes/assets/hdri/studio.exr"
cp "$root/bench/pbrt/envmap.pbrt" "$work/"
for crop in "" "0 0 200 25" "0 80 200 100" "100 30 150 75"; do
  echo "== crop: ${crop:-whole image}"
  # shellcheck disable=SC2086
  "$root/bench/pbrt.sh" "$spp" "$work/envmap.pbrt" ${crop:+-- $crop}
done
