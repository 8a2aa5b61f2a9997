// The tabulated warp and the measured BRDF. A measured file is made here from an analytic
// BRDF (Trowbridge-Reitz, Smith's height-correlated shadowing, a Fresnel term that varies
// with wavelength) exactly as the RGL database tabulates one, so that the material read
// from it can be held against the formula it came from.
#include "snell/shading/measured.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "snell/image/image.h"
#include "snell/io/scene_loader.h"
#include "snell/math/random.h"
#include "snell/scene/input_error.h"
#include "snell/shading/bxdf.h"
#include "snell/shading/microfacet.h"
#include "snell/spectrum/spectrum.h"
#include "test_util.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

// --- Tabulated2D ---

// A random positive 7x5 table over two parameters (3 and 2 values).
Tabulated2D random_table(bool distribution, std::vector<float>* raw = nullptr) {
    Rng rng(5);
    std::vector<float> v(3 * 2 * 5 * 7);
    for (float& x : v) x = float(0.05 + rng.uniform() * rng.uniform() * 4);
    if (raw) *raw = v;
    return Tabulated2D(v, 7, 5, {{0, 1, 3}, {-1, 1}}, distribution);
}

TEST(Tabulated2D, ADistributionIntegratesToOneAtEveryParameterPoint) {
    Tabulated2D t = random_table(true);
    for (double p0 : {0.0, 0.4, 2.5, 3.0})
        for (double p1 : {-1.0, 0.3}) {
            double params[2] = {p0, p1}, sum = 0;
            const int k = 240;
            for (int y = 0; y < k; ++y)
                for (int x = 0; x < k; ++x)
                    sum += t.eval({(x + 0.5) / k, (y + 0.5) / k}, params);
            EXPECT_NEAR(sum / (k * k), 1, 1e-4) << p0 << " " << p1;
        }
}

TEST(Tabulated2D, HugeValuesNormalizeAndNanPointsStayInTheSquare) {
    // Values near float's largest, whose sums a float would overflow (a fuzzer's find).
    std::vector<float> v(4 * 3, 3e38f);
    v[5] = 1e38f;
    Tabulated2D t(v, 4, 3, {}, true);
    double sum = 0;
    const int k = 200;
    for (int y = 0; y < k; ++y)
        for (int x = 0; x < k; ++x) sum += t.eval({(x + 0.5) / k, (y + 0.5) / k});
    EXPECT_NEAR(sum / (k * k), 1, 1e-4);
    double nan = std::nan("");
    EXPECT_TRUE(std::isfinite(t.eval({nan, 0.5})));
    Tabulated2D::Result s = t.sample({nan, nan});
    EXPECT_TRUE(s.p.x >= 0 && s.p.x <= 1 && s.p.y >= 0 && s.p.y <= 1);
    // A table of no mass samples nothing.
    Tabulated2D zero(std::vector<float>(12, 0.0f), 4, 3, {}, true);
    EXPECT_EQ(zero.sample({0.5, 0.5}).pdf, 0);
}

TEST(Tabulated2D, SampleAndInvertAreInversesAndAgreeOnTheDensity) {
    Tabulated2D t = random_table(true);
    Rng rng(9);
    for (int i = 0; i < 5000; ++i) {
        double params[2] = {3 * rng.uniform(), 2 * rng.uniform() - 1};
        Point2 u{rng.uniform(), rng.uniform()};
        Tabulated2D::Result s = t.sample(u, params);
        ASSERT_GT(s.pdf, 0);
        Tabulated2D::Result back = t.invert(s.p, params);
        EXPECT_NEAR(back.p.x, u.x, 2e-5);
        EXPECT_NEAR(back.p.y, u.y, 2e-5);
        EXPECT_NEAR(back.pdf, s.pdf, 1e-5 * s.pdf);
        EXPECT_NEAR(t.eval(s.p, params), s.pdf, 1e-5 * s.pdf);
    }
}

