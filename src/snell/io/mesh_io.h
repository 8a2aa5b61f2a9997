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
// An MTL texture map: its file (relative to the OBJ's folder; "" when none) and the
// options snell reads (-s and -o on u and v, -clamp, -bm).
struct MtlMap {
    std::string file;
    double scale[2] = {1, 1}, offset[2] = {0, 0};
    bool clamp = false;
    double bump_multiplier = 1;
    explicit operator bool() const { return !file.empty(); }
};

struct MtlMaterial {
    std::string name;
    Color kd{0.8};
    MtlMap map_kd;  // diffuse colour (sRGB)
    MtlMap map_ke;  // emission (sRGB), times Ke (1 when the file gives no Ke)
    MtlMap map_d;   // dissolve as a cut-out (plain numbers)
    MtlMap norm;    // a tangent-space normal map (plain numbers)
    // map_Ks, map_Ns, bump (its heights have no unit snell could honour), ...: named in
    // a warning.
    std::vector<std::string> unread_maps;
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
