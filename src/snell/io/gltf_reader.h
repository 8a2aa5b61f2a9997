// glTF 2.0 files (.gltf with external or data-URI buffers, .glb), parsed by Debian's
// tinygltf and read here into snell's terms: every triangle of the default scene in the
// file's own space (node transforms applied), the metallic-roughness materials as
// descriptions, the images as their encoded bytes (decoded later by snell's own PNG and
// JPEG readers), and the cameras and KHR_lights_punctual lights placed by their nodes.
// Everything an accessor or index points at is checked before it is read.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "snell/geometry/triangle_mesh.h"
#include "snell/io/mesh_io.h"
#include "snell/math/transform.h"

namespace snell {

// A texture as a material uses it (glTF's textureInfo with KHR_texture_transform).
struct GltfTextureRef {
    int image = -1;  // index into GltfAsset::images; -1: none
    int texcoord = 0;
    int wrap_s = 10497, wrap_t = 10497;  // REPEAT; 33071 CLAMP_TO_EDGE, 33648 MIRRORED
    bool transformed = false;            // KHR_texture_transform
    double offset[2] = {0, 0}, rotation = 0, scale[2] = {1, 1};
    explicit operator bool() const { return image >= 0; }
};

// A metallic-roughness material and the extensions snell reads.
struct GltfMaterial {
    std::string name;
    Color base_color{1};
    GltfTextureRef base_color_texture;  // sRGB
    double metallic = 1, roughness = 1;
    GltfTextureRef metallic_roughness_texture;  // linear: G roughness, B metallic
    GltfTextureRef normal_texture;
    double normal_scale = 1;
    Color emissive{0};
    GltfTextureRef emissive_texture;      // sRGB
    double emissive_strength = 1;         // KHR_materials_emissive_strength
    double transmission = 0;              // KHR_materials_transmission
    GltfTextureRef transmission_texture;  // R channel
    double ior = 1.5;                     // KHR_materials_ior
    // KHR_materials_volume: absorption per unit length inside, -ln(attenuationColor) /
    // attenuationDistance (zero: none).
    Color absorption{0};
    // KHR_materials_specular (its specularTexture's A channel is not read: snell's
    // images are RGB).
    double specular = 1;
    Color specular_color{1};
    GltfTextureRef specular_color_texture;  // sRGB
    // KHR_materials_clearcoat.
    double clearcoat = 0, clearcoat_roughness = 0;
    GltfTextureRef clearcoat_texture;            // R channel
    GltfTextureRef clearcoat_roughness_texture;  // G channel
    bool double_sided = false;
    // alphaMode: "OPAQUE", "MASK" (kept where alpha >= alpha_cutoff) or "BLEND" (kept
    // with probability alpha); alpha is baseColorFactor's fourth component times the
    // base colour texture's alpha channel.
    std::string alpha_mode = "OPAQUE";
    double alpha = 1, alpha_cutoff = 0.5;
    // The texture coordinate set (TEXCOORD_n) its primitives' uv come from: the one its
    // textures name (one set a material: where they name several, the first texture's
    // in the order of the fields above).
    int uv_set = 0;
};

struct GltfImage {
    std::string name;                  // for messages
    std::vector<unsigned char> bytes;  // PNG or JPEG as stored
};

struct GltfCamera {
    std::string name;
    Point3 position;
    Vector3 forward, up;  // the node's -z and +y
    bool orthographic = false;
    double yfov = 0.8, aspect = 0;  // radians; aspect 0: not given
    double xmag = 1, ymag = 1;      // orthographic half-extents
};

struct GltfLight {
    std::string name;
    std::string type;  // "point", "spot", "directional"
    Color color{1};
    double intensity = 1;
    double inner_cone = 0, outer_cone = 0.7853981633974483;  // radians
    Point3 position;
    Vector3 direction;  // the node's -z
};

struct GltfAsset {
    // Every triangle, in the file's space. face_material indexes `slots`.
    MeshData mesh;
    struct Slot {
        int material = -1;  // index into materials; -1: the primitive gave none
        bool vertex_colors = false;
    };
    std::vector<Slot> slots;
    // COLOR_0 at each face's corners (white for faces of primitives without it).
    std::vector<std::array<Color, 3>> corner_colors;
    // COLOR_0's alpha at the same corners, as grey (1 for RGB colours and without).
    std::vector<std::array<Color, 3>> corner_alphas;
    // The faces each node's mesh contributed, in order (for tools and tests).
    struct NodeFaces {
        std::string node;
        uint32_t first = 0, count = 0;
    };
    std::vector<NodeFaces> node_faces;
    std::vector<GltfMaterial> materials;
    std::vector<GltfImage> images;
    std::vector<GltfCamera> cameras;  // in the order the scene's nodes list them
    std::vector<GltfLight> lights;
    std::vector<std::string> warnings;  // what snell read but does not render
};

// Throws MeshError naming the file.
GltfAsset read_gltf(const std::string& path, const std::string& display_name);

}  // namespace snell
