// BSDFs checked as Mitsuba's and pbrt-v4's suites check them: sampling against the
// density by a chi-square test over the sphere, the sampled value and density against
// eval and pdf, reciprocity, and energy (no lobe reflects more than it receives).
#include "snell/shading/bsdf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "snell/math/random.h"
#include "snell/sampling/warp.h"
#include "snell/shading/fresnel.h"
#include "snell/shading/metals.h"
#include "test_util.h"

namespace snell {
namespace {

Vector3 direction(double theta_deg, double phi_deg) {
    double t = radians(theta_deg), p = radians(phi_deg);
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

Bsdf make(const std::vector<std::pair<Lobe, Color>>& lobes) {
    Bsdf b(Frame(), Normal3(0, 0, 1));
    for (const auto& [l, w] : lobes) b.add(l, w);
    return b;
}

struct Case {
    std::string name;
    Bsdf bsdf;
    std::vector<Vector3> wo;
    TransportMode mode = TransportMode::kRadiance;
};

// KHR_materials_clearcoat over glTF's model: metal and transmission in these weights
// (the dielectric takes the rest), the coat of roughness `coat_alpha` (0: smooth).
GltfClearcoatLobe clearcoat(double metal, double transmission, double coat_alpha) {
    GltfClearcoatLobe l;
    l.base = Color(0.7, 0.5, 0.3);
    l.f0 = Color(0.04);
    l.mf = TrowbridgeReitz(0.35, 0.35);
    l.w_metal = metal, l.w_transmission = transmission;
    l.w_dielectric = 1 - metal - transmission;
    l.coat = 0.8;
    l.coat_mf = TrowbridgeReitz(coat_alpha, coat_alpha);
    return l;
}

std::vector<Case> cases() {
    auto au = metal_rgb("Au");
    double fdr = fresnel_diffuse_reflectance(1 / 1.5);
    static const float* table = coat_albedo_table(1.5, 0.25);
    std::vector<Vector3> up = {direction(30, 20), direction(72, 200)};
    std::vector<Vector3> both = {direction(35, 10), direction(70, 250),
                                 direction(140, 40), direction(100, 300)};
    return {
        {"lambert", make({{LambertLobe{Color(0.7)}, Color(1)}}), up},
        {"lambert seen from below",
         make({{LambertLobe{Color(0.7)}, Color(1)}}),
         {direction(150, 45)}},
        {"phong", make({{PhongLobe{Color(0.5), 20}, Color(1)}}), up},
        {"diffuse transmission",
         make({{LambertLobe{Color(0.3)}, Color(1)},
               {LambertTransmissionLobe{Color(0.6, 0.5, 0.4)}, Color(1)}}),
         both},
        {"rough conductor", make({{ConductorLobe{au->eta, au->k, {0.3, 0.3}}, Color(1)}}),
         up},
        {"anisotropic conductor",
         make({{ConductorLobe{au->eta, au->k, {0.12, 0.45}}, Color(1)}}), up},
        {"rough dielectric", make({{DielectricLobe{1.5, {0.3, 0.3}}, Color(1)}}), both},
        {"Beckmann conductor",
         make({{ConductorLobe{au->eta, au->k, TrowbridgeReitz::beckmann(0.3, 0.3)},
                Color(1)}}),
         up},
        {"anisotropic Beckmann conductor",
         make({{ConductorLobe{au->eta, au->k, TrowbridgeReitz::beckmann(0.12, 0.45)},
                Color(1)}}),
         up},
        {"Beckmann dielectric",
         make({{DielectricLobe{1.5, TrowbridgeReitz::beckmann(0.3, 0.3)}, Color(1)}}),
         both},
        {"rough dielectric, importance",
         make({{DielectricLobe{1.5, {0.3, 0.3}}, Color(1)}}), both,
         TransportMode::kImportance},
        {"rough dielectric below 1",
         make({{DielectricLobe{1 / 1.33, {0.25, 0.4}}, Color(1)}}), both},
        {"smooth plastic's base",
         make({{PlasticLobe{Color(0.6, 0.5, 0.4), 1.5, {}, fdr}, Color(1)}}), up},
        {"rough plastic",
         make({{PlasticLobe{Color(0.6, 0.5, 0.4), 1.5, {0.25, 0.25}, fdr, table},
                Color(1)}}),
         up},
        {"glTF dielectric",
         make({{GltfDielectricLobe{Color(0.5), Color(0.04), {0.3, 0.3}}, Color(1)}}), up},
        {"glTF dielectric, tinted and weaker specular",
         make({{GltfDielectricLobe{Color(0.5), Color(0.08, 0.04, 0.01), {0.3, 0.3}, 0.6},
                Color(1)}}),
         up},
        {"glTF clearcoat over a rough metal and dielectric",
         make({{clearcoat(0.4, 0, 0.1), Color(1)}}), up},
        {"glTF clearcoat, smooth, over a rough base",
         make({{clearcoat(0.4, 0, 0), Color(1)}}), up},
        {"glTF clearcoat over a transmission", make({{clearcoat(0, 0.7, 0.2), Color(1)}}),
         both},
        {"glTF clearcoat over a transmission, importance",
         make({{clearcoat(0, 0.7, 0.2), Color(1)}}), both, TransportMode::kImportance},
        {"a mix of lobes",
         make({{LambertLobe{Color(0.8)}, Color(0.3)},
               {ConductorLobe{au->eta, au->k, {0.2, 0.2}}, Color(0.7)},
               {MirrorLobe{Color(0.5)}, Color(0.2)}}),
         up},
    };
}

// Equal-area cells over the sphere: cos(theta) in nt bands, phi in np sectors.
constexpr int kNt = 16, kNp = 32;
int cell(const Vector3& w) {
    double c = std::clamp(w.z, -1.0, 1.0);
    int t = std::min(kNt - 1, static_cast<int>((c + 1) / 2 * kNt));
    double phi = std::atan2(w.y, w.x) + kPi;
    int p = std::min(kNp - 1, static_cast<int>(phi / (2 * kPi) * kNp));
    return t * kNp + p;
}

TEST(Bsdf, SamplesFollowTheirDensity) {
    const int n = 200000;
    int tests = 0;
    for (const Case& c : cases()) tests += static_cast<int>(c.wo.size());
    for (const Case& c : cases())
        for (const Vector3& wo : c.wo) {
            SCOPED_TRACE(c.name + ", wo.z = " + std::to_string(wo.z));
            Rng rng(7);
            std::vector<double> observed(kNt * kNp, 0), expected(kNt * kNp, 0);
            for (int i = 0; i < n; ++i) {
                double uc = rng.uniform();
                Point2 u{rng.uniform(), rng.uniform()};
                auto s = c.bsdf.sample(wo, uc, u, c.mode);
                if (!s || s->specular()) continue;
                observed[cell(s->wi)] += 1;
            }
            // The density integrated over each cell (24x24 midpoints: grazing refraction
            // has features 8x8 misses).
            const int k = 24;
            for (int t = 0; t < kNt; ++t)
                for (int p = 0; p < kNp; ++p) {
                    double sum = 0;
                    for (int a = 0; a < k; ++a)
                        for (int b = 0; b < k; ++b) {
                            double cz = -1 + 2 * (t + (a + 0.5) / k) / kNt;
                            double phi = 2 * kPi * (p + (b + 0.5) / k) / kNp - kPi;
                            double sz = safe_sqrt(1 - cz * cz);
                            Vector3 wi(sz * std::cos(phi), sz * std::sin(phi), cz);
                            sum += c.bsdf.pdf(wo, wi, c.mode);
                        }
                    double area = (2.0 / kNt) * (2 * kPi / kNp);
                    expected[t * kNp + p] = sum / (k * k) * area * n;
                }
            double p = test::chi_square_p(observed, expected);
            EXPECT_GT(p, 0.01 / tests) << "chi-square rejects the sampler";
        }
}

TEST(Bsdf, SampledValuesAgreeWithEvalAndPdf) {
    for (const Case& c : cases())
        for (const Vector3& wo : c.wo) {
            SCOPED_TRACE(c.name);
            Rng rng(11);
            for (int i = 0; i < 2000; ++i) {
                double uc = rng.uniform();
                Point2 u{rng.uniform(), rng.uniform()};
                auto s = c.bsdf.sample(wo, uc, u, c.mode);
                if (!s || s->specular()) continue;
                Color f = c.bsdf.f(wo, s->wi, c.mode);
                double pdf = c.bsdf.pdf(wo, s->wi, c.mode);
                for (int ch = 0; ch < 3; ++ch)
                    ASSERT_NEAR(s->f[ch], f[ch], 1e-9 * (1 + std::abs(f[ch])));
                ASSERT_NEAR(s->pdf, pdf, 1e-9 * (1 + pdf));
                ASSERT_GT(pdf, 0);
            }
        }
}

TEST(Bsdf, Reciprocity) {
    // f(wo, wi) n_i^2 = f(wi, wo) n_o^2 (Veach 1997, 5.2), n the index on each side.
    Rng rng(13);
    for (const Case& c : cases()) {
        // glTF's coat weights by the view's Fresnel (its fresnel_coat): not reciprocal
        // by design (GltfClearcoatLobe swaps the directions for importance instead).
        if (c.mode != TransportMode::kRadiance || c.name.find("clearcoat") != c.name.npos)
            continue;
        SCOPED_TRACE(c.name);
        for (int i = 0; i < 500; ++i) {
            Vector3 a = sample_uniform_sphere({rng.uniform(), rng.uniform()});
            Vector3 b = sample_uniform_sphere({rng.uniform(), rng.uniform()});
            double na = 1, nb = 1;
            if (c.name.find("dielectric") != std::string::npos &&
                c.name.find("glTF") == std::string::npos) {
                double eta = c.name.find("below") != std::string::npos ? 1 / 1.33 : 1.5;
                na = a.z > 0 ? 1 : eta;
                nb = b.z > 0 ? 1 : eta;
            }
            Color fab = c.bsdf.f(a, b), fba = c.bsdf.f(b, a);
            for (int ch = 0; ch < 3; ++ch)
                EXPECT_NEAR(fab[ch] * nb * nb, fba[ch] * na * na,
                            1e-9 * (1 + std::abs(fab[ch] * nb * nb)));
        }
    }
}

// The directional albedo E[f cos / pdf] (delta lobes included), from `n` samples.
double albedo(const Bsdf& b, const Vector3& wo, TransportMode mode, int n, double* se) {
    Rng rng(17);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        double uc = rng.uniform();
        Point2 u{rng.uniform(), rng.uniform()};
        auto s = b.sample(wo, uc, u, mode);
        double v = s ? s->f.average() * std::abs(s->wi.z) / s->pdf : 0;
        sum += v;
        sum2 += v * v;
    }
    double m = sum / n;
    *se = std::sqrt(std::max(0.0, sum2 / n - m * m) / n);
    return m;
}

TEST(Bsdf, NoLobeReflectsMoreThanItReceives) {
    for (const Case& c : cases()) {
        if (c.name == "phong" || c.name == "a mix of lobes") continue;  // user-weighted
        for (const Vector3& wo : c.wo) {
            SCOPED_TRACE(c.name);
            double se;
            // Energy (flux) is what is conserved across a refraction: importance mode.
            double a = albedo(c.bsdf, wo, TransportMode::kImportance, 100000, &se);
            EXPECT_LE(a, 1 + 4 * se + 1e-3);
        }
    }
}

// glTF's KHR_materials_specular and _clearcoat, term by term: a specular factor of 0
// leaves the Lambertian base; F runs from the tinted F0 to 1; a coat of weight 0 is the
// base's lobes in their weights; a coat over a black base is c Fc(N.V) times a
// Fresnel-free microfacet reflection; importance mode is radiance mode with the view
// swapped.
TEST(Bsdf, GltfSpecularAndClearcoatFollowTheirSpecification) {
    Rng rng(31);
    auto random_up = [&] {
        Vector3 w = sample_uniform_sphere({rng.uniform(), rng.uniform()});
        return w.z < 0 ? -w : w;
    };
    GltfDielectricLobe none{Color(0.6, 0.4, 0.2), Color(0.04), {0.3, 0.3}, 0};
    GltfDielectricLobe tinted{Color(0.6, 0.4, 0.2), Color(0.08, 0.04, 0.01), {0.3, 0.3}};
    EXPECT_EQ(tinted.fresnel(1), tinted.f0);
    EXPECT_NEAR(tinted.fresnel(0).r, 1, 1e-15);
    GltfClearcoatLobe bare = clearcoat(0.3, 0, 0.2);
    bare.coat = 0;
    GltfClearcoatLobe black = clearcoat(0, 0, 0.2);
    black.base = Color(0), black.specular = 0;
    ConductorLobe coat_alone{Color(1), Color(0), black.coat_mf, true};
    for (int i = 0; i < 200; ++i) {
        Vector3 wo = random_up(), wi = random_up();
        auto R = TransportMode::kRadiance;
        Color f = none.f(wo, wi, R);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], none.base[c] / kPi, 1e-15);
        Color split =
            ConductorLobe{bare.base, Color(0), bare.mf, true}.f(wo, wi, R) * 0.3 +
            GltfDielectricLobe{bare.base, bare.f0, bare.mf}.f(wo, wi, R) * 0.7;
        Color joined = bare.f(wo, wi, R);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(joined[c], split[c], 1e-12 * (1 + split[c]));
        double fc = 0.04 + 0.96 * std::pow(1 - wo.z, 5);
        EXPECT_NEAR(black.f(wo, wi, R).g, 0.8 * fc * coat_alone.f(wo, wi, R).g,
                    1e-12 * (1 + coat_alone.f(wo, wi, R).g));
        GltfClearcoatLobe full = clearcoat(0.3, 0, 0.2);
        Color a = full.f(wo, wi, TransportMode::kImportance), b = full.f(wi, wo, R);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-12 * (1 + b[c]));
    }
}

