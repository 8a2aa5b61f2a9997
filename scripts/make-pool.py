#!/usr/bin/env python3
"""Writes scenes/assets/pool-water.ply, the water surface of scenes/pool.yaml: a height
field over the pool's 4 x 4 opening, a sum of five travelling sine waves (fixed
amplitudes, wave vectors and phases, so the file is reproducible), displaced from the
plane y = 0 on a 48 x 48 grid of quads, with the exact normals of the height field
(-dh/dx, 1, -dh/dz) so that the smooth-shaded surface refracts as the waves do.
Binary little-endian PLY: float x y z nx ny nz, then triangles as uchar-count int lists."""
import math
import os
import struct

N = 48          # quads per side
HALF = 2.0      # the surface spans x, z in [-HALF, HALF]
# (amplitude, kx, kz, phase): long swell plus shorter ripples, curved enough (a k^2 up
# to about 1.4) to focus sunlight within about the pool's depth, where the caustics form.
WAVES = [
    (0.030, 1.9, 1.1, 0.0),
    (0.025, -1.4, 2.6, 1.3),
    (0.020, 3.7, -2.9, 2.1),
    (0.016, -5.3, -4.1, 0.7),
    (0.012, 8.9, 6.2, 4.0),
]


def height(x, z):
    return sum(a * math.sin(kx * x + kz * z + p) for a, kx, kz, p in WAVES)


def slope(x, z):
    dx = sum(a * kx * math.cos(kx * x + kz * z + p) for a, kx, kz, p in WAVES)
    dz = sum(a * kz * math.cos(kx * x + kz * z + p) for a, kx, kz, p in WAVES)
    return dx, dz


def main():
    verts = []
    for j in range(N + 1):
        for i in range(N + 1):
            x = -HALF + 2 * HALF * i / N
            z = -HALF + 2 * HALF * j / N
            dx, dz = slope(x, z)
            n = (-dx, 1.0, -dz)
            length = math.sqrt(sum(c * c for c in n))
            verts.append((x, height(x, z), z) + tuple(c / length for c in n))
    faces = []
    for j in range(N):
        for i in range(N):
            a = j * (N + 1) + i
            b, c, d = a + 1, a + N + 1, a + N + 2
            # Counter-clockwise seen from above (+y), so the normals face up.
            faces.append((a, c, b))
            faces.append((b, c, d))
    out = os.path.join(os.path.dirname(__file__), "..", "scenes", "assets",
                       "pool-water.ply")
    with open(out, "wb") as f:
        header = (
            "ply\nformat binary_little_endian 1.0\n"
            "comment scenes/pool.yaml's water, written by scripts/make-pool.py\n"
            f"element vertex {len(verts)}\n"
            "property float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\n"
            f"element face {len(faces)}\n"
            "property list uchar int vertex_indices\nend_header\n")
        f.write(header.encode("ascii"))
        for v in verts:
            f.write(struct.pack("<6f", *v))
        for t in faces:
            f.write(struct.pack("<B3i", 3, *t))
    print(f"wrote {out}: {len(verts)} vertices, {len(faces)} triangles")


if __name__ == "__main__":
    main()
