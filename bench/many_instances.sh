#!/usr/bin/env bash
# Renders N instances of one mesh (default 10,000 of the given mesh, in a 100 x 100 grid)
# at 640x480 and prints the time and peak memory, next to the same render with a single
# instance, so that the memory the instances add can be read off.
#   bench/many_instances.sh MESH [N] [build dir]
set -euo pipefail
mesh=$(realpath "$1")
n=${2:-10000}
build=${3:-build}
dir=$(mktemp -d)
# Scale the mesh to about 0.9 units across, standing on y = 0.
read -r lx ly lz hx hy hz < <(printf 'version: 1\ncamera: {position: [0,0,5], look_at: [0,0,0]}\nobjects: [{type: mesh, file: "%s"}]\n' "$mesh" > "$dir/probe.yaml"
  "$build/snell" info "$dir/probe.yaml" | sed -n 's/^bounds: \[\(.*\), \(.*\), \(.*\)\] - \[\(.*\), \(.*\), \(.*\)\].*/\1 \2 \3 \4 \5 \6/p')
fit=$(python3 -c "print(0.9 / max($hx - $lx, $hy - $ly, $hz - $lz))")
center="[$(python3 -c "print(-($lx + $hx) / 2)"), $(python3 -c "print(-$ly)"), $(python3 -c "print(-($lz + $hz) / 2)")]"
write_scene() {  # count file
  local count=$1 file=$2 side
  side=$(python3 -c "import math; print(math.ceil(math.sqrt($count)))")
  {
    echo "version: 1"
    echo "image: {width: 640, height: 480}"
    echo "camera: {position: [0, $((side / 2 + 2)), $((side + 4))], look_at: [0, 0, $((-side / 4))], fov: 60}"
    echo "render: {ambient: 1, background: [0.6, 0.7, 0.85]}"
    echo "lights: [{type: directional, direction: [-1, -2, -1]}]"
    echo "definitions:"
    echo "  thing: {type: mesh, file: \"$mesh\", material: {color: [0.7, 0.6, 0.4], specular: 0.3}, transform: [{translate: $center}, {scale: $fit}]}"
    echo "objects:"
    echo "  - {type: plane, point: [0, 0, 0]}"
    python3 - "$count" "$side" <<'PY'
import sys
count, side = int(sys.argv[1]), int(sys.argv[2])
for i in range(count):
    x, z = i % side - side / 2, -(i // side)
    print(f"  - {{type: instance, of: thing, transform: [{{rotate_y: {(i * 37) % 360}}}, {{translate: [{x}, 0, {z}]}}]}}")
PY
  } > "$file"
}
write_scene 1 "$dir/one.yaml"
write_scene "$n" "$dir/many.yaml"
for s in one many; do
  echo "== $s"
  /usr/bin/time -f "wall %e s, peak memory %M KiB" "$build/snell" render "$dir/$s.yaml" -o "$dir/$s.png" --stats
done
echo "images in $dir"
