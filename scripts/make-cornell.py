#!/usr/bin/env python3
"""Writes scenes/cornell.yaml, the Cornell box from Cornell's published data.

    python3 scripts/make-cornell.py MESH_DIR > scenes/cornell.yaml

MESH_DIR holds the box as cbox_*.obj files in the original millimetre coordinates (the
`scenes/cbox/meshes` folder of the mitsuba-renderer/mitsuba-data repository). The
reflectance and emission spectra of the Cornell data (400-700 nm; the light's
piecewise-linear spectrum 0, 8, 15.6, 18.4 W/m^2/sr/nm at 400, 500, 600, 700 nm) are
reduced to linear sRGB here: XYZ by the CIE 1931 matching functions (the multi-lobe fit
of Wyman, Sloan and Shirley 2013), normalized by the integral of y-bar, to sRGB, then
divided by the sRGB of a perfect white under the same (equal-energy) light, so that a
spectrally flat reflector stays grey.
"""
import math
import os
import sys

WHITE = [0.343, 0.445, 0.551, 0.624, 0.665, 0.687, 0.708, 0.723, 0.715, 0.71, 0.745,
         0.758, 0.739, 0.767, 0.777, 0.765, 0.751, 0.745, 0.748, 0.729, 0.745, 0.757,
         0.753, 0.75, 0.746, 0.747, 0.735, 0.732, 0.739, 0.734, 0.725, 0.721, 0.733,
         0.725, 0.732, 0.743, 0.744, 0.748, 0.728, 0.716, 0.733, 0.726, 0.713, 0.74,
         0.754, 0.764, 0.752, 0.736, 0.734, 0.741, 0.74, 0.732, 0.745, 0.755, 0.751,
         0.744, 0.731, 0.733, 0.744, 0.731, 0.712, 0.708, 0.729, 0.73, 0.727, 0.707,
         0.703, 0.729, 0.75, 0.76, 0.751, 0.739, 0.724, 0.73, 0.74, 0.737]
RED = [0.04, 0.046, 0.048, 0.053, 0.049, 0.05, 0.053, 0.055, 0.057, 0.056, 0.059, 0.057,
       0.061, 0.061, 0.06, 0.062, 0.062, 0.062, 0.061, 0.062, 0.06, 0.059, 0.057, 0.058,
       0.058, 0.058, 0.056, 0.055, 0.056, 0.059, 0.057, 0.055, 0.059, 0.059, 0.058,
       0.059, 0.061, 0.061, 0.063, 0.063, 0.067, 0.068, 0.072, 0.08, 0.09, 0.099, 0.124,
       0.154, 0.192, 0.255, 0.287, 0.349, 0.402, 0.443, 0.487, 0.513, 0.558, 0.584,
       0.62, 0.606, 0.609, 0.651, 0.612, 0.61, 0.65, 0.638, 0.627, 0.62, 0.63, 0.628,
       0.642, 0.639, 0.657, 0.639, 0.635, 0.642]
GREEN = [0.092, 0.096, 0.098, 0.097, 0.098, 0.095, 0.095, 0.097, 0.095, 0.094, 0.097,
         0.098, 0.096, 0.101, 0.103, 0.104, 0.107, 0.109, 0.112, 0.115, 0.125, 0.14,
         0.16, 0.187, 0.229, 0.285, 0.343, 0.39, 0.435, 0.464, 0.472, 0.476, 0.481,
         0.462, 0.447, 0.441, 0.426, 0.406, 0.373, 0.347, 0.337, 0.314, 0.285, 0.277,
         0.266, 0.25, 0.23, 0.207, 0.186, 0.171, 0.16, 0.148, 0.141, 0.136, 0.13, 0.126,
         0.123, 0.121, 0.122, 0.119, 0.114, 0.115, 0.117, 0.117, 0.118, 0.12, 0.122,
         0.128, 0.132, 0.139, 0.144, 0.146, 0.15, 0.152, 0.157, 0.159]
LIGHT = [(400, 0.0), (500, 8.0), (600, 15.6), (700, 18.4)]
XYZ_TO_SRGB = [[3.2406, -1.5372, -0.4986], [-0.9689, 1.8758, 0.0415],
               [0.0557, -0.2040, 1.0570]]


