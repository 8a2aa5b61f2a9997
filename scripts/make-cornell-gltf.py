#!/usr/bin/env python3
"""Writes scenes/cornell.gltf, scenes/cornell.yaml as a glTF 2.0 file.

    python3 scripts/make-cornell-gltf.py scenes/cornell.yaml > scenes/cornell.gltf

The same triangles (the YAML's polygons fanned as snell fans them; positions rounded to
float32, as glTF stores them), one embedded buffer, the camera as a node turned 180
degrees about +y (glTF cameras look down -z), and the diffuse materials as glTF's
metallic-roughness with KHR_materials_specular's specularFactor 0, which leaves the
Lambertian base alone. The light's emission is emissiveFactor (at most 1) times
KHR_materials_emissive_strength.
"""
import base64
import json
import math
import struct
import sys

import yaml


def main():
    scene = yaml.safe_load(open(sys.argv[1]))
    buf = bytearray()
    views, accessors, meshes, nodes, materials = [], [], [], [], []
    names = list(scene["materials"])
    for name in names:
        m = scene["materials"][name]
        r = m["reflectance"]
        r = [r] * 3 if not isinstance(r, list) else r
        mat = {"name": name,
               "pbrMetallicRoughness": {"baseColorFactor": r + [1], "metallicFactor": 0,
                                        "roughnessFactor": 1},
               "extensions": {"KHR_materials_specular": {"specularFactor": 0}}}
        if "emission" in m:
            e = m["emission"]
            peak = max(e)
            mat["emissiveFactor"] = [c / peak for c in e]
            mat["extensions"]["KHR_materials_emissive_strength"] = {
                "emissiveStrength": peak}
        materials.append(mat)

    def add_view(data, target):
        while len(buf) % 4:
            buf.append(0)
        views.append({"buffer": 0, "byteOffset": len(buf), "byteLength": len(data),
                      "target": target})
        buf.extend(data)
        return len(views) - 1

    for obj in scene["objects"]:
        pos = obj["positions"]
        tris = []
        for poly in obj["indices"]:
            for k in range(1, len(poly) - 1):
                tris += [poly[0], poly[k], poly[k + 1]]
        f32 = [struct.unpack("<f", struct.pack("<f", c))[0] for p in pos for c in p]
        pv = add_view(struct.pack("<%df" % len(f32), *f32), 34962)
        accessors.append({"bufferView": pv, "componentType": 5126, "count": len(pos),
                          "type": "VEC3",
                          "min": [min(f32[i::3]) for i in range(3)],
                          "max": [max(f32[i::3]) for i in range(3)]})
        iv = add_view(struct.pack("<%dH" % len(tris), *tris), 34963)
        accessors.append({"bufferView": iv, "componentType": 5123, "count": len(tris),
                          "type": "SCALAR"})
        meshes.append({"name": obj["name"], "primitives": [
            {"attributes": {"POSITION": len(accessors) - 2}, "indices": len(accessors) - 1,
             "material": names.index(obj["material"])}]})
        nodes.append({"name": obj["name"], "mesh": len(meshes) - 1})
    cam = scene["camera"]
    nodes.append({"name": "camera", "camera": 0, "translation": cam["position"],
                  "rotation": [0, 1, 0, 0]})
    doc = {
        "asset": {"version": "2.0",
                  "generator": "snell scripts/make-cornell-gltf.py from scenes/cornell.yaml"},
        "extensionsUsed": ["KHR_materials_specular", "KHR_materials_emissive_strength"],
        "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes,
        "cameras": [{"type": "perspective", "perspective": {
            "yfov": math.radians(cam["fov"]), "aspectRatio": 1.0, "znear": 1}}],
        "meshes": meshes, "materials": materials, "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": len(buf), "uri": "data:application/octet-stream;base64," +
                     base64.b64encode(bytes(buf)).decode()}]}
    json.dump(doc, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
