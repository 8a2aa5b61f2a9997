#!/usr/bin/env bash
# Renders POV-Ray's images of the scenes here at 160x120 into tests/golden/povray/, the
# references tests/povray_test.cpp holds snell's renders of the YAML twins against.
# Needs Debian's povray (3.7). No antialiasing: one ray through each pixel's centre.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="$here/../../tests/golden/povray"
mkdir -p "$out"
cd "$here"
for pov in *.pov; do
  name="${pov%.pov}"
  if ! log=$(povray +I"$pov" +O"$out/$name.png" +W160 +H120 -A +FN8 File_Gamma=sRGB \
      -D +WT2 2>&1); then
    echo "$log" >&2
    exit 1
  fi
  echo "wrote $out/$name.png"
done
