// Materials: what a surface is made of. Every material carries two readings of itself:
// the chapter's local model (ChapterModel: k_a, k_d, k_s, mirror and refraction weights,
// opacity), which the Whitted integrator reads exactly as the chapter defines it, and
// lobes of a BSDF (shading/bsdf.h), which the physically based integrators build at a hit
// from the material's textures. Any material may emit (an area light) and perturb the
// shading normal (normal and bump maps).
#pragma once

#include <memory>
#include <string>

#include "snell/geometry/interaction.h"
#include "snell/geometry/shape.h"
#include "snell/math/color.h"
#include "snell/shading/bsdf.h"
#include "snell/shading/dispersion.h"
#include "snell/shading/texture.h"
#include "snell/spectrum/wavelengths.h"

namespace snell {

// The chapter's material (slides 21-26 and 15.1-15.14): the local model's coefficients,
// the weights of the mirror and refracted rays, the inside's index, the shadow opacity
// alpha, Beer-Lambert absorption and emission.
struct ChapterModel {
    TexturePtr color = constant_texture(Color(0.8));
    double ambient = 0.1;  // k_a
    double diffuse = 0.9;  // k_d
    double specular = 0;   // k_s
    Color specular_color{1};
    double shininess = 50;
    Color reflect{0};   // k_refl, may tint
    Color transmit{0};  // k_refr, may tint
    double ior = 1;
    bool fresnel = false;
    double opacity = 1;   // alpha: a shadow ray keeps (1 - alpha) * colour
    Color absorption{0};  // per unit length inside
    Color emission{0};

    bool transmissive() const { return transmit.max_component() > 0; }
};

// What an integrator knows when it asks for a BSDF.
struct MaterialContext {
    TransportMode mode = TransportMode::kRadiance;
    // Index of refraction on the outside of the surface hit (the side its normal points
    // to): the medium the integrator's index stack has there.
    double exterior_ior = 1;
    // A spectral render's wavelengths (null: RGB). Materials uplift their RGB values to
    // them; a dispersive one may leave the hero alone (terminate_secondary()).
    SampledWavelengths* lambda = nullptr;
    // Path regularization (pbrt-v4's BSDF::Regularize, for paths that have bounced off
    // a non-specular surface): microfacet lobes of alpha below 0.3 widen to twice it,
    // within [0.1, 0.3], so that nearly specular chains (caustics seen in a mirror)
    // are found at the price of a bias.
    bool regularize = false;
    // An RGB reflectance, and an RGB value not bounded by 1 (an index, k), as the
    // transport carries them: unchanged in RGB, at the wavelengths in spectral mode.
    Color albedo(const Color& rgb) const { return lambda ? lambda->albedo(rgb) : rgb; }
    Color unbounded(const Color& rgb) const {
        return lambda ? lambda->unbounded(rgb) : rgb;
    }
};

// A cut-out's alpha: a float texture. The surface is there where alpha >= cutoff
// (glTF's MASK); with cutoff < 0, a hit is kept with probability alpha, by a hash of
// the ray and the triangle (pbrt-v4's stochastic alpha test: a fixed function of the
// ray, so renders stay determined by their seed, and independent between surfaces).
class AlphaMask final : public SurfaceMask {
  public:
    AlphaMask(FloatTexture a, double c) : alpha(std::move(a)), cutoff(c) {}
    bool cut_away(const IsectPoint& isect, const Ray& ray) const override;
    FloatTexture alpha;
    double cutoff = -1;
};

class Material {
  public:
    virtual ~Material() = default;
    virtual const char* type_name() const = 0;
    // Adds this material's lobes at the hit, each times `weight`, to `bsdf`.
    virtual void add_lobes(const IsectPoint& isect, const MaterialContext& ctx,
                           const Color& weight, Bsdf* bsdf) const = 0;
    // The index of refraction inside, when the material bounds a refracting medium (a
    // solid of glass); 0 for opaque surfaces and thin sheets.
    virtual double interior_ior() const { return 0; }
    // Beer-Lambert absorption inside a refracting medium, per unit length.
    virtual Color interior_absorption() const { return chapter.absorption; }
    // A medium's boundary without a surface (InterfaceMaterial).
    virtual bool is_interface() const { return false; }

