#!/usr/bin/env python3
"""Writes spheres.yaml, the snell twin of spheres.pov: the same 1,000 spheres by the
same formula (a 10 x 10 x 10 grid; finish by (i + j + k) mod 4)."""
import os

here = os.path.dirname(os.path.abspath(__file__))
out = ["# A grid of 10 x 10 x 10 spheres in four finishes (three Phong colours and a mirror)",
       "# over a grey floor, two point lights. Written by make_spheres.py; the POV-Ray twin",
       "# is spheres.pov.",
       "version: 1",
       "image: {width: 640, height: 480}",
       "camera: {position: [7, 8, 11], look_at: [0, 2.6, 0], fov: 45}",
       "render: {max_depth: 64, min_strength: 0.001, background: [0.2, 0.25, 0.35], ambient: [1, 1, 1]}",
       "materials:",
       "  floor: {color: 0.6, ambient: 0.1, diffuse: 0.8}",
       "  m0: {color: [0.85, 0.2, 0.15], ambient: 0.1, diffuse: 0.8, specular: 0.4, shininess: 60}",
       "  m1: {color: [0.2, 0.7, 0.3], ambient: 0.1, diffuse: 0.8, specular: 0.4, shininess: 60}",
       "  m2: {color: [0.2, 0.35, 0.9], ambient: 0.1, diffuse: 0.8, specular: 0.4, shininess: 60}",
       "  m3: {color: 0.2, ambient: 0, diffuse: 0.2, specular: 0.9, shininess: 150, reflect: 0.7}",
       "lights:",
       "  - {type: point, position: [10, 15, 8], intensity: 0.7}",
       "  - {type: point, position: [-12, 10, 4], intensity: 0.4}",
       "objects:",
       "  - {type: plane, point: [0, 0, 0], normal: [0, 1, 0], material: floor}"]
for i in range(10):
    for j in range(10):
        for k in range(10):
            c = [-2.7 + 0.6 * i, 0.4 + 0.6 * j, -2.7 + 0.6 * k]
            out.append("  - {type: sphere, center: [%.10g, %.10g, %.10g], radius: 0.24, material: m%d}"
                       % (c[0], c[1], c[2], (i + j + k) % 4))
with open(os.path.join(here, "spheres.yaml"), "w") as f:
    f.write("\n".join(out) + "\n")
