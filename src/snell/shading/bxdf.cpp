#include "snell/shading/bxdf.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "snell/math/random.h"
#include "snell/sampling/warp.h"
#include "snell/shading/fresnel.h"

namespace snell {
namespace {

// Reflectance of a dielectric interface for a signed cosine: from below the normal, the
// relative index inverts (pbrt-v4's FrDielectric).
double fr_dielectric(double cos_i, double eta) {
    cos_i = std::clamp(cos_i, -1.0, 1.0);
    if (cos_i < 0) {
        eta = 1 / eta;
        cos_i = -cos_i;
    }
    return fresnel_dielectric(cos_i, 1.0, eta);
}

// Refraction of wi about n (any side) by relative index eta; *etap is the index ratio
// actually crossed. False under total internal reflection.
bool refract(const Vector3& wi, Vector3 n, double eta, double* etap, Vector3* wt) {
    double cos_i = dot(n, wi);
    if (cos_i < 0) {
        eta = 1 / eta;
        cos_i = -cos_i;
        n = -n;
    }
    double sin2_i = std::max(0.0, 1 - cos_i * cos_i);
    double sin2_t = sin2_i / (eta * eta);
    if (sin2_t >= 1) return false;
    double cos_t = safe_sqrt(1 - sin2_t);
    *wt = -wi / eta + n * (cos_i / eta - cos_t);
    if (etap) *etap = eta;
    return true;
}

Vector3 reflect_about(const Vector3& wo, const Vector3& n) {
    return -wo + n * (2 * dot(wo, n));
}

Vector3 mirror_z(const Vector3& w) { return {-w.x, -w.y, w.z}; }

// Microfacet reflection f = D G F / (4 |cos_o cos_i|) without F.
double microfacet_reflection(const TrowbridgeReitz& mf, const Vector3& wo,
                             const Vector3& wi, const Vector3& wm) {
    return mf.D(wm) * mf.G(wo, wi) / std::abs(4 * wo.z * wi.z);
}

double reflection_pdf(const TrowbridgeReitz& mf, const Vector3& wo, const Vector3& wm) {
    return mf.pdf(wo, wm) / (4 * std::abs(dot(wo, wm)));
}

// The density of reflecting wo into wi by a sampled micro-normal: the pair's half
// vector, facing +z; 0 for a pair with none (wi = -wo).
double pair_reflection_pdf(const TrowbridgeReitz& mf, const Vector3& wo,
                           const Vector3& wi) {
    Vector3 wm = wo + wi;
    if (length_squared(wm) == 0) return 0;
    wm = normalize(wm);
    if (wm.z < 0) wm = -wm;
    return reflection_pdf(mf, wo, wm);
}

}  // namespace

// --- Lambert ---

Color LambertLobe::f(const Vector3& wo, const Vector3& wi, TransportMode) const {
    return same_hemisphere(wo, wi) ? r * kInvPi : Color(0);
}

std::optional<BsdfSample> LambertLobe::sample(const Vector3& wo, double, Point2 u,
                                              TransportMode) const {
    Vector3 wi = sample_cosine_hemisphere(u);
    if (wo.z < 0) wi.z = -wi.z;
    double pdf = cosine_hemisphere_pdf(std::abs(wi.z));
    if (pdf == 0) return std::nullopt;
    return BsdfSample{r * kInvPi, wi, pdf, flags()};
}

double LambertLobe::pdf(const Vector3& wo, const Vector3& wi, TransportMode) const {
    return same_hemisphere(wo, wi) ? cosine_hemisphere_pdf(std::abs(wi.z)) : 0;
}

Color LambertTransmissionLobe::f(const Vector3& wo, const Vector3& wi,
                                 TransportMode) const {
    return wo.z * wi.z < 0 ? t * kInvPi : Color(0);
}

std::optional<BsdfSample> LambertTransmissionLobe::sample(const Vector3& wo, double,
                                                          Point2 u, TransportMode) const {
    Vector3 wi = sample_cosine_hemisphere(u);
    if (wo.z > 0) wi.z = -wi.z;  // through, to the other side
    double pdf = cosine_hemisphere_pdf(std::abs(wi.z));
    if (pdf == 0 || wo.z == 0) return std::nullopt;
    return BsdfSample{t * kInvPi, wi, pdf, flags()};
}

double LambertTransmissionLobe::pdf(const Vector3& wo, const Vector3& wi,
                                    TransportMode) const {
    return wo.z * wi.z < 0 ? cosine_hemisphere_pdf(std::abs(wi.z)) : 0;
}

// --- normalized Phong ---

Color PhongLobe::f(const Vector3& wo, const Vector3& wi, TransportMode) const {
    if (!same_hemisphere(wo, wi)) return {};
    double c = dot(wi, mirror_z(wo));
    if (c <= 0) return {};
    return ks * ((exponent + 2) * kInv2Pi * std::pow(c, exponent));
}

std::optional<BsdfSample> PhongLobe::sample(const Vector3& wo, double, Point2 u,
                                            TransportMode mode) const {
    // cos(alpha) = u^(1 / (n + 1)) about the mirror direction.
    Vector3 r = mirror_z(wo);
    double cos_a = std::pow(u.x, 1 / (exponent + 1));
    double sin_a = safe_sqrt(1 - cos_a * cos_a), phi = 2 * kPi * u.y;
    Vector3 t, b;
    coordinate_system(r, &t, &b);
    Vector3 wi = t * (sin_a * std::cos(phi)) + b * (sin_a * std::sin(phi)) + r * cos_a;
    if (!same_hemisphere(wo, wi)) return std::nullopt;
    double p = pdf(wo, wi, mode);
    if (p == 0) return std::nullopt;
    return BsdfSample{f(wo, wi, mode), wi, p, flags()};
}

double PhongLobe::pdf(const Vector3& wo, const Vector3& wi, TransportMode) const {
    if (!same_hemisphere(wo, wi)) return 0;
    double c = dot(wi, mirror_z(wo));
    if (c <= 0) return 0;
    return (exponent + 1) * kInv2Pi * std::pow(c, exponent);
}

// --- mirror ---

std::optional<BsdfSample> MirrorLobe::sample(const Vector3& wo, double, Point2,
                                             TransportMode) const {
    Vector3 wi = mirror_z(wo);
    if (wi.z == 0) return std::nullopt;
    return BsdfSample{r / std::abs(wi.z), wi, 1, flags()};
}

// --- conductor ---

Color ConductorLobe::fresnel(double cos_i) const {
    if (schlick) return fresnel_schlick(std::abs(cos_i), eta);
    return fresnel_complex(std::abs(cos_i), eta, k);
}

Color ConductorLobe::f(const Vector3& wo, const Vector3& wi, TransportMode) const {
    if (!same_hemisphere(wo, wi) || mf.effectively_smooth()) return {};
    Vector3 wm = wi + wo;
    if (wo.z == 0 || wi.z == 0 || length_squared(wm) == 0) return {};
    wm = normalize(wm);
    return fresnel(dot(wo, wm)) * microfacet_reflection(mf, wo, wi, wm);
}

std::optional<BsdfSample> ConductorLobe::sample(const Vector3& wo, double, Point2 u,
                                                TransportMode mode) const {
    if (wo.z == 0) return std::nullopt;
    if (mf.effectively_smooth()) {
        Vector3 wi = mirror_z(wo);
        return BsdfSample{fresnel(wi.z) / std::abs(wi.z), wi, 1, flags()};
    }
    Vector3 wm = mf.sample_wm(wo, u);
    Vector3 wi = reflect_about(wo, wm);
    if (!same_hemisphere(wo, wi)) return std::nullopt;
    double p = reflection_pdf(mf, wo, wm);
    if (!(p > 0)) return std::nullopt;
    return BsdfSample{f(wo, wi, mode), wi, p, flags()};
}

double ConductorLobe::pdf(const Vector3& wo, const Vector3& wi, TransportMode) const {
    if (!same_hemisphere(wo, wi) || mf.effectively_smooth()) return 0;
    return pair_reflection_pdf(mf, wo, wi);
}

// --- dielectric ---

namespace {

// Probabilities of choosing reflection and transmission, given the Fresnel terms.
void dielectric_choice(const DielectricLobe& d, double R, double* pr, double* pt) {
    *pr = R * d.tint_r.average();
    *pt = (1 - R) * d.tint_t.average();
}

// The micro-normal of a pair (wo, wi) of a rough dielectric, facing +z, and the index
// crossed; false for a degenerate or back-facing configuration.
bool generalized_half(const DielectricLobe& d, const Vector3& wo, const Vector3& wi,
                      Vector3* wm, double* etap, bool* reflect) {
    double cos_o = wo.z, cos_i = wi.z;
    *reflect = cos_i * cos_o > 0;
    *etap = 1;
    if (!*reflect) *etap = cos_o > 0 ? d.eta : 1 / d.eta;
    Vector3 m = wi * *etap + wo;
    if (cos_i == 0 || cos_o == 0 || length_squared(m) == 0) return false;
    m = normalize(m);
    if (m.z < 0) m = -m;
    // Micro-facets seen from behind contribute nothing.
    if (dot(m, wi) * cos_i < 0 || dot(m, wo) * cos_o < 0) return false;
    *wm = m;
    return true;
}

}  // namespace

Color DielectricLobe::f(const Vector3& wo, const Vector3& wi, TransportMode mode) const {
    if (eta == 1 || mf.effectively_smooth()) return {};
    Vector3 wm;
    double etap;
    bool reflect;
    if (!generalized_half(*this, wo, wi, &wm, &etap, &reflect)) return {};
    double F = fr_dielectric(dot(wo, wm), eta);
    if (reflect) return tint_r * (F * microfacet_reflection(mf, wo, wi, wm));
    double denom = sqr(dot(wi, wm) + dot(wo, wm) / etap) * wi.z * wo.z;
    double ft =
        mf.D(wm) * (1 - F) * mf.G(wo, wi) * std::abs(dot(wi, wm) * dot(wo, wm) / denom);
    if (mode == TransportMode::kRadiance) ft /= sqr(etap);
    return tint_t * ft;
}

std::optional<BsdfSample> DielectricLobe::sample(const Vector3& wo, double uc, Point2 u,
                                                 TransportMode mode) const {
    if (wo.z == 0) return std::nullopt;
    if (eta == 1 || mf.effectively_smooth()) {
        double R = fr_dielectric(wo.z, eta), pr, pt;
        dielectric_choice(*this, R, &pr, &pt);
        if (pr + pt == 0) return std::nullopt;
        if (uc < pr / (pr + pt)) {
            Vector3 wi = mirror_z(wo);
            return BsdfSample{tint_r * (R / std::abs(wi.z)), wi, pr / (pr + pt),
                              kBxdfReflection | kBxdfSpecular};
        }
        Vector3 wi;
        double etap;
        if (!refract(wo, {0, 0, 1}, eta, &etap, &wi)) return std::nullopt;
        Color ft = tint_t * ((1 - R) / std::abs(wi.z));
        if (mode == TransportMode::kRadiance) ft = ft / sqr(etap);
        return BsdfSample{ft, wi, pt / (pr + pt), kBxdfTransmission | kBxdfSpecular,
                          etap};
    }
    Vector3 wm = mf.sample_wm(wo, u);
    double R = fr_dielectric(dot(wo, wm), eta), pr, pt;
    dielectric_choice(*this, R, &pr, &pt);
    if (pr + pt == 0) return std::nullopt;
    if (uc < pr / (pr + pt)) {
        Vector3 wi = reflect_about(wo, wm);
        if (!same_hemisphere(wo, wi)) return std::nullopt;
        double p = reflection_pdf(mf, wo, wm) * pr / (pr + pt);
        Color fr = tint_r * (R * microfacet_reflection(mf, wo, wi, wm));
        if (!(p > 0)) return std::nullopt;
        return BsdfSample{fr, wi, p, kBxdfReflection | kBxdfGlossy};
    }
    Vector3 wi;
    double etap;
    if (!refract(wo, wm, eta, &etap, &wi)) return std::nullopt;
    if (same_hemisphere(wo, wi) || wi.z == 0) return std::nullopt;
    double denom = sqr(dot(wi, wm) + dot(wo, wm) / etap);
    double dwm_dwi = std::abs(dot(wi, wm)) / denom;
    double p = mf.pdf(wo, wm) * dwm_dwi * pt / (pr + pt);
    double ft = (1 - R) * mf.D(wm) * mf.G(wo, wi) *
                std::abs(dot(wi, wm) * dot(wo, wm) / (wi.z * wo.z * denom));
    if (mode == TransportMode::kRadiance) ft /= sqr(etap);
    if (!(p > 0)) return std::nullopt;
    return BsdfSample{tint_t * ft, wi, p, kBxdfTransmission | kBxdfGlossy, etap};
}

double DielectricLobe::pdf(const Vector3& wo, const Vector3& wi, TransportMode) const {
    if (eta == 1 || mf.effectively_smooth()) return 0;
    Vector3 wm;
    double etap;
    bool reflect;
    if (!generalized_half(*this, wo, wi, &wm, &etap, &reflect)) return 0;
    double R = fr_dielectric(dot(wo, wm), eta), pr, pt;
    dielectric_choice(*this, R, &pr, &pt);
    if (pr + pt == 0) return 0;
    if (reflect) return reflection_pdf(mf, wo, wm) * pr / (pr + pt);
    double denom = sqr(dot(wi, wm) + dot(wo, wm) / etap);
    double dwm_dwi = std::abs(dot(wi, wm)) / denom;
    return mf.pdf(wo, wm) * dwm_dwi * pt / (pr + pt);
}

// --- thin dielectric ---

std::optional<BsdfSample> ThinDielectricLobe::sample(const Vector3& wo, double uc, Point2,
                                                     TransportMode) const {
    double R = fresnel_dielectric(std::abs(wo.z), eta), T = 1 - R;
    if (R < 1) {
        R += T * T * R / (1 - R * R);
        T = 1 - R;
    }
    if (wo.z == 0) return std::nullopt;
    if (uc < R / (R + T)) {
        Vector3 wi = mirror_z(wo);
        return BsdfSample{Color(R / std::abs(wi.z)), wi, R / (R + T),
                          kBxdfReflection | kBxdfSpecular};
    }
    Vector3 wi = -wo;
    return BsdfSample{Color(T / std::abs(wi.z)), wi, T / (R + T),
                      kBxdfTransmission | kBxdfSpecular};
}

// --- plastic ---

double PlasticLobe::coat_reflectance(double c) const {
    c = std::clamp(std::abs(c), 0.0, 1.0);
    if (mf.effectively_smooth() || !coat_albedo) return fresnel_dielectric(c, 1.0, eta);
    double x = c * (kCoatTable - 1);
    int i = std::min(static_cast<int>(x), kCoatTable - 2);
    double t = x - i;
    return coat_albedo[i] * (1 - t) + coat_albedo[i + 1] * t;
}

double PlasticLobe::specular_probability(const Vector3& wo) const {
    double es = coat_reflectance(wo.z);
    double ed = (1 - es) * kd.average();
    return es + ed > 0 ? es / (es + ed) : 1;
}

Color PlasticLobe::f(const Vector3& wo, const Vector3& wi, TransportMode) const {
    if (!same_hemisphere(wo, wi)) return {};
    Color denom = Color(1) - kd * fdr_int;
    Color d = kd * ((1 - coat_reflectance(wo.z)) * (1 - coat_reflectance(wi.z)) /
                    (kPi * eta * eta));
    Color r{d.r / denom.r, d.g / denom.g, d.b / denom.b};
    if (!mf.effectively_smooth()) {
        Vector3 wm = wo + wi;
        if (length_squared(wm) > 0) {
            wm = normalize(wm);
            double F = fresnel_dielectric(std::abs(dot(wo, wm)), 1.0, eta);
            r += Color(F * microfacet_reflection(mf, wo, wi, wm));
        }
    }
    return r;
}

std::optional<BsdfSample> PlasticLobe::sample(const Vector3& wo, double uc, Point2 u,
                                              TransportMode mode) const {
    if (wo.z == 0) return std::nullopt;
    double ps = specular_probability(wo);
    Vector3 wi;
    if (uc < ps) {
        if (mf.effectively_smooth()) {
            wi = mirror_z(wo);
            double F = fresnel_dielectric(std::abs(wo.z), 1.0, eta);
            return BsdfSample{Color(F / std::abs(wi.z)), wi, ps,
                              kBxdfReflection | kBxdfSpecular};
        }
        wi = reflect_about(wo, mf.sample_wm(wo, u));
        if (!same_hemisphere(wo, wi)) return std::nullopt;
    } else {
        wi = sample_cosine_hemisphere(u);
        if (wo.z < 0) wi.z = -wi.z;
    }
    double p = pdf(wo, wi, mode);
    if (!(p > 0)) return std::nullopt;
    uint32_t fl = kBxdfReflection | (uc < ps ? kBxdfGlossy : kBxdfDiffuse);
    return BsdfSample{f(wo, wi, mode), wi, p, fl};
}

double PlasticLobe::pdf(const Vector3& wo, const Vector3& wi, TransportMode) const {
    if (!same_hemisphere(wo, wi)) return 0;
    double ps = specular_probability(wo);
    double p = (1 - ps) * cosine_hemisphere_pdf(std::abs(wi.z));
    if (!mf.effectively_smooth()) p += ps * pair_reflection_pdf(mf, wo, wi);
    return p;
}

Color PlasticLobe::albedo() const { return kd; }

const float* coat_albedo_table(double eta, double alpha) {
    // Quantized so that textured roughness shares a few tables.
    double qa = std::round(alpha * 512) / 512;
    double qe = std::round(eta * 4096) / 4096;
    static std::mutex mu;
    static std::map<std::pair<double, double>, std::unique_ptr<float[]>> tables;
    std::lock_guard lock(mu);
    auto& t = tables[{qe, qa}];
    if (t) return t.get();
    t.reset(new float[PlasticLobe::kCoatTable]);
    TrowbridgeReitz mf(qa, qa);
    // E(mu) = E over visible normals of F G / G1 (the estimator of f cos / pdf), on a
    // stratified grid: deterministic.
    const int n = 48;
    for (int i = 0; i < PlasticLobe::kCoatTable; ++i) {
        double mu = std::max(1e-3, double(i) / (PlasticLobe::kCoatTable - 1));
        Vector3 wo(std::sqrt(1 - mu * mu), 0, mu);
        double sum = 0;
        for (int a = 0; a < n; ++a)
            for (int b = 0; b < n; ++b) {
                Vector3 wm = mf.sample_wm(wo, {(a + 0.5) / n, (b + 0.5) / n});
                Vector3 wi = reflect_about(wo, wm);
                if (wi.z <= 0) continue;
                double F = fresnel_dielectric(std::abs(dot(wo, wm)), 1.0, qe);
                sum += F * mf.G(wo, wi) / mf.G1(wo);
            }
        t[i] = static_cast<float>(sum / (n * n));
    }
    return t.get();
}

// --- glTF metallic-roughness, dielectric part ---

Color GltfDielectricLobe::fresnel(double cos_vh) const {
    double p5 = std::pow(1 - std::clamp(std::abs(cos_vh), 0.0, 1.0), 5);
    return f0 + (Color(1) - f0) * p5;
}

double GltfDielectricLobe::specular_probability(const Vector3& wo) const {
    double F = specular * fresnel(wo.z).max_component();
    double d = (1 - F) * base.average();
    return F + d > 0 ? F / (F + d) : 1;
}

Color GltfDielectricLobe::f(const Vector3& wo, const Vector3& wi, TransportMode) const {
    if (!same_hemisphere(wo, wi)) return {};
    Vector3 wm = wo + wi;
    if (length_squared(wm) == 0) return {};
    wm = normalize(wm);
    Color F = fresnel(dot(wo, wm));
    Color r = base * ((1 - specular * F.max_component()) * kInvPi);
    if (!mf.effectively_smooth())
        r += F * (specular * microfacet_reflection(mf, wo, wi, wm));
    return r;
}

std::optional<BsdfSample> GltfDielectricLobe::sample(const Vector3& wo, double uc,
                                                     Point2 u, TransportMode mode) const {
    if (wo.z == 0) return std::nullopt;
    double ps = specular_probability(wo);
    Vector3 wi;
    if (uc < ps) {
        if (mf.effectively_smooth()) {  // a perfectly smooth coat: a delta lobe
            wi = mirror_z(wo);
            return BsdfSample{fresnel(wo.z) * (specular / std::abs(wi.z)), wi, ps,
                              kBxdfReflection | kBxdfSpecular};
        }
        wi = reflect_about(wo, mf.sample_wm(wo, u));
        if (!same_hemisphere(wo, wi)) return std::nullopt;
    } else {
        wi = sample_cosine_hemisphere(u);
        if (wo.z < 0) wi.z = -wi.z;
    }
    double p = pdf(wo, wi, mode);
    if (!(p > 0)) return std::nullopt;
    return BsdfSample{f(wo, wi, mode), wi, p,
                      kBxdfReflection | (uc < ps ? kBxdfGlossy : kBxdfDiffuse)};
}

double GltfDielectricLobe::pdf(const Vector3& wo, const Vector3& wi,
                               TransportMode) const {
    if (!same_hemisphere(wo, wi)) return 0;
    double ps = specular_probability(wo);
    double p = (1 - ps) * cosine_hemisphere_pdf(std::abs(wi.z));
    if (!mf.effectively_smooth()) p += ps * pair_reflection_pdf(mf, wo, wi);
    return p;
}

// --- glTF clearcoat ---

double GltfClearcoatLobe::coat_fresnel(double cos_nv) const {
    return kCoatF0 +
           (1 - kCoatF0) * std::pow(1 - std::clamp(std::abs(cos_nv), 0.0, 1.0), 5);
}

uint32_t GltfClearcoatLobe::flags() const {
    uint32_t f =
        kBxdfReflection | (coat_mf.effectively_smooth() ? kBxdfSpecular : kBxdfGlossy);
    if (w_metal > 0) f |= metal().flags();
    if (w_transmission > 0) f |= transmission().flags();
    if (w_dielectric > 0) f |= dielectric().flags();
    return f;
}

Color GltfClearcoatLobe::base_f(const Vector3& wo, const Vector3& wi,
                                TransportMode mode) const {
    Color r;
    if (w_metal > 0) r += metal().f(wo, wi, mode) * w_metal;
    if (w_transmission > 0) r += transmission().f(wo, wi, mode) * w_transmission;
    if (w_dielectric > 0) r += dielectric().f(wo, wi, mode) * w_dielectric;
    return r;
}

double GltfClearcoatLobe::base_pdf(const Vector3& wo, const Vector3& wi,
                                   TransportMode mode) const {
    double p = 0;
    if (w_metal > 0) p += w_metal * metal().pdf(wo, wi, mode);
    if (w_transmission > 0) p += w_transmission * transmission().pdf(wo, wi, mode);
    if (w_dielectric > 0) p += w_dielectric * dielectric().pdf(wo, wi, mode);
    return p;
}

Color GltfClearcoatLobe::f(const Vector3& wo, const Vector3& wi,
                           TransportMode mode) const {
    const Vector3& view = mode == TransportMode::kRadiance ? wo : wi;
    double cf = coat * coat_fresnel(view.z);
    Color r = base_f(wo, wi, mode) * (1 - cf);
    if (!coat_mf.effectively_smooth() && same_hemisphere(wo, wi)) {
        Vector3 wm = wo + wi;
        if (wo.z != 0 && wi.z != 0 && length_squared(wm) > 0)
            r += Color(cf * microfacet_reflection(coat_mf, wo, wi, normalize(wm)));
    }
    return r;
}

double GltfClearcoatLobe::pdf(const Vector3& wo, const Vector3& wi,
                              TransportMode mode) const {
    double pc = coat * coat_fresnel(wo.z);
    double p = (1 - pc) * base_pdf(wo, wi, mode);
    if (!coat_mf.effectively_smooth() && same_hemisphere(wo, wi))
        p += pc * pair_reflection_pdf(coat_mf, wo, wi);
    return p;
}

std::optional<BsdfSample> GltfClearcoatLobe::sample(const Vector3& wo, double uc,
                                                    Point2 u, TransportMode mode) const {
    if (wo.z == 0) return std::nullopt;
    double pc = coat * coat_fresnel(wo.z);
    Vector3 wi;
    uint32_t lobe = kBxdfReflection | kBxdfGlossy;
    double eta = 1;
    if (uc < pc) {
        if (coat_mf.effectively_smooth()) {  // a mirror coat
            wi = mirror_z(wo);
            double cf = coat * coat_fresnel(wi.z);  // |wi.z| = |wo.z|: either view
            return BsdfSample{Color(cf / std::abs(wi.z)), wi, pc,
                              kBxdfReflection | kBxdfSpecular};
        }
        wi = reflect_about(wo, coat_mf.sample_wm(wo, u));
        if (!same_hemisphere(wo, wi)) return std::nullopt;
    } else {
        // One of the base's parts by its weight, uc rescaled for its own choices.
        double v = (uc - pc) / (1 - pc), w = 0, q = 0;
        std::optional<BsdfSample> s;
        if (v < (q = w_metal)) {
            s = metal().sample(wo, v / q, u, mode), w = w_metal;
        } else if (v < q + w_transmission) {
            s = transmission().sample(wo, (v - q) / w_transmission, u, mode);
            w = w_transmission;
        } else {
            q += w_transmission;
            s = dielectric().sample(wo, std::min((v - q) / w_dielectric, 1.0), u, mode);
            w = w_dielectric;
        }
        if (!s) return std::nullopt;
        if (s->specular()) {
            const Vector3& view = mode == TransportMode::kRadiance ? wo : s->wi;
            s->f *= w * (1 - coat * coat_fresnel(view.z));
            s->pdf *= (1 - pc) * w;
            return s;
        }
        wi = s->wi;
        lobe = s->flags, eta = s->eta;
    }
    double p = pdf(wo, wi, mode);
    if (!(p > 0)) return std::nullopt;
    return BsdfSample{f(wo, wi, mode), wi, p, lobe, eta};
}

Color GltfClearcoatLobe::albedo() const {
    Color b = metal().albedo() * w_metal + transmission().albedo() * w_transmission +
              dielectric().albedo() * w_dielectric;
    return b * (1 - coat * kCoatF0) + Color(coat * kCoatF0);
}

}  // namespace snell