// Both distributions are normalized (the micro-normals' projected areas sum to the
// macro-surface's: the integral of D(wm) cos(wm) is 1), and Smith's G1 makes the
// visible normals project to the surface as seen from any w (the integral of
// G1(w) max(0, w.wm) D(wm) is cos(w); Beckmann's Lambda is a fit, good to 0.5%).
TEST(Microfacet, DistributionsAreNormalizedAndSmithsG1ConservesProjectedArea) {
    for (bool beckmann : {false, true})
        for (auto [ax, ay] : {std::pair{0.3, 0.3}, std::pair{0.15, 0.5}}) {
            SCOPED_TRACE(std::string(beckmann ? "Beckmann " : "GGX ") +
                         std::to_string(ax) + " x " + std::to_string(ay));
            TrowbridgeReitz d =
                beckmann ? TrowbridgeReitz::beckmann(ax, ay) : TrowbridgeReitz(ax, ay);
            Vector3 w = direction(60, 30);
            const int n = 1000;
            double norm = 0, proj = 0;
            // The hemisphere in (cos, phi) midpoints: d omega = d cos d phi.
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    double c = (i + 0.5) / n, phi = 2 * kPi * (j + 0.5) / n;
                    double sn = safe_sqrt(1 - c * c);
                    Vector3 wm(sn * std::cos(phi), sn * std::sin(phi), c);
                    double da = (1.0 / n) * (2 * kPi / n);
                    norm += d.D(wm) * c * da;
                    proj += d.G1(w) * std::max(0.0, dot(w, wm)) * d.D(wm) * da;
                }
            EXPECT_NEAR(norm, 1, 2e-3);
            EXPECT_NEAR(proj / w.z, 1, beckmann ? 5e-3 : 2e-3);
        }
}