TEST(Tabulated2D, SamplesFollowTheDensity) {
    Tabulated2D t = random_table(true);
    double params[2] = {1.7, 0.2};
    const int cells = 12, n = 200000;
    std::vector<double> observed(cells * cells, 0), expected(cells * cells, 0);
    Rng rng(3);
    for (int i = 0; i < n; ++i) {
        Point2 u{rng.uniform(), rng.uniform()};
        Point2 p = t.sample(u, params).p;
        int cx = std::min(cells - 1, int(p.x * cells)),
            cy = std::min(cells - 1, int(p.y * cells));
        observed[cy * cells + cx] += 1;
    }
    const int k = 16;
    for (int cy = 0; cy < cells; ++cy)
        for (int cx = 0; cx < cells; ++cx) {
            double sum = 0;
            for (int a = 0; a < k; ++a)
                for (int b = 0; b < k; ++b)
                    sum += t.eval(
                        {(cx + (b + 0.5) / k) / cells, (cy + (a + 0.5) / k) / cells},
                        params);
            expected[cy * cells + cx] = sum / (k * k) / (cells * cells) * n;
        }
    EXPECT_GT(test::chi_square_p(observed, expected), 0.01);
}

TEST(Tabulated2D, ValuesAreKeptAtTheNodesAndBlendedBetweenParameters) {
    std::vector<float> raw;
    Tabulated2D t = random_table(false, &raw);
    auto at = [&](int p0, int p1, int x, int y) {
        return raw[((p0 * 2 + p1) * 5 + y) * 7 + x];
    };
    double p[2] = {1, -1};
    EXPECT_NEAR(t.eval({3 / 6.0, 2 / 4.0}, p), at(1, 0, 3, 2), 1e-6);
    // Half way between the parameter values 1 and 3, and between -1 and 1.
    double mid[2] = {2, 0};
    double expect =
        0.25 * (at(1, 0, 3, 2) + at(2, 0, 3, 2) + at(1, 1, 3, 2) + at(2, 1, 3, 2));
    EXPECT_NEAR(t.eval({3 / 6.0, 2 / 4.0}, mid), expect, 1e-6);
    // Bilinear between nodes.
    double e = 0.5 * (at(1, 0, 3, 2) + at(1, 0, 4, 2));
    EXPECT_NEAR(t.eval({3.5 / 6.0, 2 / 4.0}, p), e, 1e-6);
}

// --- the tensor file and the measured BRDF ---

TensorField floats(std::vector<uint64_t> shape, const std::vector<float>& v) {
    TensorField f;
    f.dtype = 10;  // float32
    f.shape = std::move(shape);
    f.data.resize(v.size() * 4);
    std::memcpy(f.data.data(), v.data(), f.data.size());
    return f;
}

TensorField bytes(const std::string& s) {
    TensorField f;
    f.dtype = 1;
    f.shape = {s.size()};
    f.data.assign(s.begin(), s.end());
    return f;
}

constexpr double kAlpha = 0.3;
const double kLambda[4] = {360, 500, 650, 830};
const double kFresnel[4] = {0.9, 0.8, 0.6, 0.5};

double theta_of_u(double u) { return u * u * kPi / 2; }
double phi_of_u(double u) { return (2 * u - 1) * kPi; }
Vector3 spherical(double theta, double phi) {
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
            std::cos(theta)};
}

// The analytic BRDF, in the shading frame, at a Fresnel value.
double ggx_f(const Vector3& wo, const Vector3& wi, double fresnel) {
    TrowbridgeReitz mf(kAlpha, kAlpha);
    if (wo.z <= 0 || wi.z <= 0) return 0;
    Vector3 wm = normalize(wo + wi);
    return fresnel * mf.D(wm) / (1 + mf.lambda(wo) + mf.lambda(wi)) / (4 * wo.z * wi.z);
}

