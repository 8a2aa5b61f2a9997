// Materials and textures from their scene descriptions (ObjectBuilder's half that reads
// `materials:` and `material:`): the chapter's material, the physically based types, and
// each type's reading under the chapter's local model for the Whitted integrator.
#include <algorithm>
#include <filesystem>

#include "snell/image/image_io.h"
#include "snell/io/object_builder.h"
#include "snell/shading/fresnel.h"
#include "snell/shading/measured.h"
#include "snell/shading/metals.h"
#include "snell/shading/noise.h"
#include "snell/spectrum/color_space.h"
#include "snell/spectrum/spectrum.h"

namespace snell {
namespace fs = std::filesystem;

namespace {

// The Phong exponent whose lobe is about as wide as a Trowbridge-Reitz lobe of alpha
// (Walter et al. 2007's correspondence 2 / alpha^2 - 2), for the Whitted reading.
double phong_exponent(double alpha) {
    return std::clamp(2 / std::max(alpha * alpha, 1e-4) - 2, 1.0, 10000.0);
}

double f0_of(double ior) { return (ior - 1) * (ior - 1) / ((ior + 1) * (ior + 1)); }

// The chapter's reading of a Lambertian surface of reflectance r: its diffuse and
// ambient terms in that colour.
void read_as_lambertian(ChapterModel* c, const TexturePtr& r) {
    c->color = r;
    c->diffuse = 1;
    c->ambient = 1;
}

}  // namespace

// --- the material types: one entry each, the name written once ---

const std::vector<ObjectBuilder::MaterialType>& ObjectBuilder::material_types() {
    static const std::vector<MaterialType> types = {
        {"phong", &ObjectBuilder::create_phong},
        {"diffuse", &ObjectBuilder::create_diffuse},
        {"conductor", &ObjectBuilder::create_conductor},
        {"dielectric", &ObjectBuilder::create_dielectric},
        {"plastic", &ObjectBuilder::create_plastic},
        {"mix", &ObjectBuilder::create_mix},
        {"principled", &ObjectBuilder::create_principled},
        {"coated_diffuse", &ObjectBuilder::create_coated},
        {"coated_conductor", &ObjectBuilder::create_coated},
        {"interface", &ObjectBuilder::create_interface},
        {"diffuse_transmission", &ObjectBuilder::create_diffuse_transmission},
        {"measured", &ObjectBuilder::create_measured},
    };
    return types;
}

const ObjectBuilder::MaterialType* ObjectBuilder::find_material_type(
    const std::string& name) {
    return find_named(material_types(), name);
}

const std::vector<std::string>& material_type_names() {
    static const std::vector<std::string> names =
        names_of(ObjectBuilder::material_types());
    return names;
}

// A microfacet material's `roughness`, and its u and v roughness (each the common one
// unless given).
FloatTexture ObjectBuilder::roughness_pair(Params& p, double def, FloatTexture* u,
                                           FloatTexture* v) {
    FloatTexture r = float_texture(p, "roughness", def);
    *u = p.has("roughness_u") ? float_texture(p, "roughness_u", def) : r;
    *v = p.has("roughness_v") ? float_texture(p, "roughness_v", def) : r;
    return r;
}

std::shared_ptr<Material> ObjectBuilder::create_phong(MaterialBuild& mb) {
    const Source& src = mb.src;
    Params& p = mb.p;
    ChapterModel& c = mb.chapter;
    std::shared_ptr<Material> m;
    auto pm = std::make_shared<PhongMaterial>();
    ChapterModel& k = pm->chapter;
    if (YAML::Node cn = p.get("color"); cn.IsDefined())
        k.color = read_texture(src, cn, "color", true);
    k.ambient = p.non_negative("ambient", k.ambient);
    k.diffuse = p.non_negative("diffuse", k.diffuse);
    k.specular = p.non_negative("specular", k.specular);
    k.specular_color = p.color("specular_color", k.specular_color);
    k.shininess = p.non_negative("shininess", k.shininess);
    k.reflect = p.color("reflect", k.reflect);
    k.transmit = p.color("transmit", k.transmit);
    k.ior = p.positive("ior", k.ior);
    k.fresnel = p.boolean("fresnel", k.fresnel);
    k.opacity = p.number("opacity", std::clamp(1 - k.transmit.average(), 0.0, 1.0));
    if (k.opacity < 0 || k.opacity > 1) p.fail("opacity", "expected a number in [0, 1]");
    k.absorption = p.color("absorption", k.absorption);
    k.emission = p.color("emission", k.emission);
    if (!k.emission.is_black()) pm->emission = constant_texture(k.emission);
    m = pm;
    c = k;
    return m;
}

std::shared_ptr<Material> ObjectBuilder::create_diffuse(MaterialBuild& mb) {
    Params& p = mb.p;
    ChapterModel& c = mb.chapter;
    TexturePtr r = color_texture(p, "reflectance", Color(0.8));
    read_as_lambertian(&c, r);
    return std::make_shared<DiffuseMaterial>(r);
}

std::shared_ptr<Material> ObjectBuilder::create_diffuse_transmission(MaterialBuild& mb) {
    Params& p = mb.p;
    ChapterModel& c = mb.chapter;
    TexturePtr r = color_texture(p, "reflectance", Color(0.25));
    TexturePtr t = color_texture(p, "transmittance", Color(0.25));
    read_as_lambertian(&c, r);  // the chapter's reading: the reflection
    return std::make_shared<DiffuseTransmissionMaterial>(r, t);
}

std::shared_ptr<Material> ObjectBuilder::create_conductor(MaterialBuild& mb) {
    Params& p = mb.p;
    ChapterModel& c = mb.chapter;
    std::shared_ptr<Material> m;
    TexturePtr te, tk, refl;
    std::string metal_name;
    if (p.has("reflectance")) {
        if (p.has("metal") || p.has("eta") || p.has("k"))
            p.fail("reflectance", "give 'reflectance' or the index, not both");
        refl = color_texture(p, "reflectance", Color(1));
        Color k;
        for (int i = 0; i < 3; ++i) {
            double v = std::clamp(refl->average()[i], 0.0, 0.9999);
            k[i] = 2 * std::sqrt(v) / std::sqrt(1 - v);
        }
        te = constant_texture(Color(1));
        tk = constant_texture(k);  // the chapter's reading: the mean colour's metal
    } else if (p.has("metal")) {
        std::string metal = p.choice("metal", "Cu", metal_names());
        if (p.has("eta") || p.has("k"))
            p.fail("metal", "give either 'metal' or 'eta' and 'k', not both");
        auto rgb = metal_rgb(metal);
        te = constant_texture(rgb->eta);
        tk = constant_texture(rgb->k);
        metal_name = metal;
    } else if (p.has("eta") || p.has("k")) {
        te = color_texture(p, "eta", Color(1));
        tk = color_texture(p, "k", Color(0));
    } else {
        auto rgb = metal_rgb("Cu");  // pbrt-v4's default conductor
        te = constant_texture(rgb->eta);
        tk = constant_texture(rgb->k);
        metal_name = "Cu";
    }
    FloatTexture ru, rv;
    FloatTexture r = roughness_pair(p, 0, &ru, &rv);
    auto cm = std::make_shared<ConductorMaterial>(te, tk, ru, rv);
    cm->beckmann = p.choice("distribution", "ggx", {"ggx", "beckmann"}) == "beckmann";
    cm->reflectance = refl;
    cm->set_metal(metal_name);
    m = cm;
    Color f0 = fresnel_complex(1.0, te->average(), tk->average());
    c.color = constant_texture(f0);
    c.diffuse = 0;
    c.ambient = 1;
    if (std::max(ru.average(), rv.average()) < 1e-3) {
        c.reflect = f0;
    } else {
        c.specular = 1;
        c.specular_color = f0;
        c.shininess = phong_exponent(r.average());
    }
    return m;
}

std::shared_ptr<Material> ObjectBuilder::create_dielectric(MaterialBuild& mb) {
    Params& p = mb.p;
    ChapterModel& c = mb.chapter;
    std::shared_ptr<Material> m;
    std::optional<Dispersion> dispersion;
    double ior = dielectric_ior(p, 1.5, &dispersion);
    FloatTexture ru, rv;
    roughness_pair(p, 0, &ru, &rv);
    bool thin = p.boolean("thin", false);
    TexturePtr tint = p.has("tint") ? color_texture(p, "tint", Color(1)) : nullptr;
    auto dm = std::make_shared<DielectricMaterial>(ior, ru, rv, thin, tint);
    dm->beckmann = p.choice("distribution", "ggx", {"ggx", "beckmann"}) == "beckmann";
    if (dispersion) {
        dm->set_dispersion(*dispersion);
        scene_->spectral_used = true;
    }
    dm->chapter.absorption = p.color("absorption", Color(0));
    c.absorption = dm->chapter.absorption;
    m = dm;
    c.color = constant_texture(Color(1));
    c.diffuse = 0;
    c.ambient = 0;
    c.reflect = Color(1);
    c.transmit = tint ? tint->average() : Color(1);
    c.ior = thin ? 1 : ior;
    c.fresnel = true;
    c.opacity = 0;
    return m;
}

std::shared_ptr<Material> ObjectBuilder::create_interface(MaterialBuild& mb) {
    ChapterModel& c = mb.chapter;
    std::shared_ptr<Material> m;
    m = std::make_shared<InterfaceMaterial>();
    scene_->media_used = true;  // a boundary only volpath crosses
    c = m->chapter;
    return m;
}

std::shared_ptr<Material> ObjectBuilder::create_measured(MaterialBuild& mb) {
    const Source& src = mb.src;
    Params& p = mb.p;
    YAML::Node f = p.require("file");
    std::string file = p.string("file");
    fs::path path = fs::path(src.dir) / file;
    std::shared_ptr<const MeasuredBrdf> brdf;
    try {
        brdf = MeasuredBrdf::load(path.string());
    } catch (const InputError& e) {
        // The reader's message names the file; here the scene's place names it.
        std::string why = e.what(), prefix = path.string() + ": error: ";
        if (why.rfind(prefix, 0) == 0) why = why.substr(prefix.size());
        fail_at(src, f, "measured.file: cannot load '" + file + "': " + why);
    }
    // The chapter's reading: a Lambertian surface of the measured albedo.
    read_as_lambertian(&mb.chapter, constant_texture(brdf->albedo()));
    return std::make_shared<MeasuredMaterial>(brdf);
}

std::shared_ptr<Material> ObjectBuilder::create_plastic(MaterialBuild& mb) {
    Params& p = mb.p;
    ChapterModel& c = mb.chapter;
    std::shared_ptr<Material> m;
    TexturePtr r = color_texture(p, "reflectance", Color(0.8));
    double ior = index_of_refraction(p, 1.5);
    FloatTexture rough = float_texture(p, "roughness", 0);
    m = std::make_shared<PlasticMaterial>(r, ior, rough);
    read_as_lambertian(&c, r);
    if (rough.average() < 1e-3) {
        c.reflect = Color(f0_of(ior));
    } else {
        c.specular = f0_of(ior);
        c.shininess = phong_exponent(rough.average());
    }
    return m;
}

std::shared_ptr<Material> ObjectBuilder::create_coated(MaterialBuild& mb) {
    Params& p = mb.p;
    const std::string& type = mb.type;
    ChapterModel& c = mb.chapter;
    std::shared_ptr<Material> m;
    // pbrt-v4's coated materials: the coat's index, roughness and layer, then the
    // base.
    CoatedMaterial::Coat coat;
    coat.ior = index_of_refraction(p, 1.5);
    bool diffuse = type == "coated_diffuse";
    const std::string rk = diffuse ? "roughness" : "coat_roughness";
    coat.ru = float_texture(p, rk, 0);
    coat.rv = coat.ru;
    coat.thickness = p.non_negative("thickness", 0.01);
    coat.max_depth = static_cast<int>(p.integer("max_depth", 10, 1, 1000));
    coat.samples = static_cast<int>(p.integer("samples", 1, 1, 1000));
    coat.pbrt_weights = p.boolean("pbrt_weights", false);
    double coat_rough = coat.ru.average();
    Color f0;
    if (diffuse) {
        TexturePtr r = color_texture(p, "reflectance", Color(0.5));
        m = std::make_shared<CoatedMaterial>(coat, r);
        c.color = r;
        c.diffuse = 1;
        f0 = Color(f0_of(coat.ior));
    } else {
        TexturePtr te, tk;
        std::string metal_name;
        bool schlick = false;
        if (p.has("reflectance")) {
            if (p.has("metal") || p.has("eta") || p.has("k"))
                p.fail("reflectance", "give 'reflectance' or the index, not both");
            te = color_texture(p, "reflectance", Color(1));
            tk = constant_texture(Color(0));
            schlick = true;
        } else if (p.has("eta") || p.has("k")) {
            if (p.has("metal"))
                p.fail("metal", "give either 'metal' or 'eta' and 'k', not both");
            te = color_texture(p, "eta", Color(1));
            tk = color_texture(p, "k", Color(0));
        } else {
            metal_name = p.choice("metal", "Cu", metal_names());
            auto rgb = metal_rgb(metal_name);
            te = constant_texture(rgb->eta);
            tk = constant_texture(rgb->k);
        }
        FloatTexture ru, rv;
        roughness_pair(p, 0, &ru, &rv);
        m = std::make_shared<CoatedMaterial>(coat, te, tk, schlick, metal_name, ru, rv);
        if (schlick) {
            double r = std::clamp(te->average().average(), 0.0, 0.9999);
            f0 = fresnel_complex(1.0, Color(1 / coat.ior),
                                 Color(2 * std::sqrt(r / (1 - r)) / coat.ior));
        } else {
            f0 = fresnel_complex(1.0, te->average() / coat.ior, tk->average() / coat.ior);
        }
        c.color = constant_texture(f0);
        c.diffuse = 0;
    }
    c.ambient = 1;
    if (coat_rough < 1e-3) {
        c.reflect = diffuse ? f0 : Color(std::max(f0.average(), f0_of(coat.ior)));
    } else {
        c.specular = diffuse ? f0.average() : 1;
        c.specular_color = diffuse ? Color(1) : f0;
        c.shininess = phong_exponent(coat_rough);
    }
    return m;
}

std::shared_ptr<Material> ObjectBuilder::create_mix(MaterialBuild& mb) {
    const Source& src = mb.src;
    Params& p = mb.p;
    ChapterModel& c = mb.chapter;
    std::shared_ptr<Material> m;
    YAML::Node list = p.require("materials");
    if (!list.IsSequence() || list.size() != 2)
        fail_at(src, list,
                "mix.materials: expected a list of two material names, found " +
                    describe(list));
    const Material* a = material(src, list[0]);
    const Material* b = material(src, list[1]);
    FloatTexture amount = float_texture(p, "amount", 0.5);
    double t = amount.average();
    if (t < 0 || t > 1) p.fail("amount", "expected an amount in [0, 1]");
    m = std::make_shared<MixMaterial>(a, b, amount);
    c = (t < 0.5 ? a : b)->chapter;
    return m;
}

std::shared_ptr<Material> ObjectBuilder::create_principled(MaterialBuild& mb) {
    Params& p = mb.p;
    ChapterModel& c = mb.chapter;
    std::shared_ptr<Material> m;
    TexturePtr base = color_texture(p, "base_color", Color(0.8));
    FloatTexture metallic = float_texture(p, "metallic", 0);
    FloatTexture rough = float_texture(p, "roughness", 0.5);
    FloatTexture trans = float_texture(p, "transmission", 0);
    double ior = index_of_refraction(p, 1.5);
    for (const char* k : {"metallic", "transmission", "roughness"}) {
        double v = (std::string(k) == "metallic"       ? metallic
                    : std::string(k) == "transmission" ? trans
                                                       : rough)
                       .average();
        if (v < 0 || v > 1) p.fail(k, "expected a number in [0, 1]");
    }
    auto pm = std::make_shared<PrincipledMaterial>(base, metallic, rough, trans, ior);
    pm->specular = float_texture(p, "specular", 1);
    if (p.has("specular_color"))
        pm->specular_color = color_texture(p, "specular_color", Color(1));
    pm->clearcoat = float_texture(p, "clearcoat", 0);
    pm->clearcoat_roughness = float_texture(p, "clearcoat_roughness", 0);
    for (const char* k : {"specular", "clearcoat", "clearcoat_roughness"}) {
        const FloatTexture& f = std::string(k) == "specular"    ? pm->specular
                                : std::string(k) == "clearcoat" ? pm->clearcoat
                                                                : pm->clearcoat_roughness;
        if (f.average() < 0 || f.average() > 1) p.fail(k, "expected a number in [0, 1]");
    }
    if (pm->specular_color) {
        Color a = pm->specular_color->average();
        if (std::min({a.r, a.g, a.b}) < 0)
            p.fail("specular_color", "expected a colour that is not negative");
    }
    m = pm;
    c = principled_chapter_model(c, base, metallic.average(), trans.average(),
                                 rough.average(), ior);
    return m;
}

ChapterModel principled_chapter_model(ChapterModel c, const TexturePtr& base, double mt,
                                      double tr, double a, double ior) {
    Color b = base->average();
    c.color = base;
    c.diffuse = (1 - mt) * (1 - tr);
    c.ambient = 1;
    c.specular = a > 0.03 ? 1 : 0;
    c.specular_color = b * mt + Color(f0_of(ior)) * (1 - mt);
    c.shininess = phong_exponent(a * a);
    if (a <= 0.03) c.reflect = b * mt + Color(f0_of(ior)) * (1 - mt);
    c.transmit = b * ((1 - mt) * tr);
    c.ior = ior;
    c.fresnel = tr > 0;
    c.opacity = 1 - (1 - mt) * tr;
    return c;
}

void ObjectBuilder::build_materials() {
    for (const auto& [name, n] : material_nodes_) named_material(n.src, n.key, name);
}

const Material* ObjectBuilder::named_material(const Source& src, const YAML::Node& where,
                                              const std::string& name) {
    if (auto it = materials_.find(name); it != materials_.end()) return it->second.get();
    auto node = material_nodes_.find(name);
    if (node == material_nodes_.end())
        fail_at(src, where,
                "undefined material '" + name + "'" +
                    suggestion(name, keys_of_named(material_nodes_)));
    if (std::find(materials_open_.begin(), materials_open_.end(), name) !=
        materials_open_.end())
        fail_at(src, where, "material loop: '" + name + "' mixes itself");
    materials_open_.push_back(name);
    auto m = read_material(node->second.src, node->second.value, name);
    materials_open_.pop_back();
    materials_[name] = m;
    scene_->materials.push_back(m);
    return m.get();
}

const Material* ObjectBuilder::material(const Source& src, const YAML::Node& node) {
    if (node.IsScalar()) return named_material(src, node, node.Scalar());
    auto m = read_material(src, node, "");
    scene_->materials.push_back(m);
    return m.get();
}

std::shared_ptr<Material> ObjectBuilder::read_material(const Source& src,
                                                       const YAML::Node& node,
                                                       const std::string& name) {
    std::string what = name.empty() ? "material" : "material '" + name + "'";
    Params p(src, node, what);
    std::string type = p.choice("type", "phong", material_type_names());
    ChapterModel c;  // the Whitted integrator's reading of the non-chapter types
    MaterialBuild build{src, p, type, c};
    std::shared_ptr<Material> m = (this->*find_material_type(type)->create)(build);
    if (type != "phong") {
        // Every type may emit; the chapter's model adds the mean as a local term.
        if (p.has("emission")) {
            TexturePtr e = color_texture(p, "emission", Color(0));
            if (!e->average().is_black() || !e->constant()) m->emission = e;
            c.emission = e->average();
        }
        m->chapter = c;
    }
    if (p.has("alpha")) {  // a cut-out, on any type and any surface
        FloatTexture a = float_texture(p, "alpha", 1);
        double cutoff = p.number("alpha_cutoff", -1);
        if (p.has("alpha_cutoff") && !(cutoff >= 0 && cutoff <= 1))
            p.fail("alpha_cutoff", "expected a number in [0, 1]");
        if (const Color* k = a.constant(); !k || a.pick(*k) < 1)
            m->alpha_mask = std::make_shared<AlphaMask>(a, cutoff);
    } else if (p.has("alpha_cutoff")) {
        p.fail("alpha_cutoff", "needs an 'alpha' to cut");
    }
    if (m->alpha_mask && m->emission) {
        // Lights sample the whole surface, holes included: a cut-out light would give
        // next-event estimation more light than the hits that reach it see.
        warn_at(src, p.get("alpha"),
                what + ": an emitting material is not cut out; 'alpha' is ignored");
        m->alpha_mask = nullptr;
    }
    if (YAML::Node sn = p.get("emission_spectrum"); sn.IsDefined()) {
        // The emission (a tint and scale, 1 when absent) times the spectrum's sRGB.
        std::string error;
        SpectrumPtr spectrum =
            named_light_spectrum(p.string("emission_spectrum"), &error);
        if (!spectrum) fail_at(src, sn, "emission_spectrum: " + error);
        Color rgb = xyz_to_rgb(ColorSpace::kSrgb) * spectrum_to_xyz(*spectrum);
        m->emission = std::make_shared<ProductTexture>(
            m->emission ? m->emission : constant_texture(Color(1)),
            constant_texture(rgb));
        m->emission_spectrum = spectrum;
        m->emission_spectrum_rgb = rgb;
        m->chapter.emission = m->emission->average();
        scene_->spectral_used = true;
    }
    m->name = name;
    m->two_sided = p.boolean("two_sided", false);
    if (YAML::Node n = p.get("normal_map"); n.IsDefined()) {
        if (p.has("bump")) p.fail("bump", "give either 'normal_map' or 'bump', not both");
        if (n.IsScalar()) {
            m->normal_map = std::make_shared<ImageTexture>(
                load_image(src, n, n.Scalar(), /*srgb=*/false));
        } else {
            m->normal_map = read_texture(src, n, "normal_map", true, /*srgb=*/false);
        }
    }
    if (YAML::Node f = p.get("normal_map_frame"); f.IsDefined()) {
        std::string frame = p.string("normal_map_frame");
        if (frame != "tangent" && frame != "uv")
            p.fail("normal_map_frame", "expected 'tangent' or 'uv'");
        m->normal_map_uv_frame = frame == "uv";
    }
    if (p.has("bump")) m->bump = float_texture(p, "bump", 0);
    p.finish();
    return m;
}

double ObjectBuilder::index_of_refraction(Params& p, double def) {
    double ior = p.number("ior", def);
    if (!(ior >= 1))
        p.fail("ior",
               "expected an index of refraction >= 1, found " + describe(p.get("ior")));
    return ior;
}

double ObjectBuilder::dielectric_ior(Params& p, double def,
                                     std::optional<Dispersion>* dispersion) {
    YAML::Node n = p.get("ior");
    const Source& src = p.source();
    if (!n.IsDefined()) return def;
    if (n.IsScalar()) {
        if (auto g = named_glass(n.Scalar())) {
            *dispersion = g;
            return g->n_d();
        }
        double v = 0;
        if (!YAML::convert<double>::decode(n, v)) {
            std::string names;
            for (const auto& g : glass_names()) names += (names.empty() ? "" : ", ") + g;
            fail_at(src, n,
                    "ior: expected an index of refraction, a named glass (" + names +
                        "), {sellmeier: [B1, B2, B3, C1, C2, C3]} or {cauchy: [A, B]}, "
                        "found " +
                        describe(n));
        }
        return index_of_refraction(p, def);
    }
    if (!n.IsMap() || n.size() != 1)
        fail_at(src, n,
                "ior: expected a number, a named glass, {sellmeier: [B1, B2, B3, C1, C2, "
                "C3]} or {cauchy: [A, B]}, found " +
                    describe(n));
    std::string law = n.begin()->first.as<std::string>("");
    YAML::Node c = n.begin()->second;
    Dispersion d;
    size_t count = 0;
    if (law == "sellmeier") {
        d.law = Dispersion::Law::kSellmeier, count = 6;
    } else if (law == "cauchy") {
        d.law = Dispersion::Law::kCauchy, count = 2;
    } else if (law == "table") {
        // [nm, n, nm, n, ...], nm increasing.
        if (!c.IsSequence() || c.size() < 4 || c.size() % 2 != 0)
            fail_at(
                src, c,
                "ior.table: expected pairs [nm, n, nm, n, ...] (at least two), found " +
                    describe(c));
        d.law = Dispersion::Law::kTable;
        for (size_t i = 0; i < c.size(); ++i) {
            double v = read_number(src, c[i], "ior.table");
            if (i % 2 == 0 && i > 0 && !(v > d.table[i - 2]))
                fail_at(src, c[i], "ior.table: the wavelengths must increase");
            d.table.push_back(v);
        }
        if (std::string why = dispersion_problem(d); !why.empty())
            fail_at(src, c, "ior.table: " + why);
        *dispersion = d;
        return d.n_d();
    } else {
        fail_at(src, n.begin()->first,
                "ior: unknown dispersion law '" + law +
                    "' (expected sellmeier, cauchy or table)");
    }
    if (!c.IsSequence() || c.size() != count)
        fail_at(src, c,
                "ior." + law + ": expected a list of " + std::to_string(count) +
                    " numbers (" +
                    (count == 6 ? "B1, B2, B3, C1, C2, C3 with C in um^2"
                                : "A, B with B in um^2") +
                    "), found " + describe(c));
    for (size_t i = 0; i < count; ++i) d.c[i] = read_number(src, c[i], "ior." + law);
    if (std::string why = dispersion_problem(d); !why.empty())
        fail_at(src, c, "ior." + law + ": " + why);
    *dispersion = d;
    return d.n_d();
}

TexturePtr ObjectBuilder::color_texture(Params& p, const std::string& key,
                                        const Color& def) {
    YAML::Node n = p.get(key);
    if (!n.IsDefined()) return constant_texture(def);
    return read_texture(p.source(), n, key, true);
}

FloatTexture ObjectBuilder::float_texture(Params& p, const std::string& key, double def) {
    YAML::Node n = p.get(key);
    if (!n.IsDefined()) return FloatTexture(def);
    FloatTexture t;
    if (n.IsScalar()) {
        t = FloatTexture(read_number(p.source(), n, key));
    } else {
        t = FloatTexture(read_texture(p.source(), n, key, true));
    }
    bool non_negative = key.rfind("roughness", 0) == 0 || key == "amount";
    if (non_negative && t.constant() && t.average() < 0)
        fail_at(p.source(), n, key + ": expected a number >= 0, found " + describe(n));
    return t;
}

std::shared_ptr<const Image> ObjectBuilder::load_image(const Source& src,
                                                       const YAML::Node& where,
                                                       const std::string& file, bool srgb,
                                                       double gamma) {
    fs::path path = fs::path(src.dir) / file;
    std::string key = path.string() + (srgb ? "" : "#linear");
    if (gamma > 0) key = path.string() + "#gamma" + std::to_string(gamma);
    auto it = images_.find(key);
    if (it != images_.end()) return it->second;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        fail_at(src, where,
                "cannot read the image '" + path.string() + "': no such file");
    try {
        auto im = std::make_shared<Image>(read_image(path.string(), srgb && gamma <= 0));
        std::string format = image_format_for(path.string());
        if (gamma > 0 && (format == "png" || format == "jpg"))  // 8-bit values only
            for (Color& c : im->pixels)
                c = {std::pow(c.r, gamma), std::pow(c.g, gamma), std::pow(c.b, gamma)};
        images_.emplace(key, im);
        return im;
    } catch (const ImageError& e) {
        fail_at(src, where, std::string("image: ") + e.what());
    }
}

TexturePtr ObjectBuilder::read_texture(const Source& src, const YAML::Node& node,
                                       const std::string& what, bool allow, bool srgb) {
    if (!node.IsMap() || !allow) return constant_texture(read_color(src, node, what));
    Params p(src, node, what + " texture");
    std::string type = p.choice("type", "",
                                {"checker", "stripes", "image", "mix", "product",
                                 "projected", "noise", "direction_mix"});
    auto uv_pair = [&](const char* key, std::array<double, 2>* v) {
        if (YAML::Node n = p.get(key); n.IsDefined()) {
            if (!n.IsSequence() || n.size() != 2)
                p.fail(key, "expected two numbers [u, v], found " + describe(n));
            for (int i = 0; i < 2; ++i) (*v)[i] = read_number(src, n[i], key);
        }
    };
    auto sub_texture = [&](const char* key, const Color& def) {
        return p.has(key) ? read_texture(src, p.get(key), what + "." + key, true, srgb)
                          : constant_texture(def);
    };
    TexturePtr t;
    if (type == "image") {
        YAML::Node f = p.require("file");
        // How 8-bit values decode: sRGB (colours), linear (numbers), or a power law.
        std::string enc = p.string("encoding", srgb ? "srgb" : "linear");
        double gamma = 0;
        if (enc.rfind("gamma ", 0) == 0) {
            try {
                size_t used = 0;
                gamma = std::stod(enc.substr(6), &used);
                if (used != enc.size() - 6) gamma = 0;
            } catch (const std::exception&) {
                gamma = 0;
            }
            if (!(gamma > 0 && gamma < 100))
                p.fail("encoding", "expected 'gamma G' with G a positive number");
        } else if (enc != "srgb" && enc != "linear") {
            p.fail("encoding", "expected srgb, linear or 'gamma G', found '" + enc + "'");
        }
        auto image = load_image(src, f, p.string("file"), enc == "srgb", gamma);
        std::array<double, 2> scale = {1, 1}, offset = {0, 0};
        uv_pair("uv_scale", &scale);
        uv_pair("uv_offset", &offset);
        std::string wrap = p.choice("wrap", "repeat",
                                    {"repeat", "clamp", "mirror", "black", "octahedral"});
        TextureWrap w = wrap == "clamp"        ? TextureWrap::kClamp
                        : wrap == "mirror"     ? TextureWrap::kMirror
                        : wrap == "black"      ? TextureWrap::kBlack
                        : wrap == "octahedral" ? TextureWrap::kOctahedral
                                               : TextureWrap::kRepeat;
        t = uv_image_texture(image, scale, offset, w);
        double k = p.number("scale", 1);
        bool invert = p.boolean("invert", false);
        if (k != 1 || invert)  // pbrt-v4's order: scaled, inverted, clamped at 0
            t = std::make_shared<AffineTexture>(t, Color(invert ? -k : k),
                                                Color(invert ? 1 : 0), true);
    } else if (type == "projected") {
        // Coordinates from the hit point: planar, spherical or cylindrical, in the
        // frame `transform` places (pbrt-v4's texture mappings).
        std::string kind =
            p.choice("projection", "planar", {"planar", "spherical", "cylindrical"});
        Transform world_from_texture;
        if (YAML::Node tn = p.get("transform"); tn.IsDefined())
            world_from_texture = read_transform(src, tn);
        Vector3 v1 = p.vector("v1", {1, 0, 0}), v2 = p.vector("v2", {0, 1, 0});
        std::array<double, 2> offset = {0, 0};
        uv_pair("offset", &offset);
        if (kind != "planar")
            for (const char* k : {"v1", "v2", "offset"})
                if (p.has(k))
                    p.fail(k, "only a planar projection takes '" + std::string(k) + "'");
        Projection pr = kind == "planar"      ? Projection::kPlanar
                        : kind == "spherical" ? Projection::kSpherical
                                              : Projection::kCylindrical;
        YAML::Node inner = p.require("texture");
        t = std::make_shared<ProjectedTexture>(
            read_texture(src, inner, what + ".texture", true, srgb), pr,
            world_from_texture.inverse(), v1, v2, offset[0], offset[1]);
    } else if (type == "noise") {
        // Perlin noise (pbrt-v4's fbm, wrinkled and windy textures), grey, in the
        // object's frame or the frame `transform` places.
        std::string kind = p.choice("noise", "fbm", {"fbm", "wrinkled", "windy"});
        int octaves = static_cast<int>(p.integer("octaves", 8, 1, 30));
        double rough = p.number_in("roughness", 0.5, 0, 1);
        if (kind == "windy")
            for (const char* k : {"octaves", "roughness"})
                if (p.has(k))
                    p.fail(k, std::string("windy noise has fixed octaves; remove '") + k +
                                  "'");
        std::optional<Transform> texture_from_world;
        if (YAML::Node tn = p.get("transform"); tn.IsDefined())
            texture_from_world = read_transform(src, tn).inverse();
        t = std::make_shared<NoiseTexture>(kind == "fbm"        ? NoiseKind::kFbm
                                           : kind == "wrinkled" ? NoiseKind::kWrinkled
                                                                : NoiseKind::kWindy,
                                           octaves, rough, texture_from_world);
    } else if (type == "direction_mix") {
        Vector3 d = p.vector("direction", {0, 1, 0});
        if (!(length(d) > 0)) p.fail("direction", "the direction is the zero vector");
        t = std::make_shared<DirectionMixTexture>(
            sub_texture("a", Color(1)), sub_texture("b", Color(0)), normalize(d));
    } else if (type == "mix") {
        auto a = sub_texture("a", Color(0)), b = sub_texture("b", Color(1));
        t = std::make_shared<MixTexture>(a, b, sub_texture("amount", Color(0.5)));
    } else if (type == "product") {
        t = std::make_shared<ProductTexture>(sub_texture("a", Color(1)),
                                             sub_texture("b", Color(1)));
    } else {
        auto a = sub_texture("a", Color(1)), b = sub_texture("b", Color(0));
        std::string space =
            type == "checker" ? p.choice("space", "object", {"object", "uv"}) : "object";
        if (space == "uv") {
            std::array<double, 2> scale = {1, 1}, offset = {0, 0};
            uv_pair("uv_scale", &scale);
            uv_pair("uv_offset", &offset);
            t = std::make_shared<CheckerTexture>(a, b, scale, offset);
        } else if (type == "checker") {
            t = std::make_shared<CheckerTexture>(a, b, p.positive("scale", 1));
        } else {
            t = std::make_shared<StripesTexture>(a, b, p.positive("scale", 1));
        }
    }
    p.finish();
    return t;
}

const Material* ObjectBuilder::interface_material() {
    if (!interface_) {
        auto m = std::make_shared<InterfaceMaterial>();
        m->name = "interface";
        scene_->materials.push_back(m);
        interface_ = m.get();
    }
    return interface_;
}

}  // namespace snell