TEST(Bsdf, LosslessLobesConserveEnergyExactly) {
    double fdr = fresnel_diffuse_reflectance(1 / 1.5);
    struct Lossless {
        const char* name;
        Bsdf bsdf;
    } lobes[] = {
        {"lambert", make({{LambertLobe{Color(1)}, Color(1)}})},
        {"lambert reflection and transmission",
         make({{LambertLobe{Color(0.4)}, Color(1)},
               {LambertTransmissionLobe{Color(0.6)}, Color(1)}})},
        {"mirror", make({{MirrorLobe{Color(1)}, Color(1)}})},
        {"smooth dielectric", make({{DielectricLobe{1.5, {}}, Color(1)}})},
        {"thin dielectric", make({{ThinDielectricLobe{1.5}, Color(1)}})},
        {"smooth plastic, white base",
         make({{PlasticLobe{Color(1), 1.5, {}, fdr}, Color(1)}})},
    };
    for (const auto& l : lobes)
        for (double theta : {5.0, 45.0, 80.0, 130.0}) {
            SCOPED_TRACE(std::string(l.name) + " at " + std::to_string(theta));
            if (theta > 90 && std::string(l.name).find("dielectric") == std::string::npos)
                continue;
            double se;
            double a = albedo(l.bsdf, direction(theta, 30), TransportMode::kImportance,
                              200000, &se);
            EXPECT_NEAR(a, 1, 4 * se + 1e-4);
        }
}

