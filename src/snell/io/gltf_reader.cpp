#include "snell/io/gltf_reader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>

#include "snell/util/memory_limit.h"

namespace snell {
namespace fs = std::filesystem;

namespace {

namespace tg = tinygltf;

// The most vertices or indices one accessor may hold (the mesh limit elsewhere).
constexpr uint64_t kMaxElements = uint64_t(1) << 28;
constexpr int kMaxNodeDepth = 256;

// Images are kept as their encoded bytes: snell decodes PNG and JPEG with libpng and
// libjpeg-turbo (see image/stb_impl.cpp for why not stb_image) once it knows whether a
// texture is colour (sRGB) or data (linear).
bool keep_image_bytes(tg::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
    image->image.assign(bytes, bytes + std::max(size, 0));
    image->as_is = true;
    return true;
}

class Reader {
  public:
    Reader(const tg::Model& m, const std::string& name, GltfAsset* out)
        : m_(m), name_(name), out_(out) {}

    [[noreturn]] void fail(const std::string& msg) const {
        throw MeshError(name_ + ": " + msg);
    }

    void run() {
        for (const std::string& ext : m_.extensionsRequired)
            if (!supported(ext))
                fail("the file requires the extension " + ext +
                     ", which snell does not read");
        for (const tg::Image& im : m_.images) {
            GltfImage gi;
            gi.name = !im.uri.empty() && im.uri.rfind("data:", 0) != 0
                          ? im.uri
                          : (im.name.empty() ? "an embedded image" : im.name);
            gi.bytes = im.image;
            out_->images.push_back(std::move(gi));
        }
        for (size_t i = 0; i < m_.materials.size(); ++i)
            out_->materials.push_back(material(m_.materials[i]));
        // The default scene, else the first, else every node that is no node's child.
        std::vector<int> roots;
        int s = m_.defaultScene >= 0 ? m_.defaultScene : (m_.scenes.empty() ? -1 : 0);
        if (s >= int(m_.scenes.size()))
            fail("the default scene " + std::to_string(s) + " does not exist");
        if (s >= 0) {
            roots = m_.scenes[s].nodes;
        } else {
            std::vector<bool> child(m_.nodes.size(), false);
            for (const tg::Node& n : m_.nodes)
                for (int c : n.children)
                    if (c >= 0 && c < int(child.size())) child[c] = true;
            for (size_t i = 0; i < child.size(); ++i)
                if (!child[i]) roots.push_back(int(i));
        }
        visits_.assign(m_.nodes.size(), 0);
        uses_left_.assign(m_.meshes.size(), 0);
        for (const tg::Node& n : m_.nodes)
            if (n.mesh >= 0 && n.mesh < int(m_.meshes.size())) ++uses_left_[n.mesh];
        for (int r : roots) node(r, Matrix4::identity(), 0);
        if (!m_.animations.empty())
            warn("animations are not played: nodes are placed as the file rests");
        if (!m_.skins.empty()) warn("skins are not applied: skinned meshes rest unposed");
    }

  private:
    static bool supported(const std::string& ext) {
        static const char* known[] = {
            "KHR_materials_transmission", "KHR_materials_ior",
            "KHR_materials_volume",       "KHR_materials_emissive_strength",
            "KHR_texture_transform",      "KHR_lights_punctual",
            "KHR_materials_specular",     "KHR_materials_clearcoat"};
        for (const char* k : known)
            if (ext == k) return true;
        return false;
    }

    void warn(const std::string& w) {
        if (std::find(out_->warnings.begin(), out_->warnings.end(), w) ==
            out_->warnings.end())
            out_->warnings.push_back(w);
    }

    static double number(const tg::Value& v, const char* key, double def) {
        if (!v.IsObject() || !v.Has(key)) return def;
        const tg::Value& x = v.Get(key);
        return x.IsNumber() || x.IsInt() ? x.GetNumberAsDouble() : def;
    }
    // A JSON number as an index: below 0 (and NaN) -1, past int's range int's largest,
    // so that converting it is defined and the checks that follow refuse it.
    static int as_index(double v) {
        if (!(v >= 0)) return -1;
        return v >= double(std::numeric_limits<int>::max())
                   ? std::numeric_limits<int>::max()
                   : static_cast<int>(v);
    }

