#include "snell/shading/bxdf.h"

#include <map>
#include <memory>
#include <mutex>
#include <vector>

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
    Vector3 wm = wo + wi;
    if (length_squared(wm) == 0) return 0;
    wm = normalize(wm);
    if (wm.z < 0) wm = -wm;
    return reflection_pdf(mf, wo, wm);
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
    if (!mf.effectively_smooth()) {
        Vector3 wm = wo + wi;
        if (length_squared(wm) > 0) {
            wm = normalize(wm);
            if (wm.z < 0) wm = -wm;
            p += ps * reflection_pdf(mf, wo, wm);
        }
    }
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

double GltfDielectricLobe::specular_probability(const Vector3& wo) const {
    double F = f0 + (1 - f0) * std::pow(1 - std::clamp(std::abs(wo.z), 0.0, 1.0), 5);
    double d = (1 - F) * base.average();
    return F + d > 0 ? F / (F + d) : 1;
}

Color GltfDielectricLobe::f(const Vector3& wo, const Vector3& wi, TransportMode) const {
    if (!same_hemisphere(wo, wi)) return {};
    Vector3 wm = wo + wi;
    if (length_squared(wm) == 0) return {};
    wm = normalize(wm);
    double vh = std::clamp(std::abs(dot(wo, wm)), 0.0, 1.0);
    double F = f0 + (1 - f0) * std::pow(1 - vh, 5);
    Color r = base * ((1 - F) * kInvPi);
    if (!mf.effectively_smooth()) r += Color(F * microfacet_reflection(mf, wo, wi, wm));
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
            double F = f0 + (1 - f0) * std::pow(1 - std::min(1.0, std::abs(wo.z)), 5);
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
    return BsdfSample{f(wo, wi, mode), wi, p,
                      kBxdfReflection | (uc < ps ? kBxdfGlossy : kBxdfDiffuse)};
}

double GltfDielectricLobe::pdf(const Vector3& wo, const Vector3& wi,
                               TransportMode) const {
    if (!same_hemisphere(wo, wi)) return 0;
    double ps = specular_probability(wo);
    double p = (1 - ps) * cosine_hemisphere_pdf(std::abs(wi.z));
    if (!mf.effectively_smooth()) {
        Vector3 wm = wo + wi;
        if (length_squared(wm) > 0) {
            wm = normalize(wm);
            if (wm.z < 0) wm = -wm;
            p += ps * reflection_pdf(mf, wo, wm);
        }
    }
    return p;
}

}  // namespace snell