// The directional albedo by evaluation: the integral of f(wo, wi) cos over the upper
// hemisphere by cosine-weighted directions (pi E[f]).
double eval_albedo(const Bsdf& b, const Vector3& wo, int n, double* se) {
    Rng rng(29);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        Vector3 wi = sample_cosine_hemisphere({rng.uniform(), rng.uniform()});
        double v = b.f(wo, wi).average() * kPi;
        sum += v;
        sum2 += v * v;
    }
    double m = sum / n;
    *se = std::sqrt(std::max(0.0, sum2 / n - m * m) / n);
    return m;
}

LayeredLobe coated_diffuse(const Color& kd, double alpha, double thickness, int depth) {
    LayeredLobe l;
    l.coat = DielectricLobe{1.5, {alpha, alpha}};
    l.base = LambertLobe{kd};
    l.thickness = thickness;
    l.max_depth = depth;
    return l;
}

// pbrt-v4's layered random walk, checked where an exact answer exists: a smooth coat
// over a Lambertian base with no absorption and deep walks is the closed-form plastic
// (Weidlich and Wilkie's sum over internal reflections), by sampling and by evaluation
// alike; a white base then loses nothing. The layer's absorption and a shallower walk
// only lose energy, and every value is a fixed function of its directions.
TEST(Layered, ASmoothCoatOverLambertIsTheClosedFormPlastic) {
    double fdr = fresnel_diffuse_reflectance(1 / 1.5);
    for (Color kd : {Color(0.6, 0.5, 0.4), Color(1)}) {
        Bsdf layered = make({{coated_diffuse(kd, 0, 0, 400), Color(1)}});
        Bsdf plastic = make({{PlasticLobe{kd, 1.5, {}, fdr}, Color(1)}});
        for (double theta : {20.0, 65.0}) {
            SCOPED_TRACE(theta);
            Vector3 wo = direction(theta, 40);
            double se_a, se_b, se_c, se_d;
            double want = albedo(plastic, wo, TransportMode::kRadiance, 200000, &se_a);
            double sampled = albedo(layered, wo, TransportMode::kRadiance, 200000, &se_b);
            EXPECT_NEAR(sampled, want, 4 * (se_a + se_b) + 1e-3);
            // The diffuse part alone by evaluation (the coat's mirror is a delta).
            double diffuse_want = eval_albedo(plastic, wo, 100000, &se_c);
            double diffuse = eval_albedo(layered, wo, 100000, &se_d);
            EXPECT_NEAR(diffuse, diffuse_want, 4 * (se_c + se_d) + 1e-3);
            if (kd == Color(1)) {
                EXPECT_NEAR(sampled, 1, 4 * se_b + 1e-3);
            }
        }
    }
    Vector3 wo = direction(40, 10);
    double se;
    double lossless = albedo(make({{coated_diffuse(Color(0.8), 0.3, 0, 400), Color(1)}}),
                             wo, TransportMode::kRadiance, 100000, &se);
    double absorbing =
        albedo(make({{coated_diffuse(Color(0.8), 0.3, 0.05, 400), Color(1)}}), wo,
               TransportMode::kRadiance, 100000, &se);
    double shallow = albedo(make({{coated_diffuse(Color(0.8), 0.3, 0, 2), Color(1)}}), wo,
                            TransportMode::kRadiance, 100000, &se);
    EXPECT_LT(absorbing, lossless - 10 * se);
    EXPECT_LT(shallow, lossless - 10 * se);
    EXPECT_LE(lossless, 1 + 4 * se);
    LayeredLobe l = coated_diffuse(Color(0.5), 0.3, 0.01, 10);
    Vector3 a = direction(30, 0), b = direction(60, 120);
    EXPECT_EQ(l.f(a, b, TransportMode::kRadiance), l.f(a, b, TransportMode::kRadiance));
    EXPECT_EQ(l.pdf(a, b, TransportMode::kRadiance),
              l.pdf(a, b, TransportMode::kRadiance));
    EXPECT_GT(l.pdf(a, b, TransportMode::kRadiance), 0);
    EXPECT_EQ(l.f(a, -b, TransportMode::kRadiance), Color(0));  // nothing passes through
}