    GltfTextureRef texture(int index, int texcoord, const tg::ExtensionMap& ext,
                           const std::string& what) {
        GltfTextureRef t;
        if (index < 0) return t;
        if (index >= int(m_.textures.size()))
            fail(what + ": texture " + std::to_string(index) + " does not exist");
        const tg::Texture& tex = m_.textures[index];
        if (tex.source < 0 || tex.source >= int(m_.images.size())) {
            warn(what +
                 ": a texture without an image (or with an image format snell "
                 "does not read) is ignored");
            return t;
        }
        t.image = tex.source;
        t.texcoord = texcoord;
        if (tex.sampler >= 0) {
            if (tex.sampler >= int(m_.samplers.size()))
                fail(what + ": sampler " + std::to_string(tex.sampler) +
                     " does not exist");
            t.wrap_s = m_.samplers[tex.sampler].wrapS;
            t.wrap_t = m_.samplers[tex.sampler].wrapT;
        }
        if (auto it = ext.find("KHR_texture_transform"); it != ext.end()) {
            const tg::Value& v = it->second;
            t.transformed = true;
            t.rotation = number(v, "rotation", 0);
            for (int k = 0; k < 2; ++k) {
                if (v.Has("offset") && v.Get("offset").IsArray() &&
                    v.Get("offset").ArrayLen() == 2)
                    t.offset[k] = v.Get("offset").Get(k).GetNumberAsDouble();
                if (v.Has("scale") && v.Get("scale").IsArray() &&
                    v.Get("scale").ArrayLen() == 2)
                    t.scale[k] = v.Get("scale").Get(k).GetNumberAsDouble();
            }
            if (v.Has("texCoord")) t.texcoord = as_index(number(v, "texCoord", texcoord));
        }
        if (t.texcoord < 0 || t.texcoord > 31) {
            warn(what + ": a texCoord outside 0 to 31 is read as 0");
            t.texcoord = 0;
        }
        return t;
    }

    // A textureInfo inside a material extension (a JSON value, not parsed by
    // tinygltf): its index, texCoord and KHR_texture_transform.
    GltfTextureRef extension_texture(const tg::Value& v, const char* key,
                                     const std::string& what) {
        if (!v.IsObject() || !v.Has(key) || !v.Get(key).IsObject()) return {};
        const tg::Value& ti = v.Get(key);
        tg::ExtensionMap ext;
        if (ti.Has("extensions") && ti.Get("extensions").IsObject())
            for (const std::string& k : ti.Get("extensions").Keys())
                ext[k] = ti.Get("extensions").Get(k);
        return texture(as_index(number(ti, "index", -1)),
                       as_index(number(ti, "texCoord", 0)), ext, what);
    }

