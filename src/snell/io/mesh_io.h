// Mesh files: Wavefront OBJ with MTL diffuse colours (tinyobjloader), and PLY, ASCII and
// binary of either byte order (our own reader: Debian packages no PLY library).
#pragma once

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "snell/geometry/triangle_mesh.h"
#include "snell/shading/material.h"

namespace snell {

// A malformed or unreadable mesh file; the message already names the file (and line, for
// text formats).
struct MeshError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Polygons are fan-triangulated (v0, vi, vi+1). `display_name` is used in messages.
MeshData read_ply(const std::string& path, const std::string& display_name);

// Mitsuba's .serialized meshes (versions 3 and 4, as Mitsuba 0.5 to 3 write them): a
// file of zlib-compressed meshes, each its positions, optional normals, uvs and colours
// (float or double) and 32-bit triangle indices, found by a table of offsets at the
// file's end; `index` picks one (Mitsuba's shape_index). Vertex normals are kept unless
// `face_normals`.
MeshData read_serialized(const std::string& path, const std::string& display_name,
                         int index, bool face_normals);

// What an MTL file says of one material (the parts snell reads).
struct MtlMaterial {
    std::string name;
    Color kd{0.8};
    std::string map_kd;  // relative to the OBJ's folder; "" when none
    Color ke{0};
    Color ks{0};
    double ns = 0;   // Phong exponent
    double ni = 1;   // index of refraction
    double d = 1;    // dissolve: 1 opaque
    Color tf{1};     // transmission filter
    int illum = -1;  // illumination model; -1 when the file gives none
};

// Faces with a `usemtl` get mesh.face_material = their index in *mtls; the rest the index
// mtls->size() (the object's own material). mesh.materials is left for the caller.
MeshData read_obj(const std::string& path, const std::string& display_name,
                  std::vector<MtlMaterial>* mtls);

}  // namespace snell

namespace snell {

// The .bpt patch format (Eric Haines' SPD): a patch count, then for each patch its
// degrees "3 3" and 16 control points, four rows of four. Only bicubic patches are
// accepted.
std::vector<std::array<Point3, 16>> read_bpt(const std::string& path,
                                             const std::string& display_name);

}  // namespace snell