// A rough coat, where no closed form exists: sampling and evaluation estimate the same
// albedo (the walk's weights are unbiased for the value its evaluation estimates), for
// a coat over Lambert and over a rough conductor, while pbrt-v4's weights evaluate 2% to
// 15% brighter; and a smooth coat over a smooth conductor is a specular lobe whose
// samples are all delta.
TEST(Layered, SamplingAndEvaluationAgreeUnderARoughCoat) {
    auto au = metal_rgb("Au");
    LayeredLobe gold;
    gold.coat = DielectricLobe{1.5, {0.2, 0.2}};
    gold.base = ConductorLobe{au->eta / 1.5, au->k / 1.5, {0.35, 0.35}};
    for (const LayeredLobe& l :
         {coated_diffuse(Color(0.7, 0.4, 0.2), 0.4, 0.01, 10), gold}) {
        Bsdf b = make({{l, Color(1)}});
        for (double theta : {25.0, 60.0}) {
            SCOPED_TRACE(theta);
            Vector3 wo = direction(theta, 75);
            double se_s, se_e;
            double sampled = albedo(b, wo, TransportMode::kRadiance, 100000, &se_s);
            double evaluated = eval_albedo(b, wo, 100000, &se_e);
            EXPECT_NEAR(sampled, evaluated, 4 * (se_s + se_e) + 2e-3);
            EXPECT_LE(sampled, 1 + 4 * se_s);
            // pbrt-v4's weights evaluate brighter than its walks sample.
            LayeredLobe p = l;
            p.pbrt_weights = true;
            double pbrt = eval_albedo(make({{p, Color(1)}}), wo, 100000, &se_e);
            EXPECT_GT(pbrt, evaluated * 1.02);
            EXPECT_LT(pbrt, evaluated * 1.15);
        }
    }
    LayeredLobe mirror;
    mirror.coat = DielectricLobe{1.5, {}};
    mirror.base = ConductorLobe{au->eta / 1.5, au->k / 1.5, {}};
    EXPECT_EQ(mirror.flags(), kBxdfReflection | kBxdfSpecular);
    Rng rng(4);
    for (int i = 0; i < 100; ++i) {
        double uc = rng.uniform();
        Point2 u{rng.uniform(), rng.uniform()};
        auto s = mirror.sample(direction(35, 0), uc, u, TransportMode::kRadiance);
        if (s) {
            EXPECT_TRUE(s->specular());
        }
    }
}