    // The reflectance the chapter's ambient term multiplies (the distributed
    // integrator's stand-in for diffuse interreflection): k_a times the diffuse albedo.
    // In a spectral render (ctx.lambda), at its wavelengths.
    virtual Color ambient_reflectance(const IsectPoint&, const Bsdf& bsdf,
                                      const MaterialContext&) const {
        return bsdf.diffuse_albedo() * chapter.ambient;
    }

    bool emissive() const { return emission != nullptr; }
    // The emission at a spectral path's wavelengths, from a value emitted() returned:
    // RGB as an illuminant spectrum (times D65), or, with an emission spectrum, that
    // spectrum tinted by what the value holds beside its sRGB.
    Color spectral_emission(const Color& value, const SampledWavelengths& lambda) const;
    // Radiance emitted at the hit toward w (one-sided along the normal unless
    // two_sided).
    Color emitted(const IsectPoint& isect, const Vector3& w) const;

    std::string name;
    ChapterModel chapter;
    TexturePtr emission;  // radiance; null when the material does not emit
    // A spectrum the emission has (a CIE illuminant or a blackbody at luminance 1), and
    // its sRGB, which `emission` already includes (its tint times this); null: RGB.
    SpectrumPtr emission_spectrum;
    Color emission_spectrum_rgb{1};
    bool two_sided = false;
    TexturePtr normal_map;  // tangent-space normals, RGB in [0,1] -> [-1,1]
    // The normal map's second axis: n x dp/du (false, pbrt-v4's NormalMap), or that on
    // dp/dv's side, so that mirrored uvs mirror the map (true: glTF's and MikkTSpace's
    // bitangent, cross(n, t) times the uvs' handedness).
    bool normal_map_uv_frame = false;
    FloatTexture bump;  // a height field over (u, v) in the scene's length unit
    std::shared_ptr<const AlphaMask> alpha_mask;  // a cut-out (meshes); null: solid
};

// The BSDF at a hit: the shading frame (from the shading normal and dpdu, perturbed by
// the material's normal or bump map) and the material's lobes.
Bsdf make_bsdf(const Material& m, const IsectPoint& isect, const MaterialContext& ctx);
// The same, built in place (a BSDF holds its lobes inline, so this saves copying them).
void make_bsdf(const Material& m, const IsectPoint& isect, const MaterialContext& ctx,
               Bsdf* bsdf);

// The chapter's material under the physically based integrators (the contract's
// reading): Lambertian reflectance diffuse * color, a normalized Phong lobe specular *
// specular_color of exponent shininess, a mirror of reflectance `reflect`; with transmit
// > 0, a smooth dielectric of index ior whose reflection is reflect * R and transmission
// transmit * (1 - R) (Fresnel always applies).
class PhongMaterial final : public Material {
  public:
    const char* type_name() const override { return "phong"; }
    void add_lobes(const IsectPoint& isect, const MaterialContext& ctx, const Color& w,
                   Bsdf* bsdf) const override;
    double interior_ior() const override {
        return chapter.transmissive() ? chapter.ior : 0;
    }
    Color ambient_reflectance(const IsectPoint& isect, const Bsdf&,
                              const MaterialContext& ctx) const override {
        return ctx.albedo(chapter.color->evaluate(isect)) * chapter.ambient;  // k_a C
    }
};

// The boundary of a participating medium that is not a surface (pbrt's `interface`):
// no BSDF, rays go straight through; the volpath integrator enters or leaves the medium
// of the object there. Under the chapter's model it is invisible (transmit 1, opacity 0).
class InterfaceMaterial final : public Material {
  public:
    InterfaceMaterial();
    const char* type_name() const override { return "interface"; }
    void add_lobes(const IsectPoint&, const MaterialContext&, const Color&,
                   Bsdf*) const override {}
    bool is_interface() const override { return true; }
};

class DiffuseMaterial final : public Material {
  public:
    explicit DiffuseMaterial(TexturePtr reflectance)
        : reflectance_(std::move(reflectance)) {}
    const char* type_name() const override { return "diffuse"; }
    void add_lobes(const IsectPoint& isect, const MaterialContext& ctx, const Color& w,
                   Bsdf* bsdf) const override;

