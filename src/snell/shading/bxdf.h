// Scattering lobes in the shading frame (z = shading normal, pointing out of the surface
// as the geometric normal does): each gives f(wo, wi), samples wi with its pdf (solid
// angle), and the pdf of a given wi, with wo and wi pointing away from the surface (the
// convention of pbrt-v4 and Mitsuba 3). A lobe is a plain value (no allocation per hit):
// Bsdf holds them in a std::variant.
#pragma once

#include <optional>
#include <variant>

#include "snell/math/color.h"
#include "snell/math/vector.h"
#include "snell/shading/microfacet.h"

namespace snell {

// Radiance flows from lights to the camera; importance the other way. Refraction scales
// radiance by 1 / eta^2 (pbrt-v4's TransportMode).
enum class TransportMode { kRadiance, kImportance };

enum BxdfFlags : uint32_t {
    kBxdfReflection = 1,
    kBxdfTransmission = 2,
    kBxdfDiffuse = 4,
    kBxdfGlossy = 8,
    kBxdfSpecular = 16,
};

struct BsdfSample {
    Color f;         // for a specular lobe: its weight per unit "delta", with pdf below
    Vector3 wi;      // unit
    double pdf = 0;  // solid angle; for a specular lobe the probability of choosing it
    uint32_t flags = 0;
    double eta = 1;  // relative index crossed by a transmitted sample (for roulette)
    bool specular() const { return flags & kBxdfSpecular; }
    bool transmission() const { return flags & kBxdfTransmission; }
};

// Which lobes a sample may come from.
enum class SampleLobes { kAll, kNonDiffuse };

// Lambert: R / pi, two-sided (the surface scatters back into the side it was hit from).
struct LambertLobe {
    Color r;
    uint32_t flags() const { return kBxdfReflection | kBxdfDiffuse; }
    Color f(const Vector3& wo, const Vector3& wi, TransportMode) const;
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode) const;
    double pdf(const Vector3& wo, const Vector3& wi, TransportMode) const;
    Color albedo() const { return r; }
};

// Lambertian transmission: T / pi into the other hemisphere (pbrt-v4's
// diffusetransmission, beside a LambertLobe for its reflection). Reciprocal.
struct LambertTransmissionLobe {
    Color t;
    uint32_t flags() const { return kBxdfTransmission | kBxdfDiffuse; }
    Color f(const Vector3& wo, const Vector3& wi, TransportMode) const;
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode) const;
    double pdf(const Vector3& wo, const Vector3& wi, TransportMode) const;
    Color albedo() const { return t; }
};

// The chapter's highlight made a BRDF: the normalized modified Phong lobe of Lafortune
// and Willems 1994, ks (n + 2) / (2 pi) cos^n(alpha), alpha between wi and wo mirrored.
struct PhongLobe {
    Color ks;
    double exponent;
    uint32_t flags() const { return kBxdfReflection | kBxdfGlossy; }
    Color f(const Vector3& wo, const Vector3& wi, TransportMode) const;
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode) const;
    double pdf(const Vector3& wo, const Vector3& wi, TransportMode) const;
    Color albedo() const { return ks; }
};

// A mirror of constant reflectance r (the chapter's k_refl).
struct MirrorLobe {
    Color r;
    uint32_t flags() const { return kBxdfReflection | kBxdfSpecular; }
    Color f(const Vector3&, const Vector3&, TransportMode) const { return {}; }
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode) const;
    double pdf(const Vector3&, const Vector3&, TransportMode) const { return 0; }
    Color albedo() const { return r; }
};

// A conductor of complex index eta + i k: a mirror when smooth, else a Trowbridge-Reitz
// microfacet BRDF, with the exact Fresnel reflectance (or Schlick's, from F0, for the
// principled material's metal).
struct ConductorLobe {
    Color eta, k;
    TrowbridgeReitz mf;
    bool schlick = false;  // eta holds F0
    uint32_t flags() const {
        return kBxdfReflection | (mf.effectively_smooth() ? kBxdfSpecular : kBxdfGlossy);
    }
    Color fresnel(double cos_i) const;
    Color f(const Vector3& wo, const Vector3& wi, TransportMode) const;
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode) const;
    double pdf(const Vector3& wo, const Vector3& wi, TransportMode) const;
    Color albedo() const { return fresnel(1); }
};