TEST(Fresnel, DiffuseReflectanceMatchesPublishedValuesAndReciprocity) {
    // The hemispherical-cosine average for n = 1.5: about 0.092 from outside and 0.596
    // from inside (Egan and Hilgeman 1979's fit gives 0.0918 and 0.5965).
    double ext = fresnel_diffuse_reflectance(1.5),
           in = fresnel_diffuse_reflectance(1 / 1.5);
    EXPECT_NEAR(ext, 0.0918, 5e-4);
    EXPECT_NEAR(in, 0.5965, 5e-4);
    // What enters from all directions leaves in all directions: 1 - F_in = (1 - F_ext) /
    // n^2.
    for (double n : {1.2, 1.33, 1.5, 2.4})
        EXPECT_NEAR(1 - fresnel_diffuse_reflectance(1 / n),
                    (1 - fresnel_diffuse_reflectance(n)) / (n * n), 1e-6);
}

TEST(Fresnel, ComplexIndexReducesToTheDielectricAndMatchesMeasuredGold) {
    for (double c : {0.05, 0.3, 0.7, 1.0})
        EXPECT_NEAR(fresnel_complex(c, 1.5, 0.0), fresnel_dielectric(c, 1.0, 1.5), 1e-12);
    // Gold at normal incidence: R = ((n - 1)^2 + k^2) / ((n + 1)^2 + k^2); at 650 nm
    // (n = 0.166, k = 3.15) about 0.95, at 450 nm (n = 1.50, k = 1.88) about 0.38.
    auto r = [](double n, double k) {
        return ((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k);
    };
    auto red = metal_spectral("Au", 652.5), blue = metal_spectral("Au", 450.9);
    EXPECT_NEAR(fresnel_complex(1.0, red->eta, red->k), r(red->eta, red->k), 1e-12);
    EXPECT_GT(fresnel_complex(1.0, red->eta, red->k), 0.93);
    EXPECT_LT(fresnel_complex(1.0, blue->eta, blue->k), 0.45);
    // Its RGB reduction is yellow: red above green above blue.
    auto au = metal_rgb("Au");
    Color f0 = fresnel_complex(1.0, au->eta, au->k);
    EXPECT_GT(f0.r, f0.g);
    EXPECT_GT(f0.g, f0.b);
}

}  // namespace
}  // namespace snell