def lobe(l, mu, s1, s2):
    t = (l - mu) / (s1 if l < mu else s2)
    return math.exp(-0.5 * t * t)


def cmf(l):
    x = 1.056 * lobe(l, 599.8, 37.9, 31.0) + 0.362 * lobe(l, 442.0, 16.0, 26.7) - \
        0.065 * lobe(l, 501.1, 20.4, 26.2)
    y = 0.821 * lobe(l, 568.8, 46.9, 40.5) + 0.286 * lobe(l, 530.9, 16.3, 31.1)
    z = 1.217 * lobe(l, 437.0, 11.8, 36.0) + 0.681 * lobe(l, 459.0, 26.0, 13.8)
    return x, y, z


def interp(points, l):
    if l <= points[0][0]:
        return points[0][1]
    for (l0, v0), (l1, v1) in zip(points, points[1:]):
        if l <= l1:
            return v0 + (v1 - v0) * (l - l0) / (l1 - l0)
    return points[-1][1]


def srgb(spectrum):
    """Linear sRGB of a spectrum (a function of nm), white-balanced to equal energy."""
    def raw(f):
        xyz, yn = [0.0, 0.0, 0.0], 0.0
        for l in range(360, 831):
            c = cmf(l)
            for i in range(3):
                xyz[i] += f(l) * c[i]
            yn += c[1]
        xyz = [v / yn for v in xyz]
        return [sum(XYZ_TO_SRGB[i][j] * xyz[j] for j in range(3)) for i in range(3)]
    rgb, white = raw(spectrum), raw(lambda l: 1.0)
    return [a / b for a, b in zip(rgb, white)]


def reflectance(samples):
    points = [(400 + 4 * i, v) for i, v in enumerate(samples)]
    return srgb(lambda l: interp(points, l))


def read_obj(path):
    verts, faces = [], []
    for line in open(path):
        f = line.split()
        if not f:
            continue
        if f[0] == "v":
            verts.append([float(x) for x in f[1:4]])
        elif f[0] == "f":
            faces.append([int(x.split("/")[0]) - 1 for x in f[1:]])
    return verts, faces


def fmt(v):
    return "[" + ", ".join("%g" % round(x, 4) for x in v) + "]"


def main():
    mesh_dir = sys.argv[1]
    red, green, white = reflectance(RED), reflectance(GREEN), reflectance(WHITE)
    light = srgb(lambda l: interp(LIGHT, l) if 400 <= l <= 700 else 0.0)
    out = ["# The Cornell box from Cornell's published data (geometry in millimetres, "
           "measured",
           "# spectra reduced to linear sRGB), written by scripts/make-cornell.py.",
           "version: 1",
           "image: {width: 512, height: 512}",
           "camera: {position: [278, 273, -800], look_at: [278, 273, 0], fov: 39.3077}",
           "render: {integrator: path, samples: 64, max_depth: 8}",
           "materials:",
           "  white: {type: diffuse, reflectance: %s}" % fmt(white),
           "  red: {type: diffuse, reflectance: %s}" % fmt(red),
           "  green: {type: diffuse, reflectance: %s}" % fmt(green),
           "  light: {type: diffuse, reflectance: 0.78, emission: %s}" % fmt(light),
           "objects:"]
    parts = [("floor", "white"), ("ceiling", "white"), ("back", "white"),
             ("greenwall", "green"), ("redwall", "red"), ("smallbox", "white"),
             ("largebox", "white"), ("luminaire", "light")]
    for name, material in parts:
        verts, faces = read_obj(os.path.join(mesh_dir, "cbox_%s.obj" % name))
        if name == "luminaire":  # as in the Mitsuba scene: 0.5 mm below the ceiling
            verts = [[x, y - 0.5, z] for x, y, z in verts]
        used = sorted({i for f in faces for i in f})
        remap = {old: new for new, old in enumerate(used)}
        out.append("  - type: mesh")
        out.append("    name: %s" % name)
        out.append("    material: %s" % material)
        out.append("    smooth: false")
        out.append("    positions: [%s]" % ", ".join(fmt(verts[i]) for i in used))
        out.append("    indices: [%s]" % ", ".join(fmt([remap[i] for i in f]) for f in faces))
    print("\n".join(out))


if __name__ == "__main__":
    main()
