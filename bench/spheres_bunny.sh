#!/usr/bin/env bash
# A Whitted scene of 10,000 small spheres (some mirrors, some glass) around a mesh (the
# Stanford bunny, given as MESH), rendered with the BVH and with exhaustive search, at a
# size each finishes in reasonable time; compare their rays per second.
#   bench/spheres_bunny.sh MESH [build dir]
set -euo pipefail
mesh=$(realpath "$1")
build=${2:-build}
dir=$(mktemp -d)
python3 - "$mesh" "$dir/scene.yaml" <<'PY'
import sys, random
mesh, out = sys.argv[1], sys.argv[2]
random.seed(1)
with open(out, "w") as f:
    f.write(f"""version: 1
image: {{width: 320, height: 240}}
camera: {{position: [0, 0.25, 0.45], look_at: [0, 0.1, 0], fov: 50}}
render: {{max_depth: 5, ambient: 1, background: [0.5, 0.6, 0.8]}}
materials:
  mirror: {{color: 0.2, reflect: 0.7, specular: 0.5}}
  glass: {{color: 1, diffuse: 0, ambient: 0, reflect: 1, transmit: 1, ior: 1.5, fresnel: true}}
  matte: {{color: [0.8, 0.5, 0.3]}}
lights: [{{type: point, position: [0.3, 0.6, 0.5]}}]
objects:
  - {{type: plane, point: [0, 0.033, 0]}}
  - {{type: mesh, file: "{mesh}", material: matte}}
""")
    for i in range(10000):
        x, y, z = random.uniform(-0.6, 0.6), random.uniform(0.04, 0.5), random.uniform(-0.8, -0.05)
        m = random.choice(["mirror", "glass", "matte"])
        f.write(f"  - {{type: sphere, center: [{x:.4f}, {y:.4f}, {z:.4f}], radius: 0.006, material: {m}}}\n")
PY
echo "== bvh, 320x240"
"$build/snell" render "$dir/scene.yaml" -o "$dir/bvh.png" --stats --accel bvh
echo "== none, 40x30"
"$build/snell" render "$dir/scene.yaml" -o "$dir/none.png" --stats --accel none --width 40 --height 30
echo "images in $dir"