  private:
    TexturePtr reflectance_;
};

// pbrt-v4's diffusetransmission: Lambertian reflection R and transmission T (a leaf, a
// lampshade), a thin sheet with no inside.
class DiffuseTransmissionMaterial final : public Material {
  public:
    DiffuseTransmissionMaterial(TexturePtr r, TexturePtr t)
        : reflectance_(std::move(r)), transmittance_(std::move(t)) {}
    const char* type_name() const override { return "diffuse_transmission"; }
    void add_lobes(const IsectPoint& isect, const MaterialContext& ctx, const Color& w,
                   Bsdf* bsdf) const override;

  private:
    TexturePtr reflectance_, transmittance_;
};

// A conductor of complex index eta + i k (RGB), smooth or Trowbridge-Reitz rough with
// anisotropic roughness (alpha along dpdu and dpdv).
class ConductorMaterial final : public Material {
  public:
    ConductorMaterial(TexturePtr eta, TexturePtr k, FloatTexture ru, FloatTexture rv)
        : eta_(std::move(eta)),
          k_(std::move(k)),
          ru_(std::move(ru)),
          rv_(std::move(rv)) {}
    const char* type_name() const override { return "conductor"; }
    void add_lobes(const IsectPoint& isect, const MaterialContext& ctx, const Color& w,
                   Bsdf* bsdf) const override;
    // A named metal (metals.h): its measured eta and k at each wavelength of a spectral
    // render, instead of the RGB reduction in the textures.
    void set_metal(std::string name) { metal_ = std::move(name); }

    // Beckmann's microfacet distribution instead of GGX (Mitsuba's default).
    bool beckmann = false;
    // pbrt-v4's conductor by its normal-incidence reflectance r (instead of eta and k):
    // the index 1 + i 2 sqrt(r) / sqrt(1 - r), at each wavelength of a spectral render.
    TexturePtr reflectance;

  private:
    TexturePtr eta_, k_;
    std::string metal_;
    FloatTexture ru_, rv_;
};

// A measured BRDF (an RGL database .bsdf file; shading/measured.h), as pbrt-v4's and
// Mitsuba 3's `measured`: reflection only, two-sided.
class MeasuredMaterial final : public Material {
  public:
    explicit MeasuredMaterial(std::shared_ptr<const MeasuredBrdf> brdf)
        : brdf_(std::move(brdf)) {}
    const char* type_name() const override { return "measured"; }
    void add_lobes(const IsectPoint& isect, const MaterialContext& ctx, const Color& w,
                   Bsdf* bsdf) const override;
    const MeasuredBrdf& brdf() const { return *brdf_; }

  private:
    std::shared_ptr<const MeasuredBrdf> brdf_;
};

class DielectricMaterial final : public Material {
  public:
    DielectricMaterial(double ior, FloatTexture ru, FloatTexture rv, bool thin,
                       TexturePtr tint)
        : ior_(ior),
          ru_(std::move(ru)),
          rv_(std::move(rv)),
          thin_(thin),
          tint_(std::move(tint)) {}
    const char* type_name() const override { return "dielectric"; }
    void add_lobes(const IsectPoint& isect, const MaterialContext& ctx, const Color& w,
                   Bsdf* bsdf) const override;
    double interior_ior() const override { return thin_ ? 0 : ior_; }
    // An index that varies with wavelength (ior_ is then its n_d).
    void set_dispersion(const Dispersion& d) { dispersion_ = d; }
    const std::optional<Dispersion>& dispersion() const { return dispersion_; }

    // Beckmann's microfacet distribution instead of GGX (Mitsuba's default).
    bool beckmann = false;

  private:
    double ior_;
    std::optional<Dispersion> dispersion_;
    FloatTexture ru_, rv_;
    bool thin_;
    TexturePtr tint_;  // colours the transmitted light (1: clear)
};

class PlasticMaterial final : public Material {
  public:
    PlasticMaterial(TexturePtr reflectance, double ior, FloatTexture roughness);
    const char* type_name() const override { return "plastic"; }
    void add_lobes(const IsectPoint& isect, const MaterialContext& ctx, const Color& w,
                   Bsdf* bsdf) const override;