// An interface between dielectrics of relative index eta (inside over outside, the
// inside being below the shading normal): smooth, or rough (Walter et al. 2007 with
// visible-normal sampling), with exact Fresnel and total internal reflection. The
// reflected and transmitted parts may be tinted (the chapter's `transmit` colour).
struct DielectricLobe {
    double eta;
    TrowbridgeReitz mf;
    Color tint_r{1}, tint_t{1};
    uint32_t flags() const {
        return kBxdfReflection | kBxdfTransmission |
               (mf.effectively_smooth() ? kBxdfSpecular : kBxdfGlossy);
    }
    Color f(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode mode) const;
    double pdf(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
    Color albedo() const { return (tint_r + tint_t) * 0.5; }
};

// A thin dielectric sheet (a window pane): the two interfaces' infinite internal
// reflections summed, R' = R + T^2 R / (1 - R^2), and light passing straight through.
struct ThinDielectricLobe {
    double eta;
    uint32_t flags() const { return kBxdfReflection | kBxdfTransmission | kBxdfSpecular; }
    Color f(const Vector3&, const Vector3&, TransportMode) const { return {}; }
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode) const;
    double pdf(const Vector3&, const Vector3&, TransportMode) const { return 0; }
    Color albedo() const { return Color(1); }
};

// A dielectric coat of index eta over a Lambertian base of reflectance kd (plastic,
// after Weidlich and Wilkie 2007 and Mitsuba's `plastic`/`roughplastic`): the coat
// reflects F (smooth) or a microfacet lobe (rough); light entering the coat reaches
// the base, and the part the coat reflects back down is scattered again, which sums to
//   f_d = (1 - E(wo)) (1 - E(wi)) kd / (pi eta^2 (1 - kd Fdr_int)),
// with E the coat's directional reflectance (F for a smooth coat, a tabulated albedo for
// a rough one) and Fdr_int the internal diffuse reflectance of the interface. For a
// smooth coat over a white base this conserves energy exactly.
struct PlasticLobe {
    Color kd;
    double eta;
    TrowbridgeReitz mf;
    double fdr_int;
    const float* coat_albedo = nullptr;  // E(cos) at kCoatTable points (rough coats)
    static constexpr int kCoatTable = 64;
    uint32_t flags() const {
        return kBxdfReflection | kBxdfDiffuse |
               (mf.effectively_smooth() ? kBxdfSpecular : kBxdfGlossy);
    }
    double coat_reflectance(double cos_theta) const;
    double specular_probability(const Vector3& wo) const;
    Color f(const Vector3& wo, const Vector3& wi, TransportMode) const;
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode) const;
    double pdf(const Vector3& wo, const Vector3& wi, TransportMode) const;
    Color albedo() const;
};

// The dielectric part of glTF 2.0's metallic-roughness model (its Appendix B): a
// Trowbridge-Reitz specular layer weighted by Schlick's F(v.h) with F0 from the index,
// over a Lambertian base weighted by 1 - F(v.h). KHR_materials_specular tints F0
// (`f0` is the index's F0 times its specularColor, at most 1) and scales the layer by
// `specular`, the base then by 1 - specular * max(F): its fresnel_mix.
struct GltfDielectricLobe {
    Color base;
    Color f0;
    TrowbridgeReitz mf;
    double specular = 1;
    Color fresnel(double cos_vh) const;
    uint32_t flags() const {
        return kBxdfReflection | kBxdfDiffuse |
               (mf.effectively_smooth() ? kBxdfSpecular : kBxdfGlossy);
    }
    double specular_probability(const Vector3& wo) const;
    Color f(const Vector3& wo, const Vector3& wi, TransportMode) const;
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode) const;
    double pdf(const Vector3& wo, const Vector3& wi, TransportMode) const;
    Color albedo() const { return base; }
};