    GltfMaterial material(const tg::Material& mat) {
        GltfMaterial g;
        g.name = mat.name;
        std::string what = "material '" + mat.name + "'";
        const auto& pbr = mat.pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() >= 3)
            g.base_color = {pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                            pbr.baseColorFactor[2]};
        g.base_color_texture =
            texture(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                    pbr.baseColorTexture.extensions, what);
        g.metallic = pbr.metallicFactor;
        g.roughness = pbr.roughnessFactor;
        g.metallic_roughness_texture = texture(
            pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
            pbr.metallicRoughnessTexture.extensions, what);
        g.normal_texture = texture(mat.normalTexture.index, mat.normalTexture.texCoord,
                                   mat.normalTexture.extensions, what);
        g.normal_scale = mat.normalTexture.scale;
        if (mat.emissiveFactor.size() >= 3)
            g.emissive = {mat.emissiveFactor[0], mat.emissiveFactor[1],
                          mat.emissiveFactor[2]};
        g.emissive_texture =
            texture(mat.emissiveTexture.index, mat.emissiveTexture.texCoord,
                    mat.emissiveTexture.extensions, what);
        g.double_sided = mat.doubleSided;
        if (mat.alphaMode == "BLEND" || mat.alphaMode == "MASK")
            g.alpha_mode = mat.alphaMode;
        g.alpha_cutoff = mat.alphaCutoff;
        if (pbr.baseColorFactor.size() >= 4) g.alpha = pbr.baseColorFactor[3];
        if (!std::isfinite(g.alpha)) g.alpha = 1;
        g.alpha = std::clamp(g.alpha, 0.0, 1.0);
        if (!std::isfinite(g.alpha_cutoff) || g.alpha_cutoff < 0) {
            warn(what + ": a negative or non-finite alphaCutoff is read as 0.5");
            g.alpha_cutoff = 0.5;
        }
        for (const auto& [name, v] : mat.extensions) {
            if (name == "KHR_materials_emissive_strength") {
                g.emissive_strength = number(v, "emissiveStrength", 1);
            } else if (name == "KHR_materials_ior") {
                g.ior = number(v, "ior", 1.5);
            } else if (name == "KHR_materials_transmission") {
                g.transmission = number(v, "transmissionFactor", 0);
                g.transmission_texture =
                    extension_texture(v, "transmissionTexture", what);
            } else if (name == "KHR_materials_specular") {
                g.specular = number(v, "specularFactor", 1);
                if (v.Has("specularColorFactor") &&
                    v.Get("specularColorFactor").IsArray() &&
                    v.Get("specularColorFactor").ArrayLen() == 3)
                    for (int c = 0; c < 3; ++c)
                        g.specular_color[c] =
                            v.Get("specularColorFactor").Get(c).GetNumberAsDouble();
                g.specular_color_texture =
                    extension_texture(v, "specularColorTexture", what);
                if (v.Has("specularTexture"))
                    warn(what +
                         ": KHR_materials_specular's specularTexture (an alpha "
                         "channel) is not read; specularFactor applies alone");
            } else if (name == "KHR_materials_clearcoat") {
                g.clearcoat = number(v, "clearcoatFactor", 0);
                g.clearcoat_roughness = number(v, "clearcoatRoughnessFactor", 0);
                g.clearcoat_texture = extension_texture(v, "clearcoatTexture", what);
                g.clearcoat_roughness_texture =
                    extension_texture(v, "clearcoatRoughnessTexture", what);
                if (v.Has("clearcoatNormalTexture"))
                    warn(what +
                         ": KHR_materials_clearcoat's clearcoatNormalTexture is not "
                         "used (the coat follows the surface's shading normal)");
            } else if (name == "KHR_materials_volume") {
                double dist = number(v, "attenuationDistance", 0);
                if (dist > 0 && std::isfinite(dist) && v.Has("attenuationColor") &&
                    v.Get("attenuationColor").IsArray() &&
                    v.Get("attenuationColor").ArrayLen() == 3) {
                    for (int c = 0; c < 3; ++c) {
                        double a = v.Get("attenuationColor").Get(c).GetNumberAsDouble();
                        a = std::clamp(std::isfinite(a) ? a : 1.0, 1e-6, 1.0);
                        g.absorption[c] = -std::log(a) / dist;
                    }
                }
                if (v.Has("thicknessTexture"))
                    warn(what +
                         ": KHR_materials_volume's thickness texture is not used "
                         "(snell traces the real geometry's thickness)");
            } else {
                warn(what + ": the extension " + name + " is not rendered");
            }
        }
        auto unit = [&](double* v, const char* key) {
            if (!std::isfinite(*v) || *v < 0 || *v > 1) {
                warn(what + ": " + key + " outside [0, 1] is clamped");
                *v = std::isfinite(*v) ? std::clamp(*v, 0.0, 1.0) : 0;
            }
        };
        unit(&g.metallic, "metallicFactor");
        unit(&g.roughness, "roughnessFactor");
        unit(&g.transmission, "transmissionFactor");
        unit(&g.specular, "specularFactor");
        unit(&g.clearcoat, "clearcoatFactor");
        unit(&g.clearcoat_roughness, "clearcoatRoughnessFactor");
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(g.specular_color[c]) || g.specular_color[c] < 0) {
                warn(what +
                     ": a negative or non-finite specularColorFactor is read as 1");
                g.specular_color = Color(1);
            }
        if (!std::isfinite(g.ior) || (g.ior != 0 && g.ior < 1)) {
            warn(what + ": an ior below 1 is read as 1.5");
            g.ior = 1.5;
        }
        if (g.ior == 0) g.ior = 1.5;  // KHR_materials_ior's 0 means "no refraction"
        for (int c = 0; c < 3; ++c) {
            if (!std::isfinite(g.base_color[c])) g.base_color[c] = 0;
            g.base_color[c] = std::clamp(g.base_color[c], 0.0, 1.0);
            if (!std::isfinite(g.emissive[c]) || g.emissive[c] < 0) g.emissive[c] = 0;
        }
        if (!std::isfinite(g.emissive_strength) || g.emissive_strength < 0)
            g.emissive_strength = 1;
        // One uv set a material (a mesh here has one uv a vertex): the textures'.
        std::vector<const GltfTextureRef*> refs = {
            &g.base_color_texture,   &g.metallic_roughness_texture,
            &g.normal_texture,       &g.emissive_texture,
            &g.transmission_texture, &g.specular_color_texture,
            &g.clearcoat_texture,    &g.clearcoat_roughness_texture};
        const GltfTextureRef* first = nullptr;
        for (const GltfTextureRef* r : refs)
            if (*r && !first) first = r;
        if (first) {
            g.uv_set = first->texcoord;
            for (const GltfTextureRef* r : refs)
                if (*r && r->texcoord != g.uv_set) {
                    warn(what +
                         ": its textures use more than one texture coordinate "
                         "set; all are read at TEXCOORD_" +
                         std::to_string(g.uv_set) + " (the first texture's)");
                    break;
                }
        }
        return g;
    }