  private:
    TexturePtr kd_;
    double ior_, fdr_int_;
    FloatTexture roughness_;
    const float* table_ = nullptr;  // coat albedo for a constant roughness
};

// pbrt-v4's coateddiffuse and coatedconductor (LayeredLobe, bxdf.h): a dielectric coat
// over a Lambertian base of `reflectance`, or over a conductor whose index is taken
// relative to the coat's.
class CoatedMaterial final : public Material {
  public:
    struct Coat {
        double ior = 1.5;
        FloatTexture ru, rv;  // the coat's roughness (alpha)
        double thickness = 0.01;
        int max_depth = 10, samples = 1;
        bool pbrt_weights = false;  // LayeredLobe::pbrt_weights
    };
    // coated_diffuse
    CoatedMaterial(Coat coat, TexturePtr reflectance)
        : coat_(std::move(coat)), reflectance_(std::move(reflectance)) {}
    // coated_conductor: eta and k (or, with from_reflectance, the reflectance in air at
    // normal incidence in eta), a named metal's for spectral renders, and the
    // conductor's roughness.
    CoatedMaterial(Coat coat, TexturePtr eta, TexturePtr k, bool from_reflectance,
                   std::string metal, FloatTexture ru, FloatTexture rv)
        : coat_(std::move(coat)),
          eta_(std::move(eta)),
          k_(std::move(k)),
          from_reflectance_(from_reflectance),
          metal_(std::move(metal)),
          ru_(std::move(ru)),
          rv_(std::move(rv)) {}
    const char* type_name() const override {
        return reflectance_ ? "coated_diffuse" : "coated_conductor";
    }
    void add_lobes(const IsectPoint& isect, const MaterialContext& ctx, const Color& w,
                   Bsdf* bsdf) const override;

  private:
    Coat coat_;
    TexturePtr reflectance_;  // set for coated_diffuse
    TexturePtr eta_, k_;
    bool from_reflectance_ = false;
    std::string metal_;
    FloatTexture ru_, rv_;
};

// (1 - amount) * a + amount * b, lobe by lobe.
class MixMaterial final : public Material {
  public:
    MixMaterial(const Material* a, const Material* b, FloatTexture amount)
        : a_(a), b_(b), amount_(std::move(amount)) {}
    const char* type_name() const override { return "mix"; }
    void add_lobes(const IsectPoint& isect, const MaterialContext& ctx, const Color& w,
                   Bsdf* bsdf) const override;
    double interior_ior() const override;

  private:
    const Material *a_, *b_;
    FloatTexture amount_;
};

// glTF 2.0's metallic-roughness model (the specification's Appendix B): a mix, by
// `metallic`, of a metal with Schlick's F0 = base_color and a dielectric of index `ior`
// (a specular layer over a Lambertian base_color); `transmission` turns that much of
// the dielectric's base into a rough refraction tinted by base_color. Roughness is
// glTF's perceptual roughness: alpha = roughness^2.
class PrincipledMaterial final : public Material {
  public:
    PrincipledMaterial(TexturePtr base, FloatTexture metallic, FloatTexture roughness,
                       FloatTexture transmission, double ior)
        : base_(std::move(base)),
          metallic_(std::move(metallic)),
          roughness_(std::move(roughness)),
          transmission_(std::move(transmission)),
          ior_(ior) {}
    const char* type_name() const override { return "principled"; }
    void add_lobes(const IsectPoint& isect, const MaterialContext& ctx, const Color& w,
                   Bsdf* bsdf) const override;
    double interior_ior() const override {
        return transmission_.average() > 0 ? ior_ : 0;
    }

    // KHR_materials_specular: the dielectric's specular layer scaled by `specular` and
    // its F0 tinted by `specular_color` (null: white).
    FloatTexture specular{1.0};
    TexturePtr specular_color;
    // KHR_materials_clearcoat: a coat of this weight and perceptual roughness over
    // everything (GltfClearcoatLobe).
    FloatTexture clearcoat{0.0}, clearcoat_roughness{0.0};

  private:
    TexturePtr base_;
    FloatTexture metallic_, roughness_, transmission_;
    double ior_;
};

}  // namespace snell
