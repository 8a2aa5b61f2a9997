#!/usr/bin/env python3
"""Writes a UV sphere of about N triangles (radius 1, at the origin) as binary PLY:
    make_sphere.py N OUT.ply
For bench/scaling.sh: a tessellated sphere of any size, without a data file."""
import math
import struct
import sys
from array import array


def main():
    n = int(sys.argv[1])
    out = sys.argv[2]
    # 2 * stacks * slices triangles (the caps' are degenerate quads' halves: kept, so the
    # count is exact), with slices = 2 * stacks.
    stacks = max(2, round(math.sqrt(n / 4)))
    slices = 2 * stacks
    verts = array("f")
    for i in range(stacks + 1):
        th = math.pi * i / stacks
        st, ct = math.sin(th), math.cos(th)
        for j in range(slices):
            ph = 2 * math.pi * j / slices
            verts.extend((st * math.cos(ph), ct, st * math.sin(ph)))
    faces = bytearray()
    pack = struct.Struct("<Biii").pack
    for i in range(stacks):
        for j in range(slices):
            a = i * slices + j
            b = i * slices + (j + 1) % slices
            c = a + slices
            d = b + slices
            faces += pack(3, a, c, d)
            faces += pack(3, a, d, b)
    nv = (stacks + 1) * slices
    nf = 2 * stacks * slices
    with open(out, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                 "property float x\nproperty float y\nproperty float z\n"
                 "element face %d\nproperty list uchar int vertex_indices\nend_header\n"
                 % (nv, nf)).encode())
        if sys.byteorder != "little":
            verts.byteswap()
        f.write(verts.tobytes())
        f.write(faces)
    print(nf)


if __name__ == "__main__":
    main()