// pbrt-v4's coated materials (its LayeredBxDF, after Guo et al. 2018): a dielectric coat
// (smooth or rough) over a base (Lambertian: coated_diffuse; a conductor:
// coated_conductor), with a layer of `thickness` between them that absorbs at unit
// extinction (each crossing keeps exp(-thickness / |cos|)). f, pdf and sampling are
// estimated by random walks between the two interfaces (at most max_depth events,
// Russian roulette after the fourth), with next-event estimation through the coat; the
// walks draw from a generator seeded by the directions, so each is a fixed function of
// its arguments (deterministic, and one pdf for MIS). Reflection only, two-sided.
// Samples carry the walk's weight f / pdf with the pdf estimate as their pdf (pbrt-v4's
// "pdf is proportional" samples, for which its integrators ask the BSDF's PDF too).
struct LayeredLobe {
    DielectricLobe coat;  // eta: the coat's index over the outside's
    std::variant<LambertLobe, ConductorLobe> base;
    double thickness = 0.01;
    int max_depth = 10;
    int samples = 1;
    // pbrt-v4's own evaluation: one of its MIS weights inside the layer compares
    // densities over different measures, which makes f exceed what the walks sample by
    // up to about 8% under rough coats. Off: weights that sum to one (f agrees with
    // sampling). The pbrt importer turns it on, so that its scenes render as pbrt-v4's.
    bool pbrt_weights = false;
    uint32_t flags() const;
    Color f(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode mode) const;
    double pdf(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
    Color albedo() const;
};

// KHR_materials_clearcoat over glTF 2.0's model: f = (1 - c Fc) base + c Fc coat, the
// spec's fresnel_coat. The base is the metal, the transmission and the dielectric part
// in their weights (summing to 1); the coat a Trowbridge-Reitz reflection without a
// Fresnel factor (perfectly smooth: a mirror); Fc Schlick's term of an index-1.5 coat
// at the viewing direction against the normal (N.V). That weight follows the view, so
// the lobe is not reciprocal: in importance mode, where the view is wi, it is
// evaluated with wi as the view. Sampling picks the coat with probability c Fc(wo).
// The parts share glTF's one roughness and colour, so the lobe stores those: 144
// bytes, not the 240 of the three lobes, and under the layered lobe's 192, which sets
// the size of every BSDF's lobe slots.
struct GltfClearcoatLobe {
    Color base, f0;  // the dielectric's F0 (specular colour included)
    TrowbridgeReitz mf;
    double specular = 1;  // KHR_materials_specular's factor
    double eta = 1.5;     // the transmission's relative index
    double w_metal = 0, w_transmission = 0, w_dielectric = 1;
    double coat = 0;
    TrowbridgeReitz coat_mf;
    static constexpr double kCoatF0 = 0.04;  // ((1.5 - 1) / (1.5 + 1))^2
    double coat_fresnel(double cos_nv) const;
    uint32_t flags() const;
    Color f(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode mode) const;
    double pdf(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
    Color albedo() const;

  private:
    ConductorLobe metal() const { return {base, Color(0), mf, true}; }
    DielectricLobe transmission() const { return {eta, mf, Color(1), base}; }
    GltfDielectricLobe dielectric() const { return {base, f0, mf, specular}; }
    Color base_f(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
    double base_pdf(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
};

// A measured BRDF (shading/measured.h): the tables, shared, and the path's wavelengths
// (spectral) or none (RGB).
class MeasuredBrdf;
struct MeasuredLobe {
    const MeasuredBrdf* brdf = nullptr;
    double lambda[3] = {0, 0, 0};
    bool spectral = false;
    uint32_t flags() const { return kBxdfReflection | kBxdfGlossy; }
    Color f(const Vector3& wo, const Vector3& wi, TransportMode) const;
    std::optional<BsdfSample> sample(const Vector3& wo, double uc, Point2 u,
                                     TransportMode) const;
    double pdf(const Vector3& wo, const Vector3& wi, TransportMode) const;
    Color albedo() const;
};

using Lobe =
    std::variant<LambertLobe, LambertTransmissionLobe, PhongLobe, MirrorLobe,
                 ConductorLobe, DielectricLobe, ThinDielectricLobe, PlasticLobe,
                 GltfDielectricLobe, LayeredLobe, GltfClearcoatLobe, MeasuredLobe>;

// Directional albedo of a rough dielectric coat (reflection only), tabulated at
// PlasticLobe::kCoatTable cosines by quadrature; shared by materials with equal
// parameters.
const float* coat_albedo_table(double eta, double alpha);

}  // namespace snell