    // --- nodes ---

    static Matrix4 local_matrix(const tg::Node& n) {
        Matrix4 m = Matrix4::identity();
        if (n.matrix.size() == 16) {
            for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c)
                    m.m[r][c] = n.matrix[c * 4 + r];  // column-major
            return m;
        }
        Matrix4 t = Matrix4::identity(), r = Matrix4::identity(), s = Matrix4::identity();
        if (n.translation.size() == 3)
            for (int k = 0; k < 3; ++k) t.m[k][3] = n.translation[k];
        if (n.rotation.size() == 4) {
            double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2],
                   w = n.rotation[3];
            double len = std::sqrt(x * x + y * y + z * z + w * w);
            if (len > 0) x /= len, y /= len, z /= len, w /= len;
            r.m = {
                {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), 0},
                 {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w), 0},
                 {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y), 0},
                 {0, 0, 0, 1}}};
        }
        if (n.scale.size() == 3)
            for (int k = 0; k < 3; ++k) s.m[k][k] = n.scale[k];
        return t * r * s;
    }

    void node(int index, const Matrix4& parent, int depth) {
        if (index < 0 || index >= int(m_.nodes.size()))
            fail("node " + std::to_string(index) + " does not exist");
        if (depth > kMaxNodeDepth)
            fail("the node hierarchy is more than " + std::to_string(kMaxNodeDepth) +
                 " levels deep");
        if (visits_[index]++)
            fail("node " + std::to_string(index) +
                 " is reached twice (a node may have one parent, and no cycles)");
        const tg::Node& n = m_.nodes[index];
        Matrix4 world = parent * local_matrix(n);
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                if (!std::isfinite(world.m[r][c]))
                    fail("node " + std::to_string(index) +
                         " has a transform that is not finite");
        auto place = [&](const Point3& p) {
            const auto& a = world.m;
            return Point3(a[0][0] * p.x + a[0][1] * p.y + a[0][2] * p.z + a[0][3],
                          a[1][0] * p.x + a[1][1] * p.y + a[1][2] * p.z + a[1][3],
                          a[2][0] * p.x + a[2][1] * p.y + a[2][2] * p.z + a[2][3]);
        };
        auto turn = [&](const Vector3& v) {
            const auto& a = world.m;
            return Vector3(a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z,
                           a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z,
                           a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z);
        };
        if (n.camera >= 0) {
            if (n.camera >= int(m_.cameras.size()))
                fail("node " + std::to_string(index) + ": camera " +
                     std::to_string(n.camera) + " does not exist");
            const tg::Camera& c = m_.cameras[n.camera];
            GltfCamera g;
            g.name =
                !c.name.empty()
                    ? c.name
                    : (!n.name.empty() ? n.name : "camera" + std::to_string(n.camera));
            g.position = place(Point3(0, 0, 0));
            g.forward = turn(Vector3(0, 0, -1));
            g.up = turn(Vector3(0, 1, 0));
            if (c.type == "orthographic") {
                g.orthographic = true;
                g.xmag = std::abs(c.orthographic.xmag);
                g.ymag = std::abs(c.orthographic.ymag);
            } else {
                g.yfov = c.perspective.yfov;
                g.aspect = c.perspective.aspectRatio;
            }
            if (length(g.forward) > 0 && length(g.up) > 0) out_->cameras.push_back(g);
        }
        if (auto it = n.extensions.find("KHR_lights_punctual");
            it != n.extensions.end()) {
            int li = int(number(it->second, "light", -1));
            if (li < 0 || li >= int(m_.lights.size()))
                fail("node " + std::to_string(index) + ": light " + std::to_string(li) +
                     " does not exist");
            const tg::Light& l = m_.lights[li];
            GltfLight g;
            g.name = l.name;
            g.type = l.type;
            if (l.color.size() >= 3) g.color = {l.color[0], l.color[1], l.color[2]};
            g.intensity = l.intensity;
            g.inner_cone = l.spot.innerConeAngle;
            g.outer_cone = l.spot.outerConeAngle;
            g.position = place(Point3(0, 0, 0));
            g.direction = turn(Vector3(0, 0, -1));
            if (l.range > 0)
                warn(
                    "light range (a rasterizer's cut-off) is ignored: light falls off as "
                    "1/d^2");
            if (g.type != "point" && g.type != "spot" && g.type != "directional")
                warn("light type '" + g.type + "' is not read");
            else if (std::isfinite(g.intensity) && g.intensity >= 0 &&
                     length(g.direction) > 0)
                out_->lights.push_back(g);
        }
        if (n.mesh >= 0) {
            if (n.mesh >= int(m_.meshes.size()))
                fail("node " + std::to_string(index) + ": mesh " +
                     std::to_string(n.mesh) + " does not exist");
            if (n.skin >= 0) warn("skins are not applied: skinned meshes rest unposed");
            uint32_t first = uint32_t(out_->mesh.indices.size());
            mesh(m_.meshes[n.mesh], n.mesh, world);
            out_->node_faces.push_back(
                {n.name, first, uint32_t(out_->mesh.indices.size()) - first});
        }
        for (int c : n.children) node(c, world, depth + 1);
    }

    // --- accessors ---

    static int components(int type) {
        switch (type) {
            case TINYGLTF_TYPE_SCALAR:
                return 1;
            case TINYGLTF_TYPE_VEC2:
                return 2;
            case TINYGLTF_TYPE_VEC3:
                return 3;
            case TINYGLTF_TYPE_VEC4:
                return 4;
            case TINYGLTF_TYPE_MAT2:
                return 4;
            case TINYGLTF_TYPE_MAT3:
                return 9;
            case TINYGLTF_TYPE_MAT4:
                return 16;
            default:
                return 0;
        }
    }
    static int component_size(int ct) {
        switch (ct) {
            case TINYGLTF_COMPONENT_TYPE_BYTE:
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                return 1;
            case TINYGLTF_COMPONENT_TYPE_SHORT:
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
                return 2;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            case TINYGLTF_COMPONENT_TYPE_FLOAT:
                return 4;
            default:
                return 0;
        }
    }
    static double decode(const unsigned char* p, int ct, bool normalized) {
        switch (ct) {
            case TINYGLTF_COMPONENT_TYPE_BYTE: {
                int8_t v;
                std::memcpy(&v, p, 1);
                return normalized ? std::max(v / 127.0, -1.0) : v;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                return normalized ? p[0] / 255.0 : p[0];
            case TINYGLTF_COMPONENT_TYPE_SHORT: {
                int16_t v;
                std::memcpy(&v, p, 2);
                return normalized ? std::max(v / 32767.0, -1.0) : v;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                uint16_t v;
                std::memcpy(&v, p, 2);
                return normalized ? v / 65535.0 : v;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
                uint32_t v;
                std::memcpy(&v, p, 4);
                return v;
            }
            default: {
                float v;
                std::memcpy(&v, p, 4);
                return v;
            }
        }
    }

    // The bytes `count` elements of `elem` bytes occupy in bufferView `bv` from `offset`
    // with `stride` (0: packed): checked to lie inside the view and its buffer.
    const unsigned char* view_bytes(int bv, uint64_t offset, uint64_t count,
                                    uint64_t elem, uint64_t* stride,
                                    const std::string& what) const {
        if (bv < 0 || bv >= int(m_.bufferViews.size()))
            fail(what + ": buffer view " + std::to_string(bv) + " does not exist");
        const tg::BufferView& v = m_.bufferViews[bv];
        if (v.buffer < 0 || v.buffer >= int(m_.buffers.size()))
            fail(what + ": buffer " + std::to_string(v.buffer) + " does not exist");
        const auto& data = m_.buffers[v.buffer].data;
        if (uint64_t(v.byteOffset) > data.size() ||
            uint64_t(v.byteLength) > data.size() - v.byteOffset)
            fail(what + ": buffer view " + std::to_string(bv) +
                 " runs past the end of buffer " + std::to_string(v.buffer) + " (" +
                 std::to_string(data.size()) + " bytes)");
        uint64_t s = *stride ? *stride : (v.byteStride ? v.byteStride : elem);
        if (s < elem)
            fail(what + ": byteStride " + std::to_string(s) +
                 " is smaller than an element (" + std::to_string(elem) + " bytes)");
        *stride = s;
        if (count > 0 && (offset > v.byteLength || elem > v.byteLength - offset ||
                          (count - 1) > (v.byteLength - offset - elem) / s))
            fail(what + ": " + std::to_string(count) +
                 " elements run past the end of buffer view " + std::to_string(bv) +
                 " (" + std::to_string(v.byteLength) + " bytes)");
        return data.data() + v.byteOffset + offset;
    }

    // Accessor `index` as doubles, n components per element; `allowed` lists the
    // accepted component counts.
    std::vector<double> accessor(int index, std::initializer_list<int> allowed, int* n,
                                 const std::string& what) {
        if (index < 0 || index >= int(m_.accessors.size()))
            fail(what + ": accessor " + std::to_string(index) + " does not exist");
        const tg::Accessor& a = m_.accessors[index];
        std::string w = what + " (accessor " + std::to_string(index) + ")";
        int nc = components(a.type), cs = component_size(a.componentType);
        if (nc == 0 || cs == 0) fail(w + ": unknown type or component type");
        if (std::find(allowed.begin(), allowed.end(), nc) == allowed.end())
            fail(w + ": unexpected element type with " + std::to_string(nc) +
                 " components");
        if (a.count > kMaxElements)
            fail(w + ": " + std::to_string(a.count) +
                 " elements is more than snell reads (2^28)");
        check_memory(uint64_t(a.count) * nc * sizeof(double), name_ + ": " + w);
        std::vector<double> out(size_t(a.count) * nc, 0.0);
        if (a.bufferView >= 0) {
            uint64_t stride = 0;
            const unsigned char* p = view_bytes(a.bufferView, a.byteOffset, a.count,
                                                uint64_t(nc) * cs, &stride, w);
            for (size_t i = 0; i < a.count; ++i)
                for (int c = 0; c < nc; ++c)
                    out[i * nc + c] =
                        decode(p + i * stride + c * cs, a.componentType, a.normalized);
        }
        if (a.sparse.isSparse) {
            uint64_t k = a.sparse.count < 0 ? UINT64_MAX : uint64_t(a.sparse.count);
            if (k > a.count)
                fail(w + ": sparse count " + std::to_string(a.sparse.count) +
                     " exceeds the accessor's count");
            int ict = a.sparse.indices.componentType, ics = component_size(ict);
            if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                fail(w + ": sparse indices must be unsigned integers");
            uint64_t is = uint64_t(ics), vs = uint64_t(nc) * cs;
            const unsigned char* ip = view_bytes(a.sparse.indices.bufferView,
                                                 std::max(a.sparse.indices.byteOffset, 0),
                                                 k, ics, &is, w + " sparse indices");
            const unsigned char* vp = view_bytes(a.sparse.values.bufferView,
                                                 std::max(a.sparse.values.byteOffset, 0),
                                                 k, vs, &vs, w + " sparse values");
            for (uint64_t j = 0; j < k; ++j) {
                double e = decode(ip + j * ics, ict, false);
                if (!(e < double(a.count)))
                    fail(w + ": sparse index " + std::to_string(uint64_t(e)) +
                         " is out of range (" + std::to_string(a.count) + " elements)");
                for (int c = 0; c < nc; ++c)
                    out[size_t(e) * nc + c] =
                        decode(vp + j * vs + c * cs, a.componentType, a.normalized);
            }
        }
        *n = nc;
        return out;
    }

    // --- meshes ---

    int slot(int material, bool colors) {
        auto key = std::make_pair(material, colors);
        if (auto it = slots_.find(key); it != slots_.end()) return it->second;
        int s = int(out_->slots.size());
        out_->slots.push_back({material, colors});
        slots_[key] = s;
        return s;
    }

    // A primitive's attributes and triangles, decoded once (a mesh placed by many
    // nodes is decoded for the first and copied for the others).
    struct Decoded {
        std::vector<double> p, nrm, uv, col, tan;
        int ncol = 0;
        std::vector<std::array<uint64_t, 3>> tris;
    };

    Decoded decode(const tg::Primitive& prim, int mode, const std::string& what) {
        auto attr = [&](const char* k) {
            auto it = prim.attributes.find(k);
            return it == prim.attributes.end() ? -1 : it->second;
        };
        Decoded d;
        int pos = attr("POSITION");
        if (pos < 0) fail(what + ": no POSITION attribute");
        int n = 0;
        d.p = accessor(pos, {3}, &n, what + " POSITION");
        size_t nv = d.p.size() / 3;
        if (int k = attr("NORMAL"); k >= 0) {
            d.nrm = accessor(k, {3}, &n, what + " NORMAL");
            if (d.nrm.size() != d.p.size())
                fail(what + ": NORMAL and POSITION counts differ");
        }
        // The uv set its material's textures name (TEXCOORD_0 without a material).
        int set = prim.material >= 0 && prim.material < int(out_->materials.size())
                      ? out_->materials[prim.material].uv_set
                      : 0;
        std::string texcoord = "TEXCOORD_" + std::to_string(set);
        if (set != 0 && attr(texcoord.c_str()) < 0) {
            warn(what + ": its material's textures use " + texcoord +
                 ", which it does not have; TEXCOORD_0 is read");
            texcoord = "TEXCOORD_0";
        }
        if (int k = attr(texcoord.c_str()); k >= 0) {
            d.uv = accessor(k, {2}, &n, what + " " + texcoord);
            if (d.uv.size() / 2 != nv)
                fail(what + ": " + texcoord + " and POSITION counts differ");
        }
        if (int k = attr("TANGENT"); k >= 0) {
            d.tan = accessor(k, {4}, &n, what + " TANGENT");
            if (d.tan.size() / 4 != nv)
                fail(what + ": TANGENT and POSITION counts differ");
        }
        if (int k = attr("COLOR_0"); k >= 0) {
            d.col = accessor(k, {3, 4}, &d.ncol, what + " COLOR_0");
            if (d.col.size() / d.ncol != nv)
                fail(what + ": COLOR_0 and POSITION counts differ");
        }
        std::vector<uint64_t> idx;
        if (prim.indices >= 0) {
            if (prim.indices >= int(m_.accessors.size()))
                fail(what + ": index accessor " + std::to_string(prim.indices) +
                     " does not exist");
            const tg::Accessor& ia = m_.accessors[prim.indices];
            if (ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                fail(what + ": indices must be unsigned integers");
            std::vector<double> v = accessor(prim.indices, {1}, &n, what + " indices");
            idx.reserve(v.size());
            for (double x : v) {
                if (!(x < double(nv)))
                    fail(what + ": index " + std::to_string(uint64_t(x)) +
                         " is out of range (" + std::to_string(nv) + " vertices)");
                idx.push_back(uint64_t(x));
            }
        } else {
            for (size_t i = 0; i < nv; ++i) idx.push_back(i);
        }
        // Triangles from the mode.
        auto& tris = d.tris;
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            tris.reserve(idx.size() / 3);
            for (size_t i = 0; i + 2 < idx.size(); i += 3)
                tris.push_back({idx[i], idx[i + 1], idx[i + 2]});
        } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            for (size_t i = 0; i + 2 < idx.size(); ++i)
                tris.push_back(
                    i % 2 ? std::array<uint64_t, 3>{idx[i + 1], idx[i], idx[i + 2]}
                          : std::array<uint64_t, 3>{idx[i], idx[i + 1], idx[i + 2]});
        } else {
            for (size_t i = 1; i + 1 < idx.size(); ++i)
                tris.push_back({idx[0], idx[i], idx[i + 1]});
        }
        return d;
    }

    void mesh(const tg::Mesh& mesh, int mesh_index, const Matrix4& world) {
        auto xf = Transform::from_matrix(world);
        if (!xf) {
            warn("a node with a singular transform (a zero scale) hides its mesh");
            return;
        }
        const auto& a = world.m;
        double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                     a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
        MeshData& out = out_->mesh;
        // Decoded primitives are kept while other nodes will place the same mesh.
        bool keep = --uses_left_[mesh_index] > 0;
        for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            const tg::Primitive& prim = mesh.primitives[pi];
            std::string what =
                "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(pi);
            int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
            if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
                mode != TINYGLTF_MODE_TRIANGLE_FAN) {
                warn("points and lines are not rendered (only triangles)");
                continue;
            }
            if (!prim.targets.empty()) warn("morph targets are not applied");
            auto key = std::make_pair(mesh_index, pi);
            auto it = decoded_.find(key);
            if (it == decoded_.end())
                it = decoded_.emplace(key, decode(prim, mode, what)).first;
            const Decoded& d = it->second;
            const std::vector<double>&p = d.p, &nrm = d.nrm, &uv = d.uv, &col = d.col,
                  &tan = d.tan;
            const int ncol = d.ncol;
            const auto& tris = d.tris;
            size_t nv = p.size() / 3;
            if (!tris.empty()) {
                uint64_t base = out.positions.size();
                if (base + nv > kMaxElements)
                    fail("the file has more than 2^28 vertices in all");
                for (size_t i = 0; i < nv; ++i)
                    out.positions.push_back(
                        (*xf)(Point3(p[i * 3], p[i * 3 + 1], p[i * 3 + 2])));
                // Normals for every vertex once a primitive has them: zero (the face's
                // own normal) where a primitive has none.
                if (!nrm.empty() && !any_normals_) out.normals.resize(base);
                any_normals_ = any_normals_ || !nrm.empty();
                if (any_normals_)
                    for (size_t i = 0; i < nv; ++i)
                        out.normals.push_back(
                            nrm.empty() ? Normal3(0, 0, 0)
                                        : (*xf)(Normal3(nrm[i * 3], nrm[i * 3 + 1],
                                                        nrm[i * 3 + 2])));
                // Tangents likewise: zero (the uvs' dp/du) where a primitive has none.
                if (!tan.empty() || !out.tangents.empty()) {
                    out.tangents.resize(base, {0, 0, 0, 1});
                    for (size_t i = 0; i < nv; ++i) {
                        if (tan.empty()) {
                            out.tangents.push_back({0, 0, 0, 1});
                            continue;
                        }
                        Vector3 t =
                            (*xf)(Vector3(tan[i * 4], tan[i * 4 + 1], tan[i * 4 + 2]));
                        // A mirroring node turns cross(n, t) to the other side.
                        double w = (tan[i * 4 + 3] < 0 ? -1 : 1) * (det < 0 ? -1 : 1);
                        out.tangents.push_back({t.x, t.y, t.z, w});
                    }
                }
                if (!uv.empty() || !out.uvs.empty()) {
                    out.uvs.resize(base, Point2{0, 0});
                    for (size_t i = 0; i < nv; ++i)
                        out.uvs.push_back(uv.empty()
                                              ? Point2{0, 0}
                                              : Point2{uv[i * 2], 1 - uv[i * 2 + 1]});
                }
                if (prim.material >= int(m_.materials.size()))
                    fail(what + ": material " + std::to_string(prim.material) +
                         " does not exist");
                int s = slot(std::max(prim.material, -1), !col.empty());
                // Corner colours once a primitive has them (white before and without).
                auto& corners = out_->corner_colors;
                auto& alphas = out_->corner_alphas;
                any_colors_ = any_colors_ || !col.empty();
                if (any_colors_) {
                    corners.resize(out.indices.size(), {Color(1), Color(1), Color(1)});
                    alphas.resize(out.indices.size(), {Color(1), Color(1), Color(1)});
                }
                for (const auto& t : tris) {
                    std::array<uint32_t, 3> f = {uint32_t(base + t[0]),
                                                 uint32_t(base + t[1]),
                                                 uint32_t(base + t[2])};
                    if (det < 0)
                        std::swap(f[1], f[2]);  // a mirroring node keeps faces outward
                    out.indices.push_back(f);
                    out.face_material.push_back(uint32_t(s));
                    if (!any_colors_) continue;
                    std::array<Color, 3> cc = {Color(1), Color(1), Color(1)}, ca = cc;
                    if (!col.empty()) {
                        const uint64_t ti[3] = {t[0], t[1], t[2]};
                        for (int k = 0; k < 3; ++k) {
                            uint64_t v = ti[det < 0 && k > 0 ? 3 - k : k];
                            cc[k] = {col[v * ncol], col[v * ncol + 1], col[v * ncol + 2]};
                            if (ncol == 4) ca[k] = Color(col[v * ncol + 3]);
                        }
                    }
                    corners.push_back(cc);
                    alphas.push_back(ca);
                }
            }
            if (!keep) decoded_.erase(key);
        }
    }

    const tg::Model& m_;
    std::string name_;
    GltfAsset* out_;
    std::vector<int> visits_;
    std::map<std::pair<int, bool>, int> slots_;
    std::vector<int> uses_left_;  // per mesh: the nodes that name it and are still ahead
    std::map<std::pair<int, size_t>, Decoded> decoded_;

  public:
    bool any_normals_ = false;
    bool any_colors_ = false;  // some primitive so far has COLOR_0
};

}  // namespace

GltfAsset read_gltf(const std::string& path, const std::string& display_name) {
    tg::TinyGLTF loader;
    loader.SetImageLoader(keep_image_bytes, nullptr);
    tg::Model model;
    std::string err, warn;
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw MeshError(display_name + ": cannot open the file");
    auto size = fs::file_size(path, ec);
    if (!ec) check_memory(size * 2, display_name);
    bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                            : loader.LoadASCIIFromFile(&model, &err, &warn, path);
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
        throw MeshError(display_name + ": " +
                        (err.empty() ? "not a glTF 2.0 file" : err));
    }
    GltfAsset asset;
    Reader reader(model, display_name, &asset);
    reader.run();
    if (!reader.any_normals_) asset.mesh.normals.clear();
    if (!asset.mesh.uvs.empty())
        asset.mesh.uvs.resize(asset.mesh.positions.size(), Point2{0, 0});
    return asset;
}

}  // namespace snell