// Writes the RGL tables of the analytic BRDF (isotropic: one azimuth of incidence).
std::string write_ggx_file() {
    std::string path = (fs::path(test::temp_dir()) / "ggx.bsdf").string();
    TrowbridgeReitz mf(kAlpha, kAlpha);
    const int n = 33, nt = 9, nl = 4;
    std::vector<float> theta_i(nt), phi_i = {0}, lambda(kLambda, kLambda + nl);
    for (int k = 0; k < nt; ++k) theta_i[k] = float(theta_of_u(k / double(nt - 1)));
    std::vector<float> ndf(2 * n), sigma(2 * n);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < n; ++x) {
            double t = theta_of_u(x / double(n - 1));
            ndf[y * n + x] = float(mf.D(spherical(t, 0)));
            double c = std::cos(t), s = std::sin(t);
            sigma[y * n + x] =
                float(0.5 * (c + std::sqrt(c * c + kAlpha * kAlpha * s * s)));
        }
    std::vector<float> vndf(nt * n * n), lum(nt * n * n), spectra(nt * nl * n * n);
    for (int k = 0; k < nt; ++k) {
        Vector3 wo = spherical(theta_i[k], 0);
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                double u = x / double(n - 1), v = y / double(n - 1);
                Vector3 wm = spherical(theta_of_u(u), phi_of_u(v));
                double jac = 2 * kPi * kPi * u * std::sin(theta_of_u(u));
                vndf[(k * n + y) * n + x] =
                    float(mf.D(wm) * std::max(0.0, dot(wo, wm)) * jac);
                lum[(k * n + y) * n + x] = float(0.5 + u * v);
            }
    }
    // The spectra live in the visible-normal warp's sample space: each node's normal is
    // where that warp takes it.
    Tabulated2D warp(vndf, n, n, {phi_i, theta_i}, true);
    for (int k = 0; k < nt; ++k) {
        Vector3 wo = spherical(theta_i[k], 0);
        double params[2] = {0, theta_i[k]};
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                Point2 m = warp.sample({x / double(n - 1), y / double(n - 1)}, params).p;
                Vector3 wm = spherical(theta_of_u(m.x), phi_of_u(m.y));
                Vector3 wi = wm * (2 * dot(wo, wm)) - wo;
                double g = wi.z > 0
                               ? (1 + mf.lambda(wo)) / (1 + mf.lambda(wo) + mf.lambda(wi))
                               : 0;
                for (int l = 0; l < nl; ++l)
                    spectra[((k * nl + l) * n + y) * n + x] = float(kFresnel[l] * g);
            }
    }
    TensorFields fields = {
        {"description", bytes("snell test: Trowbridge-Reitz alpha 0.3")},
        {"jacobian", bytes("\1")},
        {"theta_i", floats({uint64_t(nt)}, theta_i)},
        {"phi_i", floats({1}, phi_i)},
        {"wavelengths", floats({uint64_t(nl)}, lambda)},
        {"ndf", floats({2, uint64_t(n)}, ndf)},
        {"sigma", floats({2, uint64_t(n)}, sigma)},
        {"vndf", floats({1, uint64_t(nt), uint64_t(n), uint64_t(n)}, vndf)},
        {"luminance", floats({1, uint64_t(nt), uint64_t(n), uint64_t(n)}, lum)},
        {"spectra",
         floats({1, uint64_t(nt), uint64_t(nl), uint64_t(n), uint64_t(n)}, spectra)},
    };
    EXPECT_TRUE(write_tensor_file(path, fields));
    return path;
}

const MeasuredBrdf& ggx() {
    static std::shared_ptr<const MeasuredBrdf> b = MeasuredBrdf::load(write_ggx_file());
    return *b;
}

TEST(MeasuredBrdf, ReproducesTheBrdfItWasTabulatedFrom) {
    const MeasuredBrdf& b = ggx();
    EXPECT_TRUE(b.isotropic());
    EXPECT_EQ(b.description(), "snell test: Trowbridge-Reitz alpha 0.3");
    Rng rng(21);
    double worst = 0;
    for (int i = 0; i < 2000; ++i) {
        double to = radians(70 * rng.uniform()), ti = radians(70 * rng.uniform());
        double po = 2 * kPi * rng.uniform(), pi = 2 * kPi * rng.uniform();
        Vector3 wo = spherical(to, po), wi = spherical(ti, pi);
        double lambda[3] = {500, 650, 575};
        double expect = ggx_f(wo, wi, kFresnel[1]);
        Color f = b.f(wo, wi, lambda);
        // Where the lobe is, the tables hold it within a few percent; far from it, the
        // value is small and its absolute error smaller still.
        double err = std::abs(f[0] - expect) / (expect + 0.05);
        worst = std::max(worst, err);
        EXPECT_NEAR(f[1] / std::max(f[0], 1e-12), kFresnel[2] / kFresnel[1], 1e-3)
            << "the wavelengths' ratio, wherever f > 0";
        EXPECT_NEAR(f[2] / std::max(f[0], 1e-12), 0.7 / kFresnel[1], 1e-3)
            << "575 nm: between 500 and 650 linearly";
        // Two-sided: the same from below.
        Color g = b.f(-wo, -wi, lambda);
        EXPECT_NEAR(g[0], f[0], 1e-12 + 1e-9 * f[0]);
        EXPECT_EQ(b.f(wo, -wi, lambda)[0], 0);
    }
    EXPECT_LT(worst, 0.025);
}

