#!/usr/bin/env bash
# Renders every example scene at its own size into docs/images/ with build/snell.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p docs/images
for scene in scenes/*.yaml; do
  name=$(basename "$scene" .yaml)
  ./build/snell render "$scene" -o "docs/images/$name.png" --quiet
  echo "docs/images/$name.png"
done
