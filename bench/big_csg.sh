#!/usr/bin/env bash
# A CSG node with N children (default 1000 spheres on a grid, minus a slab), rendered at
# 640x480, beside the same spheres as plain objects: what the CSG machinery costs.
#   bench/big_csg.sh [N] [build dir]
set -euo pipefail
n=${1:-1000}
build=${2:-build}
dir=$(mktemp -d)
python3 - "$n" "$dir" <<'PY'
import sys, math
n, d = int(sys.argv[1]), sys.argv[2]
side = math.ceil(math.sqrt(n))
head = """version: 1
image: {width: 640, height: 480}
camera: {position: [0, 1.5, 6], look_at: [0, 0, 0], fov: 60}
render: {ambient: 1, background: [0.6, 0.7, 0.85]}
lights: [{type: point, position: [3, 6, 6]}]
objects:
"""
spheres = [f"{{type: sphere, radius: 0.07, center: [{(i % side) * 4.0 / side - 2:.4f}, {(i // side) * 3.0 / side - 1.5:.4f}, 0]}}" for i in range(n)]
with open(f"{d}/csg.yaml", "w") as f:
    f.write(head + "  - type: difference\n    children:\n      - type: union\n        children:\n")
    f.writelines(f"          - {s}\n" for s in spheres)
    f.write("      - {type: box, min: [-3, -3, 0.02], max: [3, 3, 1]}\n")
with open(f"{d}/plain.yaml", "w") as f:
    f.write(head + "".join(f"  - {s}\n" for s in spheres))
PY
for s in csg plain; do
  echo "== $s"
  /usr/bin/time -f "wall %e s, peak memory %M KiB" "$build/snell" render "$dir/$s.yaml" -o "$dir/$s.png" --stats
done
