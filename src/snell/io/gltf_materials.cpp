// glTF 2.0 materials as snell's `principled` material (the metallic-roughness model of
// glTF's Appendix B), with the factors times their textures, vertex colours, the normal
// map with its scale, emission and KHR_materials_transmission / _ior /
// _emissive_strength / _specular / _clearcoat.
#include <cmath>
#include <map>

#include "snell/image/image_io.h"
#include "snell/io/gltf_reader.h"
#include "snell/io/object_builder.h"
#include "snell/shading/texture.h"

namespace snell {

namespace {

TextureWrap wrap_of(int gl) {
    if (gl == 33071) return TextureWrap::kClamp;
    if (gl == 33648) return TextureWrap::kMirror;
    return TextureWrap::kRepeat;
}

// KHR_texture_transform as the affine map of (s, t): translate * rotate * scale.
std::array<double, 6> st_map(const GltfTextureRef& t) {
    double c = std::cos(t.rotation), s = std::sin(t.rotation);
    return {c * t.scale[0], -s * t.scale[1], t.offset[0],
            s * t.scale[0], c * t.scale[1],  t.offset[1]};
}

}  // namespace

void ObjectBuilder::gltf_materials(const Source& src, const YAML::Node& where,
                                   const GltfAsset& asset, MeshData* mesh) {
    std::map<std::pair<int, bool>, std::shared_ptr<const Image>> images, alphas;
    auto image = [&](int i, bool srgb) {
        auto& im = images[{i, srgb}];
        if (!im) {
            try {
                im = std::make_shared<const Image>(
                    decode_image(asset.images[i].bytes, asset.images[i].name, srgb));
            } catch (const ImageError& e) {
                fail_at(src, where, std::string("mesh.file: ") + e.what());
            }
        }
        return im;
    };
    auto texture = [&](const GltfTextureRef& t, bool srgb) -> TexturePtr {
        return std::make_shared<MappedImageTexture>(image(t.image, srgb), st_map(t),
                                                    wrap_of(t.wrap_s), wrap_of(t.wrap_t));
    };
    auto alpha_texture = [&](const GltfTextureRef& t) -> TexturePtr {
        auto& im = alphas[{t.image, false}];
        if (!im) {
            try {
                im = std::make_shared<const Image>(decode_alpha(
                    asset.images[t.image].bytes, asset.images[t.image].name));
            } catch (const ImageError& e) {
                fail_at(src, where, std::string("mesh.file: ") + e.what());
            }
        }
        return std::make_shared<MappedImageTexture>(im, st_map(t), wrap_of(t.wrap_s),
                                                    wrap_of(t.wrap_t));
    };
    auto colors =
        std::make_shared<const std::vector<std::array<Color, 3>>>(asset.corner_colors);
    auto vertex_alphas =
        std::make_shared<const std::vector<std::array<Color, 3>>>(asset.corner_alphas);
    bool vertex_alpha = false;  // some COLOR_0 alpha below 1
    for (const auto& a : asset.corner_alphas)
        for (const Color& c : a) vertex_alpha = vertex_alpha || c.r < 1;
    for (const GltfAsset::Slot& slot : asset.slots) {
        if (slot.material < 0) {
            mesh->materials.push_back(nullptr);
            continue;
        }
        const GltfMaterial& g = asset.materials[slot.material];
        TexturePtr base = constant_texture(g.base_color);
        if (g.base_color_texture)
            base = std::make_shared<ProductTexture>(texture(g.base_color_texture, true),
                                                    base);
        if (slot.vertex_colors)
            base = std::make_shared<ProductTexture>(
                base, std::make_shared<VertexColorTexture>(colors));
        FloatTexture metallic(g.metallic), rough(g.roughness), trans(g.transmission);
        if (g.metallic_roughness_texture) {
            TexturePtr mr = std::make_shared<ProductTexture>(
                texture(g.metallic_roughness_texture, false),
                constant_texture(Color(1, g.roughness, g.metallic)));
            rough = FloatTexture(mr, 1);
            metallic = FloatTexture(mr, 2);
        }
        if (g.transmission_texture && g.transmission > 0)
            trans = FloatTexture(
                std::make_shared<ProductTexture>(texture(g.transmission_texture, false),
                                                 constant_texture(Color(g.transmission))),
                0);
        auto m =
            std::make_shared<PrincipledMaterial>(base, metallic, rough, trans, g.ior);
        // A texture's channel times its factor.
        auto scaled = [&](const GltfTextureRef& t, double factor, int channel) {
            return FloatTexture(std::make_shared<ProductTexture>(
                                    texture(t, false), constant_texture(Color(factor))),
                                channel);
        };
        m->specular = g.specular;
        if (g.specular_color != Color(1) || g.specular_color_texture) {
            m->specular_color = constant_texture(g.specular_color);
            if (g.specular_color_texture)
                m->specular_color = std::make_shared<ProductTexture>(
                    texture(g.specular_color_texture, true), m->specular_color);
        }
        m->clearcoat = g.clearcoat;
        if (g.clearcoat_texture && g.clearcoat > 0)
            m->clearcoat = scaled(g.clearcoat_texture, g.clearcoat, 0);
        m->clearcoat_roughness = g.clearcoat_roughness;
        if (g.clearcoat_roughness_texture)
            m->clearcoat_roughness =
                scaled(g.clearcoat_roughness_texture, g.clearcoat_roughness, 1);
        m->chapter = principled_chapter_model(m->chapter, base, metallic.average(),
                                              trans.average(), rough.average(), g.ior);
        Color e = g.emissive * g.emissive_strength;
        if (!e.is_black()) {
            TexturePtr et = constant_texture(e);
            if (g.emissive_texture)
                et = std::make_shared<ProductTexture>(texture(g.emissive_texture, true),
                                                      et);
            m->emission = et;
            m->chapter.emission = et->average();
        }
        // KHR_materials_volume: Beer-Lambert absorption inside a transmissive solid.
        if (g.transmission > 0) m->chapter.absorption = g.absorption;
        m->two_sided = g.double_sided;
        // COLOR_0's alpha multiplies the base colour's, as its colour does.
        bool with_vertex_alpha = slot.vertex_colors && vertex_alpha;
        bool solid = !g.base_color_texture && !with_vertex_alpha &&
                     (g.alpha_mode == "MASK" ? g.alpha >= g.alpha_cutoff : g.alpha >= 1);
        if (g.alpha_mode != "OPAQUE" && !solid && m->emission) {
            warn_at(
                src, where,
                "material '" + g.name +
                    "': an emitting material is not cut out; its alphaMode is ignored");
            solid = true;
        }
        if (g.alpha_mode != "OPAQUE" && !solid) {  // MASK: cut at the cutoff; BLEND: odds
            TexturePtr at = constant_texture(Color(g.alpha));
            if (g.base_color_texture)
                at = std::make_shared<ProductTexture>(alpha_texture(g.base_color_texture),
                                                      at);
            if (with_vertex_alpha)
                at = std::make_shared<ProductTexture>(
                    at, std::make_shared<VertexColorTexture>(vertex_alphas));
            FloatTexture a(at, 0);
            m->alpha_mask = std::make_shared<AlphaMask>(
                a, g.alpha_mode == "MASK" ? g.alpha_cutoff : -1.0);
        }
        if (g.normal_texture) {
            double k = g.normal_scale;
            m->normal_map = std::make_shared<AffineTexture>(
                texture(g.normal_texture, false), Color(k, k, 1),
                Color(0.5 - 0.5 * k, 0.5 - 0.5 * k, 0));
            m->normal_map_uv_frame =
                true;  // glTF's bitangent follows the uvs' handedness
        }
        m->name = g.name;
        mesh->materials.push_back(m.get());
        scene_->materials.push_back(m);
    }
}

}  // namespace snell
