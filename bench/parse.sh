#!/usr/bin/env bash
# Loading large scenes: parse + build time, snell against pbrt-v4 on the same data.
#   PBRT=/path/to/pbrt bench/parse.sh [TRIANGLES] [NODES]
# Writes, under a temporary folder, a binary PLY of TRIANGLES triangles (default 10^7:
# a wavy height field, so the BVH has real work) and a glTF of NODES nodes (default
# 1,000) each placing one 1,280-triangle sphere (snell copies a mesh per node), then
# times (wall clock, 2 threads, median of 3) a 1x1-pixel, 1-sample render of each:
# what remains is reading the file and building the accelerator. snell's --stats gives
# the build's share. pbrt-v4 (when PBRT is set) loads the same PLY through `plymesh`,
# and the glTF's content as NODES `plymesh` shapes of the sphere (pbrt-v4 does not read
# glTF). Peak memory from /usr/bin/time. PYTHON (default /usr/bin/python3) needs NumPy.
# docs/performance.md ("Loading large scenes") has the table it made.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
snell="${SNELL:-$root/build/snell}"
tris="${1:-10000000}"
nodes="${2:-1000}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"${PYTHON:-/usr/bin/python3}" - "$work" "$tris" "$nodes" <<'PY'
import json, math, struct, sys
import numpy as np
work, tris, nodes = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
n = int(math.ceil(math.sqrt(tris / 2))) + 1  # (n-1)^2 quads, two triangles each
u = np.linspace(-1, 1, n, dtype=np.float32)
x, y = np.meshgrid(u, u)
z = 0.05 * np.sin(9 * x) * np.cos(7 * y)
v = np.stack([x, y, z], -1).reshape(-1, 3).astype("<f4")
i = np.arange(n * n, dtype=np.int32).reshape(n, n)[:-1, :-1].reshape(-1)
quads = np.stack([i, i + 1, i + n + 1, i, i + n + 1, i + n], -1).reshape(-1, 3)
faces = np.zeros(len(quads), dtype=[("k", "u1"), ("i", "<i4", (3,))])
faces["k"], faces["i"] = 3, quads
with open(f"{work}/big.ply", "wb") as f:
    f.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {len(v)}\n"
             "property float x\nproperty float y\nproperty float z\n"
             f"element face {len(faces)}\nproperty list uchar int vertex_indices\n"
             "end_header\n").encode())
    f.write(v.tobytes())
    f.write(faces.tobytes())
print(f"big.ply: {len(faces)} triangles, {len(v)} vertices")
# An icosphere of 1,280 triangles (3 subdivisions).
t = (1 + 5 ** 0.5) / 2
verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
         (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
verts = [tuple(c / math.sqrt(sum(a * a for a in p)) for c in p) for p in verts]
tri = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
       (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
       (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
for _ in range(3):
    mid, out = {}, []
    def m(a, b):
        key = (min(a, b), max(a, b))
        if key not in mid:
            p = [(verts[a][k] + verts[b][k]) / 2 for k in range(3)]
            s = math.sqrt(sum(c * c for c in p))
            verts.append(tuple(c / s for c in p))
            mid[key] = len(verts) - 1
        return mid[key]
    for a, b, c in tri:
        ab, bc, ca = m(a, b), m(b, c), m(c, a)
        out += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
    tri = out
pv = np.array(verts, dtype="<f4")
iv = np.array(tri, dtype="<u4")
buf = pv.tobytes() + iv.tobytes()
open(f"{work}/sphere.bin", "wb").write(buf)
side = int(math.ceil(nodes ** (1 / 3)))
ns = [{"mesh": 0, "translation": [3.0 * (k % side), 3.0 * (k // side % side),
                                  3.0 * (k // side // side)]} for k in range(nodes)]
gltf = {"asset": {"version": "2.0"}, "scene": 0,
        "scenes": [{"nodes": list(range(nodes))}], "nodes": ns,
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [{"uri": "sphere.bin", "byteLength": len(buf)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": pv.nbytes},
                        {"buffer": 0, "byteOffset": pv.nbytes, "byteLength": iv.nbytes}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": len(pv),
                       "type": "VEC3", "min": [-1, -1, -1], "max": [1, 1, 1]},
                      {"bufferView": 1, "componentType": 5125, "count": iv.size,
                       "type": "SCALAR"}]}
json.dump(gltf, open(f"{work}/nodes.gltf", "w"))
with open(f"{work}/sphere.ply", "wb") as f:
    fc = np.zeros(len(iv), dtype=[("k", "u1"), ("i", "<i4", (3,))])
    fc["k"], fc["i"] = 3, iv
    f.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {len(pv)}\n"
             "property float x\nproperty float y\nproperty float z\n"
             f"element face {len(fc)}\nproperty list uchar int vertex_indices\n"
             "end_header\n").encode())
    f.write(pv.tobytes() + fc.tobytes())
head = ('Film "rgb" "integer xresolution" 1 "integer yresolution" 1 '
        '"string filename" "out.exr"\nSampler "independent" "integer pixelsamples" 1\n'
        'LookAt 0 0 5  0 0 0  0 1 0\nCamera "perspective" "float fov" 45\nWorldBegin\n')
open(f"{work}/big.pbrt", "w").write(head + 'Shape "plymesh" "string filename" "big.ply"\n')
with open(f"{work}/nodes.pbrt", "w") as f:
    f.write(head)
    for nd in ns:
        f.write("AttributeBegin\nTranslate %g %g %g\n" % tuple(nd["translation"]) +
                'Shape "plymesh" "string filename" "sphere.ply"\nAttributeEnd\n')
print(f"nodes.gltf: {nodes} nodes of {len(iv)} triangles")
PY
printf 'version: 1\ncamera: {position: [0,0,5], look_at: [0,0,0]}\nobjects: [{type: mesh, file: big.ply}]\n' >"$work/big.yaml"
median() { sort -g | sed -n 2p; }
# run LABEL COMMAND...: three wall times and the last run's peak memory.
run() {
  local label="$1" times=() rss
  shift
  for k in 1 2 3; do
    /usr/bin/time -f "%e %M" -o "$work/time" "$@" >"$work/log" 2>&1
    times+=("$(cut -d' ' -f1 "$work/time")")
    rss=$(cut -d' ' -f2 "$work/time")
  done
  local med
  med=$(printf '%s\n' "${times[@]}" | median)
  local build
  build=$(grep -o 'build [0-9.]* ms' "$work/log" | head -1 || true)
  echo "$label: ${med} s (runs ${times[*]}), peak $((rss / 1024)) MiB ${build:+, $build}"
}
cd "$work"
one="-o $work/x.exr --width 1 --height 1 --samples 1 --threads 2 --stats"
run "snell  big.ply via YAML" "$snell" render big.yaml $one
run "snell  nodes.gltf" "$snell" render nodes.gltf $one
if [ -n "${PBRT:-}" ]; then
  run "pbrt-v4 big.ply" "$PBRT" --nthreads 2 big.pbrt
  run "pbrt-v4 nodes (plymesh x N)" "$PBRT" --nthreads 2 nodes.pbrt
fi