TEST(MeasuredBrdf, SamplingAgreesWithEvalAndPdf) {
    const MeasuredBrdf& b = ggx();
    Rng rng(31);
    for (double theta : {0.0, 25.0, 55.0, 80.0}) {
        Vector3 wo = spherical(radians(theta), 0.7);
        for (int i = 0; i < 2000; ++i) {
            Point2 u{rng.uniform(), rng.uniform()};
            auto s = b.sample(wo, u, nullptr);
            if (!s) continue;
            EXPECT_GT(s->wi.z, 0);
            double pdf = b.pdf(wo, s->wi);
            EXPECT_NEAR(s->pdf, pdf, 2e-4 * pdf) << theta;
            Color f = b.f(wo, s->wi, nullptr);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(s->f[c], f[c], 2e-4 * f[c] + 1e-9);
        }
    }
}

TEST(MeasuredBrdf, SamplesFollowTheDensityOverTheHemisphere) {
    const MeasuredBrdf& b = ggx();
    const int nt = 12, np = 24, n = 200000, k = 12;
    for (double theta : {20.0, 60.0}) {
        Vector3 wo = spherical(radians(theta), 1.1);
        std::vector<double> observed(nt * np, 0), expected(nt * np, 0);
        Rng rng(41);
        int drawn = 0;
        for (int i = 0; i < n; ++i) {
            auto s = b.sample(wo, {rng.uniform(), rng.uniform()}, nullptr);
            if (!s) continue;
            ++drawn;
            int t = std::min(nt - 1, int(s->wi.z * nt));
            double phi = std::atan2(s->wi.y, s->wi.x) + kPi;
            observed[t * np + std::min(np - 1, int(phi / (2 * kPi) * np))] += 1;
        }
        double total = 0;
        for (int t = 0; t < nt; ++t)
            for (int p = 0; p < np; ++p) {
                double sum = 0;
                for (int a = 0; a < k; ++a)
                    for (int c = 0; c < k; ++c) {
                        double cz = (t + (a + 0.5) / k) / nt;
                        double phi = 2 * kPi * (p + (c + 0.5) / k) / np - kPi;
                        double sz = std::sqrt(1 - cz * cz);
                        sum += b.pdf(wo, {sz * std::cos(phi), sz * std::sin(phi), cz});
                    }
                expected[t * np + p] = sum / (k * k) * (1.0 / nt) * (2 * kPi / np);
                total += expected[t * np + p];
            }
        // The density integrates to the share of samples drawn (those that reflect
        // below the horizon are lost, as in pbrt-v4).
        EXPECT_NEAR(total, double(drawn) / n, 0.01) << theta;
        for (double& e : expected) e *= n;
        EXPECT_GT(test::chi_square_p(observed, expected), 0.001) << theta;
    }
}

// The analytic BRDF's albedo (Fresnel 1) by quadrature over the hemisphere.
double ggx_albedo(const Vector3& wo) {
    double sum = 0;
    const int k = 400;
    for (int a = 0; a < k; ++a)
        for (int c = 0; c < k; ++c) {
            double cz = (a + 0.5) / k, phi = 2 * kPi * (c + 0.5) / k;
            double sz = std::sqrt(1 - cz * cz);
            Vector3 wi(sz * std::cos(phi), sz * std::sin(phi), cz);
            sum += ggx_f(wo, wi, 1) * cz;
        }
    return sum * 2 * kPi / (k * k);
}

TEST(MeasuredBrdf, AlbedoAndColourMatchTheAnalyticBrdf) {
    const MeasuredBrdf& b = ggx();
    for (double theta : {0.0, 45.0}) {
        Vector3 wo = spherical(radians(theta), 0.3);
        double expect = ggx_albedo(wo);
        double lambda[3] = {360, 500, 830};
        Color sum;
        const int m = 256;
        for (int y = 0; y < m; ++y)
            for (int x = 0; x < m; ++x)
                if (auto s = b.sample(wo, {(x + 0.5) / m, (y + 0.5) / m}, lambda))
                    sum += s->f * (s->wi.z / s->pdf);
        sum = sum / double(m * m);
        EXPECT_NEAR(sum[0], kFresnel[0] * expect, 0.03 * expect) << theta;
        EXPECT_NEAR(sum[1], kFresnel[1] * expect, 0.03 * expect) << theta;
        EXPECT_NEAR(sum[2], kFresnel[3] * expect, 0.03 * expect) << theta;
    }
    // In RGB: the Fresnel spectrum's colour under D65 times the albedo.
    std::vector<double> pairs;
    for (int l = 0; l < 4; ++l) {
        pairs.push_back(kLambda[l]);
        pairs.push_back(kFresnel[l]);
    }
    Color rgb = tabulated_spectrum_rgb(pairs, false) * ggx_albedo({0, 0, 1});
    EXPECT_LT(rgb.r, rgb.b);  // the Fresnel term falls with wavelength
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.albedo()[c], rgb[c], 0.03 * rgb[c]) << c;
}

