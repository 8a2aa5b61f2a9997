#!/usr/bin/env python3
"""Writes the mesh scene's mesh in both renderers' forms: mesh.obj (for snell) and
mesh.inc (a POV-Ray mesh2 declared as Mesh), with the same vertices to nine digits,
flat triangles (no normals), scaled to a largest extent of 2.4, standing on y = 0, centred
on the y axis.

    make_mesh.py [IN.obj] [--out DIR]

Without IN.obj it makes a torus knot tube of 1,920 triangles (the committed mesh.obj
and mesh.inc); bench/povray.sh passes the Stanford bunny."""
import argparse
import math
import os


def torus_knot(segments=120, sides=8, p=2, q=3, tube=0.28):
    def centre(t):
        r = 1 + 0.45 * math.cos(q * t)
        return (r * math.cos(p * t), 0.45 * math.sin(q * t), r * math.sin(p * t))

    verts, faces = [], []
    for i in range(segments):
        t = 2 * math.pi * i / segments
        c = centre(t)
        n = centre(t + 1e-4)
        tan = [n[k] - c[k] for k in range(3)]
        ln = math.sqrt(sum(x * x for x in tan))
        tan = [x / ln for x in tan]
        up = (0.0, 1.0, 0.0)
        b = [tan[1] * up[2] - tan[2] * up[1], tan[2] * up[0] - tan[0] * up[2],
             tan[0] * up[1] - tan[1] * up[0]]
        lb = math.sqrt(sum(x * x for x in b))
        b = [x / lb for x in b]
        nn = [b[1] * tan[2] - b[2] * tan[1], b[2] * tan[0] - b[0] * tan[2],
              b[0] * tan[1] - b[1] * tan[0]]
        for j in range(sides):
            a = 2 * math.pi * j / sides
            verts.append(tuple(c[k] + tube * (math.cos(a) * b[k] + math.sin(a) * nn[k])
                               for k in range(3)))
    for i in range(segments):
        for j in range(sides):
            a = i * sides + j
            b = i * sides + (j + 1) % sides
            c = ((i + 1) % segments) * sides + j
            d = ((i + 1) % segments) * sides + (j + 1) % sides
            faces.append((a, c, d))
            faces.append((a, d, b))
    return verts, faces


def read_obj(path):
    verts, faces = [], []
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] == "v":
                verts.append(tuple(float(x) for x in w[1:4]))
            elif w[0] == "f":
                idx = [int(x.split("/")[0]) for x in w[1:]]
                idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
                for k in range(1, len(idx) - 1):
                    faces.append((idx[0], idx[k], idx[k + 1]))
    return verts, faces


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("input", nargs="?")
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    a = ap.parse_args()
    verts, faces = read_obj(a.input) if a.input else torus_knot()
    lo = [min(v[k] for v in verts) for k in range(3)]
    hi = [max(v[k] for v in verts) for k in range(3)]
    s = 2.4 / max(hi[k] - lo[k] for k in range(3))
    cx, cz = (lo[0] + hi[0]) / 2, (lo[2] + hi[2]) / 2
    verts = [("%.9g" % ((v[0] - cx) * s), "%.9g" % ((v[1] - lo[1]) * s),
              "%.9g" % ((v[2] - cz) * s)) for v in verts]
    what = os.path.basename(a.input) if a.input else "a torus knot"
    with open(os.path.join(a.out, "mesh.obj"), "w") as f:
        f.write("# %s, %d triangles, written by bench/povray/make_mesh.py\n"
                % (what, len(faces)))
        for v in verts:
            f.write("v %s %s %s\n" % v)
        for t in faces:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))
    with open(os.path.join(a.out, "mesh.inc"), "w") as f:
        f.write("// %s, %d triangles, written by bench/povray/make_mesh.py\n"
                % (what, len(faces)))
        f.write("#declare Mesh = mesh2 {\n  vertex_vectors { %d,\n" % len(verts))
        f.write(",\n".join("    <%s, %s, %s>" % v for v in verts))
        f.write("\n  }\n  face_indices { %d,\n" % len(faces))
        f.write(",\n".join("    <%d, %d, %d>" % t for t in faces))
        f.write("\n  }\n}\n")


if __name__ == "__main__":
    main()