namespace snell {

// --- layered: a dielectric coat over a base (pbrt-v4's coated materials) ---

namespace {

TransportMode adjoint(TransportMode m) {
    return m == TransportMode::kRadiance ? TransportMode::kImportance
                                         : TransportMode::kRadiance;
}

// Transmittance across the layer along w (unit extinction): none along the layer.
double layer_tr(double thickness, const Vector3& w) {
    if (thickness <= 0) return 1;
    return w.z == 0 ? 0 : std::exp(-std::abs(thickness / w.z));
}

uint64_t bits(double x) { return std::bit_cast<uint64_t>(x); }
uint64_t hash_dir(const Vector3& w) {
    return hash_values({bits(w.x), bits(w.y), bits(w.z)});
}

// The coat restricted to one kind of event (sampling and pdf then choose only it, and
// its value keeps the Fresnel factor), as pbrt-v4's BxDFReflTransFlags do.
DielectricLobe only_transmission(const DielectricLobe& c) {
    DielectricLobe d = c;
    d.tint_r = Color(0);
    return d;
}
DielectricLobe only_reflection(const DielectricLobe& c) {
    DielectricLobe d = c;
    d.tint_t = Color(0);
    return d;
}

bool usable(const std::optional<BsdfSample>& s) {
    return s && !s->f.is_black() && s->pdf > 0 && s->wi.z != 0;
}

bool is_specular(uint32_t flags) { return (flags & (kBxdfDiffuse | kBxdfGlossy)) == 0; }

// A generator's numbers in [0, 1).
struct WalkRng {
    Rng rng;
    double operator()() { return std::min(rng.uniform(), kOneMinusEpsilon); }
    Point2 pair() {
        double a = (*this)();
        return {a, (*this)()};
    }
};

}  // namespace

uint32_t LayeredLobe::flags() const {
    uint32_t top = coat.flags();
    uint32_t bottom = std::visit([](const auto& b) { return b.flags(); }, base);
    uint32_t f = kBxdfReflection;
    if (top & kBxdfSpecular) f |= kBxdfSpecular;
    if ((top | bottom) & kBxdfDiffuse)
        f |= kBxdfDiffuse;
    else if ((top | bottom) & kBxdfGlossy)
        f |= kBxdfGlossy;
    return f;
}

Color LayeredLobe::albedo() const {
    return std::visit([](const auto& b) { return b.albedo(); }, base);
}

Color LayeredLobe::f(const Vector3& wo_in, const Vector3& wi_in,
                     TransportMode mode) const {
    Vector3 wo = wo_in, wi = wi_in;
    if (wo.z < 0) wo = -wo, wi = -wi;         // two-sided
    if (!same_hemisphere(wo, wi)) return {};  // the base lets nothing through
    auto base_f = [&](const Vector3& a, const Vector3& b) {
        return std::visit([&](const auto& l) { return l.f(a, b, mode); }, base);
    };
    auto base_pdf = [&](const Vector3& a, const Vector3& b) {
        return std::visit([&](const auto& l) { return l.pdf(a, b, mode); }, base);
    };
    const bool coat_specular = is_specular(coat.flags());
    const bool base_specular =
        is_specular(std::visit([](const auto& l) { return l.flags(); }, base));
    const DielectricLobe into = only_transmission(coat), back = only_reflection(coat);
    // The coat's own reflection, then walks that enter, bounce between the base and the
    // coat's underside, and leave toward wi.
    Color sum = coat.f(wo, wi, mode) * double(samples);
    WalkRng r{Rng(hash_dir(wo), hash_dir(wi))};
    for (int s = 0; s < samples; ++s) {
        auto wos = into.sample(wo, r(), r.pair(), mode);
        if (!usable(wos)) continue;
        // The way out toward wi, sampled from wi's side as light would come in.
        auto wis = into.sample(wi, r(), r.pair(), adjoint(mode));
        if (!usable(wis)) continue;
        Color beta = wos->f * (std::abs(wos->wi.z) / wos->pdf);
        bool at_top = true;
        Vector3 w = wos->wi;
        for (int depth = 0; depth < max_depth; ++depth) {
            if (depth > 3 && beta.max_component() < 0.25) {
                double q = std::max(0.0, 1 - beta.max_component());
                if (r() < q) break;
                beta = beta / (1 - q);
            }
            at_top = !at_top;  // across the layer to the other interface
            beta *= layer_tr(thickness, w);
            if (at_top) {
                // Back down from the coat's underside.
                auto bs = back.sample(-w, r(), r.pair(), mode);
                if (!usable(bs)) break;
                beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
                w = bs->wi;
                continue;
            }
            // At the base: light through the coat along the presampled way out...
            if (!base_specular) {
                double wt = 1;
                if (!coat_specular)
                    wt = power_heuristic(1, wis->pdf, 1, base_pdf(-w, -wis->wi));
                sum +=
                    beta * base_f(-w, -wis->wi) *
                    (std::abs(wis->wi.z) * wt * layer_tr(thickness, wis->wi) / wis->pdf) *
                    wis->f;
            }
            // ... and a bounce off the base, which may leave toward wi through the coat.
            auto bs = std::visit(
                [&](const auto& l) { return l.sample(-w, r(), r.pair(), mode); }, base);
            if (!usable(bs)) break;
            beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
            w = bs->wi;
            if (!coat_specular) {
                Color exit = coat.f(-w, wi, mode);
                if (!exit.is_black()) {
                    double wt = 1;
                    if (!base_specular) {
                        // The density with which the other strategy (the way out
                        // sampled from wi) makes this inside direction. pbrt-v4 takes
                        // the density of wi given the inside direction instead, a
                        // density over another measure, so that its weights do not sum
                        // to one; pbrt_weights reproduces it.
                        double other = pbrt_weights ? into.pdf(-w, wi, mode)
                                                    : into.pdf(wi, -w, adjoint(mode));
                        wt = power_heuristic(1, bs->pdf, 1, other);
                    }
                    sum += beta * exit * (layer_tr(thickness, bs->wi) * wt);
                }
            }
        }
    }
    return sum / double(samples);
}

double LayeredLobe::pdf(const Vector3& wo_in, const Vector3& wi_in,
                        TransportMode mode) const {
    Vector3 wo = wo_in, wi = wi_in;
    if (wo.z < 0) wo = -wo, wi = -wi;
    if (!same_hemisphere(wo, wi)) return 0;
    const bool coat_specular = is_specular(coat.flags());
    const bool base_specular =
        is_specular(std::visit([](const auto& l) { return l.flags(); }, base));
    const DielectricLobe into = only_transmission(coat);
    auto base_pdf = [&](const Vector3& a, const Vector3& b) {
        return std::visit([&](const auto& l) { return l.pdf(a, b, mode); }, base);
    };
    // The coat's reflection, plus an estimate of the density of paths through the coat,
    // off the base and out again (pbrt-v4's TRT term).
    double sum = only_reflection(coat).pdf(wo, wi, mode) * samples;
    WalkRng r{Rng(hash_dir(wi), hash_dir(wo))};
    for (int s = 0; s < samples; ++s) {
        auto wos = into.sample(wo, r(), r.pair(), mode);
        auto wis = into.sample(wi, r(), r.pair(), adjoint(mode));
        if (!usable(wos) || !usable(wis)) continue;
        if (coat_specular) {
            sum += base_pdf(-wos->wi, -wis->wi);
            continue;
        }
        auto rs = std::visit(
            [&](const auto& l) { return l.sample(-wos->wi, r(), r.pair(), mode); }, base);
        if (!usable(rs)) continue;
        if (base_specular) {
            sum += coat.pdf(-rs->wi, wi, mode);
            continue;
        }
        double rpdf = base_pdf(-wos->wi, -wis->wi);
        sum += power_heuristic(1, wis->pdf, 1, rpdf) * rpdf;
        double tpdf = coat.pdf(-rs->wi, wi, mode);
        sum += power_heuristic(1, rs->pdf, 1, tpdf) * tpdf;
    }
    // Mixed with the uniform density, as pbrt-v4 does, so that no direction is missed.
    return 0.9 * sum / samples + 0.1 * kInv4Pi;
}

std::optional<BsdfSample> LayeredLobe::sample(const Vector3& wo_in, double uc, Point2 u,
                                              TransportMode mode) const {
    const bool flip = wo_in.z < 0;
    const Vector3 wo = flip ? -wo_in : wo_in;
    auto out = [&](BsdfSample s) {
        if (flip) s.wi = -s.wi;
        if (!s.specular()) {
            // The walk's weight f / pdf, carried with the pdf estimate MIS uses.
            double p = pdf(wo_in, s.wi, mode);
            if (!(p > 0)) return std::optional<BsdfSample>();
            s.f = s.f * (p / s.pdf);
            s.pdf = p;
        }
        return std::optional<BsdfSample>(s);
    };
    auto bs = coat.sample(wo, uc, u, mode);
    if (!usable(bs)) return std::nullopt;
    if (!bs->transmission()) return out(*bs);  // reflected by the coat
    WalkRng r{Rng(hash_dir(wo), hash_values({bits(uc), bits(u.x), bits(u.y)}))};
    Color f = bs->f * std::abs(bs->wi.z);
    double p = bs->pdf;
    bool specular_path = bs->specular(), at_top = true;
    Vector3 w = bs->wi;
    for (int depth = 0; depth < max_depth; ++depth) {
        double rr = f.max_component() / p;
        if (depth > 3 && rr < 0.25) {
            double q = std::max(0.0, 1 - rr);
            if (r() < q) return std::nullopt;
            p *= 1 - q;
        }
        if (w.z == 0) return std::nullopt;
        at_top = !at_top;
        f *= layer_tr(thickness, w);
        std::optional<BsdfSample> s;
        double uc2 = r();
        Point2 u2 = r.pair();
        if (at_top)
            s = coat.sample(-w, uc2, u2, mode);
        else
            s = std::visit([&](const auto& l) { return l.sample(-w, uc2, u2, mode); },
                           base);
        if (!usable(s)) return std::nullopt;
        f *= s->f;
        p *= s->pdf;
        specular_path = specular_path && s->specular();
        w = s->wi;
        if (s->transmission()) {  // out through the coat
            uint32_t fl = kBxdfReflection | (specular_path ? kBxdfSpecular : kBxdfGlossy);
            return out(BsdfSample{f, w, p, fl});
        }
        f *= std::abs(s->wi.z);
    }
    return std::nullopt;
}

}  // namespace snell