TEST(TensorFile, ReadsWhatWasWrittenAndRejectsDamagedFiles) {
    std::string path = (fs::path(test::temp_dir()) / "tensor.bsdf").string();
    TensorFields f = {{"a", floats({2, 3}, {1, 2, 3, 4, 5, 6})}, {"name", bytes("xyz")}};
    ASSERT_TRUE(write_tensor_file(path, f));
    TensorFields r = read_tensor_file(path);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[0].first, "a");
    EXPECT_EQ(r[0].second.shape, (std::vector<uint64_t>{2, 3}));
    EXPECT_EQ(r[0].second.data, f[0].second.data);
    EXPECT_EQ(r[1].second.data, f[1].second.data);
    std::string bytes_of;
    {
        std::ifstream in(path, std::ios::binary);
        bytes_of.assign(std::istreambuf_iterator<char>(in), {});
    }
    auto expect_error = [&](const std::string& content, const std::string& words) {
        {
            std::ofstream out(path, std::ios::binary);
            out << content;
        }
        try {
            read_tensor_file(path);
            ADD_FAILURE() << "accepted: " << words;
        } catch (const InputError& e) {
            std::string what = e.what();
            EXPECT_NE(what.find(path + ": error: "), what.npos) << what;
            EXPECT_NE(what.find(words), what.npos) << what;
        }
    };
    expect_error("not a tensor", "not a tensor file");
    expect_error(bytes_of.substr(0, 30), "truncated");
    expect_error(bytes_of.substr(0, bytes_of.size() - 2), "extends past the end");
    std::string v2 = bytes_of;
    v2[12] = 2;
    expect_error(v2, "version 2.0");
    // A BRDF file needs its fields.
    try {
        MeasuredBrdf::load(path + ".missing");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
    }
    ASSERT_TRUE(write_tensor_file(path, f));
    try {
        MeasuredBrdf::load(path);
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("the field 'theta_i' is missing"),
                  std::string::npos)
            << e.what();
    }
    fs::remove(path);
}

TEST(MeasuredMaterial, ASphereUnderAUniformSkyShowsTheAlbedo) {
    // Lit by a sky of radiance 1 and seen along its normal, a convex surface shows its
    // directional albedo (nothing else reaches it): at the centre of the sphere, the
    // measured BRDF's albedo from the normal.
    std::string file = write_ggx_file();
    auto scene = load_scene_string(
        "version: 1\nimage: {width: 9, height: 9}\n"
        "camera: {position: [0, 0, 10], look_at: [0, 0, 0], fov: 1}\n"
        "render: {integrator: path, samples: 4096, max_depth: 3}\n"
        "lights: [{type: environment, color: 1}]\n"
        "materials: {m: {type: measured, file: '" +
            file +
            "'}}\n"
            "objects: [{type: sphere, radius: 1, material: m}]\n",
        "measured.yaml", test::temp_dir());
    Image img = test::render_scene(*scene);
    Color centre = img.at(4, 4);
    Color expect = ggx().albedo();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(centre[c], expect[c], 0.03 * expect[c]) << c;
    // Spectrally, the tables' spectra at the path's wavelengths under the sky's D65:
    // the same colour.
    scene->options.spectral = true;
    Color spectral = test::render_scene(*scene).at(4, 4);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(spectral[c], expect[c], 0.04 * expect[c]) << c;
    EXPECT_NE(spectral[0], centre[0]) << "the spectral render took the RGB path";
    std::string error;
    try {
        load_scene_string(
            "version: 1\ncamera: {position: [0, 0, 5], look_at: [0, 0, 0]}\n"
            "materials: {m: {type: measured, file: nothing.bsdf}}\n"
            "objects: [{type: sphere, material: m}]\n",
            "bad.yaml", test::temp_dir());
    } catch (const InputError& e) {
        error = e.what();
    }
    EXPECT_NE(error.find("bad.yaml:3:"), error.npos) << error;
    EXPECT_NE(error.find("measured.file: cannot load 'nothing.bsdf'"), error.npos)
        << error;
}

}  // namespace
}  // namespace snell
