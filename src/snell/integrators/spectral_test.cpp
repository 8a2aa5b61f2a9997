// Spectral transport end to end: the uplift under the path tracer (a diffuse furnace),
// light spectra, dispersion through a prism by Snell's law with the Sellmeier index,
// and the scene keys' errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "snell/shading/material.h"
#include "snell/spectrum/color_space.h"
#include "snell/spectrum/spectrum.h"
#include "snell/spectrum/white_balance.h"
#include "test_util.h"

namespace snell {
namespace {

Color mean_of(const Image& img) {
    Color m;
    for (const Color& c : img.pixels) m += c;
    return m / static_cast<double>(img.pixels.size());
}

std::string furnace(const std::string& render, const std::string& albedo,
                    const std::string& light = "color: 1") {
    return R"(version: 1
image: {width: 8, height: 8}
camera: {position: [0, 0, 4], look_at: [0, 0, 0], fov: 8}
render: {integrator: path, max_depth: 50, )" +
           render + R"(}
lights: [{type: environment, )" +
           light + R"(}]
objects:
  - {type: sphere, radius: 1, material: {type: diffuse, reflectance: )" +
           albedo + "}}\n";
}

// A convex diffuse ball under a uniform sky of radiance 1 reflects its albedo: the
// spectral render of RGB albedos (uplifted spectra, D65 light) gives those albedos
// within 1%, and white stays white at every wavelength.
TEST(Spectral, DiffuseFurnaceReproducesRgbAlbedos) {
    const std::pair<const char*, Color> albedos[] = {
        {"[1, 1, 1]", Color(1)},
        {"[0.7, 0.4, 0.2]", {0.7, 0.4, 0.2}},
        {"[0.1, 0.5, 0.9]", {0.1, 0.5, 0.9}}};
    for (const auto& [rgb, want] : albedos) {
        auto scene = test::scene_from(furnace("spectral: true, samples: 256", rgb));
        ASSERT_TRUE(scene->options.spectral);
        Color m = mean_of(test::render_scene(*scene));
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(m[k], want[k], 0.01) << rgb << " " << k;
    }
}

// volpath, bdpt and sppm carry the same wavelengths: the furnace under each, and a ball
// of a coloured medium that scatters without absorbing, which stays white at every
// wavelength (energy conservation).
TEST(Spectral, VolpathAndBdptRenderSpectraToo) {
    for (const char* integrator : {"volpath", "bdpt", "sppm", "distributed"}) {
        std::string s = furnace("spectral: true, samples: 256", "[0.7, 0.4, 0.2]");
        s.replace(s.find("integrator: path"), 16,
                  std::string("integrator: ") + integrator);
        Color m = mean_of(test::render_text(s));
        Color want(0.7, 0.4, 0.2);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(m[k], want[k], 0.012) << integrator;
    }
    Image img = test::render_text(R"(version: 1
image: {width: 16, height: 16}
camera: {position: [0, 0, 4], look_at: [0, 0, 0], fov: 40}
render: {integrator: volpath, samples: 256, max_depth: 1000, spectral: true}
media:
  cloud: {sigma_s: [2, 1.5, 1], g: 0.6}
lights: [{type: environment, color: 1}]
objects:
  - {type: sphere, radius: 1, interior: cloud}
)");
    // Seeds 0-3 give 0.9977-1.0035 in every channel: the tolerance is their noise.
    Color m = mean_of(img);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(m[k], 1.0, 0.01);
}

// The distributed integrator's ambient term in a spectral render: the RGB ambient
// light as an illuminant times the uplifted k_a C, the RGB render's value within 1% (a
// grey light: a coloured one times a coloured surface differs, as any product of
// spectra differs from the product of their RGB).
TEST(Spectral, TheDistributedIntegratorsAmbientTermIsSpectralToo) {
    for (const char* material : {"{type: phong, color: [0.7, 0.4, 0.2], ambient: 0.8}",
                                 "{type: diffuse, reflectance: [0.1, 0.5, 0.9]}"}) {
        Color m[2];
        for (int spectral = 0; spectral < 2; ++spectral) {
            std::string text = std::string(R"(version: 1
image: {width: 8, height: 8}
camera: {position: [0, 0, 4], look_at: [0, 0, 0], fov: 8}
render: {integrator: distributed, samples: 64, ambient: 0.5, spectral: )") +
                               (spectral ? "true" : "false") + R"(}
objects:
  - {type: sphere, radius: 1, material: )" +
                               material + "}\n";
            m[spectral] = mean_of(test::render_text(text));
        }
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(m[1][k], m[0][k], 0.01 * m[0][k] + 1e-3) << material << " " << k;
        EXPECT_GT(m[0].average(), 0.05);
    }
}

// The same, per pixel, deterministic: the same seed gives the same image on 1 and 2
// threads.
TEST(Spectral, SameImageOnAnyThreadCount) {
    auto scene =
        test::scene_from(furnace("spectral: true, samples: 16", "[0.7, 0.4, 0.2]"));
    Image a = test::render_scene(*scene, "", 1);
    auto scene2 =
        test::scene_from(furnace("spectral: true, samples: 16", "[0.7, 0.4, 0.2]"));
    Image b = test::render_scene(*scene2, "", 2);
    EXPECT_EQ(test::max_difference(a, b), 0.0);
}

// A sky with a blackbody spectrum seen on a white ball: the spectral render and the RGB
// render (which uses the spectrum's sRGB) agree, and both are the blackbody's colour.
TEST(Spectral, LightSpectraMatchTheirRgbReduction) {
    std::string error;
    SpectrumPtr s = named_light_spectrum("blackbody 2700", &error);
    Color want = xyz_to_rgb(ColorSpace::kSrgb) * spectrum_to_xyz(*s) * 2;
    for (const char* mode : {"spectral: true", "spectral: false"}) {
        auto scene =
            test::scene_from(furnace(std::string(mode) + ", samples: 256", "[1, 1, 1]",
                                     "color: 1, intensity: 2, spectrum: blackbody 2700"));
        EXPECT_TRUE(scene->spectral_used);
        Color m = mean_of(test::render_scene(*scene));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(m[k], want[k], 0.01 * want[k] + 1e-3) << mode;
    }
    // Without render.spectral, a spectral light turns it on for path (and not for the
    // RGB-only integrators).
    auto on = test::scene_from(furnace("samples: 1", "0.5", "spectrum: D65"));
    EXPECT_TRUE(on->options.spectral);
    std::string w = furnace("samples: 1", "0.5", "spectrum: D65");
    w.replace(w.find("integrator: path"), 16, "integrator: whitted");
    EXPECT_FALSE(test::scene_from(w)->options.spectral);
}

// Emitting surfaces with a spectrum (an emissive material's emission_spectrum, an area
// light's spectrum), seen directly and lighting a white wall: the spectral render and
// the RGB render (the spectrum's sRGB) agree, and both are the blackbody's colour.
TEST(Spectral, EmissionSpectraOnSurfacesAndAreaLights) {
    std::string error;
    SpectrumPtr s = named_light_spectrum("blackbody 3000", &error);
    Color want = xyz_to_rgb(ColorSpace::kSrgb) * spectrum_to_xyz(*s) * 2;
    for (const char* emitter :
         {"objects: [{type: sphere, radius: 5, material: {type: diffuse, reflectance: 0, "
          "emission: 2, emission_spectrum: blackbody 3000, two_sided: true}}]",
          "lights: [{type: area, corner: [-20, -20, -1], u: [40, 0, 0], v: [0, 40, 0], "
          "intensity: 2, spectrum: blackbody 3000}]\nobjects: [{type: sphere, radius: "
          "0.001, center: [50, 50, 50]}]"}) {
        for (const char* mode : {"true", "false"}) {
            auto scene = test::scene_from(std::string(R"(version: 1
image: {width: 8, height: 8}
camera: {position: [0, 0, 0], look_at: [0, 0, -1], fov: 20}
render: {integrator: path, samples: 256, spectral: )") +
                                          mode + "}\n" + emitter + "\n");
            EXPECT_TRUE(scene->spectral_used);
            Color m = mean_of(test::render_scene(*scene));
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(m[k], want[k], 0.01 * want[k] + 1e-3)
                    << mode << " " << emitter;
        }
    }
}

// The chapter's prism (15.11-15.12): a ray through a 60-degree BK7 prism, refracted at
// both faces by the material at the path's hero wavelength, leaves deviated by
// delta = theta1 + theta2' - A with the Sellmeier index, each wavelength by its own.
TEST(Spectral, PrismDeviationFollowsSnellWithTheSellmeierIndex) {
    DielectricMaterial glass(1.5, FloatTexture(0), FloatTexture(0), false, nullptr);
    Dispersion bk7 = *named_glass("BK7");
    glass.set_dispersion(bk7);
    const double A = std::numbers::pi / 3, theta1 = 50 * std::numbers::pi / 180;
    // Face 1 has outward normal (0, 0, 1) in the xz plane; face 2's is turned from it by
    // 180 degrees - A about the y axis (the prism's edge), as in a triangle of apex A.
    auto face = [](double angle) {
        IsectPoint i;
        Vector3 n(-std::sin(angle), 0, std::cos(angle));
        i.normal = i.geometric_normal = Normal3(n);
        i.dpdu = {std::cos(angle), 0, std::sin(angle)};
        i.dpdv = {0, 1, 0};
        return i;
    };
    double deviations[2];
    int k = 0;
    for (double u : {0.2, 0.7}) {
        SampledWavelengths lambda = SampledWavelengths::sample_visible(u);
        double nm = lambda[0], n = bk7.n(nm);
        MaterialContext ctx;
        ctx.lambda = &lambda;
        // In along the incidence angle theta1 to face 1 (from above).
        Vector3 d0(std::sin(theta1), 0, -std::cos(theta1));
        Bsdf b1 = make_bsdf(glass, face(0), ctx);
        EXPECT_TRUE(lambda.secondary_terminated());  // dispersion keeps the hero alone
        auto s1 = b1.sample(-d0, 0.9999, {0.5, 0.5});
        ASSERT_TRUE(s1 && s1->transmission());
        EXPECT_NEAR(std::asin(std::abs(s1->wi.x)), std::asin(std::sin(theta1) / n), 1e-9);
        Bsdf b2 = make_bsdf(glass, face(A - std::numbers::pi), ctx);
        auto s2 = b2.sample(-s1->wi, 0.9999, {0.5, 0.5});
        ASSERT_TRUE(s2 && s2->transmission());
        double t1p = std::asin(std::sin(theta1) / n);
        double t2p = std::asin(n * std::sin(A - t1p));
        double want = theta1 + t2p - A;
        double got = std::acos(std::clamp(dot(d0, s2->wi), -1.0, 1.0));
        EXPECT_NEAR(got, want, 1e-9) << nm << " nm";
        deviations[k++] = got;
        EXPECT_GT(nm, 360);
    }
    // Shorter wavelengths bend more (normal dispersion): u = 0.2 is bluer than 0.7.
    EXPECT_GT(deviations[0], deviations[1]);
}

TEST(Spectral, NamedGlassesHaveTheirCataloguedIndex) {
    // n_d of the catalogues (Schott; Malitson; water at 20 C; diamond).
    const std::pair<const char*, double> want[] = {
        {"BK7", 1.5168},          {"BaK1", 1.5725},   {"SF11", 1.78472},
        {"fused silica", 1.4585}, {"water", 1.3330},  {"diamond", 2.4173},
        {"BAF10", 1.67003},       {"FK51A", 1.48656}, {"LASF9", 1.85025},
        {"SF5", 1.67271},         {"SF10", 1.72828}};
    for (auto [name, nd] : want) EXPECT_NEAR(named_glass(name)->n_d(), nd, 2e-4) << name;
    EXPECT_GT(named_glass("SF11")->n(450), named_glass("SF11")->n(650));
    EXPECT_GT(named_glass("LASF9")->n(450), named_glass("LASF9")->n(650));
    // A table: exact at its points, linear between them, held beyond its ends.
    Dispersion t;
    t.law = Dispersion::Law::kTable;
    t.table = {400, 1.6, 500, 1.55, 700, 1.5};
    EXPECT_DOUBLE_EQ(t.n(500), 1.55);
    EXPECT_DOUBLE_EQ(t.n(450), 1.575);
    EXPECT_DOUBLE_EQ(t.n(600), 1.525);
    EXPECT_DOUBLE_EQ(t.n(380), 1.6);
    EXPECT_DOUBLE_EQ(t.n(800), 1.5);
    auto scene = test::scene_from(R"(version: 1
camera: {position: [0, 0, 4], look_at: [0, 0, 0]}
objects: [{type: sphere, material: {type: dielectric, ior: {table: [400, 1.6, 500, 1.55, 700, 1.5]}}}]
)");
    EXPECT_TRUE(scene->spectral_used);  // a dispersive glass makes the render spectral
}

TEST(Spectral, BadInputIsALocatedError) {
    auto err = [](const std::string& ior) {
        return test::load_error(R"(version: 1
camera: {position: [0, 0, 4], look_at: [0, 0, 0]}
objects:
  - {type: sphere, material: {type: dielectric, ior: )" +
                                ior + "}}\n");
    };
    EXPECT_NE(err("{sellmeier: [-0.9, 0, 0, 0.01, 0.01, 0.01]}").find("index of"),
              std::string::npos);
    EXPECT_NE(err("{cauchy: [1.5]}").find("expected a list of 2 numbers"),
              std::string::npos);
    EXPECT_NE(err("{abbe: [1.5, 60]}").find("unknown dispersion law"), std::string::npos);
    EXPECT_NE(err("{table: [400, 1.5, 300, 1.6]}").find("the wavelengths must increase"),
              std::string::npos);
    EXPECT_NE(err("{table: [400, 1.5, 500]}").find("expected pairs"), std::string::npos);
    EXPECT_NE(err("{table: [400, 0.9, 700, 1.5]}").find("index of"), std::string::npos);
    EXPECT_NE(err("flint").find("a named glass"), std::string::npos);
    EXPECT_NE(err("{cauchy: [0.8, 0.001]}").find("test.yaml:4:"), std::string::npos);
    std::string e = test::load_error(R"(version: 1
camera: {position: [0, 0, 4], look_at: [0, 0, 0]}
render: {integrator: whitted, spectral: true}
objects: [{type: sphere}]
)");
    EXPECT_NE(e.find("test.yaml:3:"), std::string::npos) << e;
    EXPECT_NE(e.find("renders in RGB"), std::string::npos) << e;
    e = test::load_error(R"(version: 1
camera: {position: [0, 0, 4], look_at: [0, 0, 0]}
lights: [{type: point, position: [0, 2, 2], spectrum: blackbody -5}]
objects: [{type: sphere}]
)");
    EXPECT_NE(e.find("kelvin"), std::string::npos) << e;
    e = test::load_error(R"(version: 1
camera: {position: [0, 0, 4], look_at: [0, 0, 0]}
objects: [{type: sphere, material: {type: diffuse, emission: 1, emission_spectrum: D99}}]
)");
    EXPECT_NE(e.find("test.yaml:3:"), std::string::npos) << e;
    EXPECT_NE(e.find("unknown spectrum"), std::string::npos) << e;
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// render.white_balance: the daylight locus passes through D65 and D50 at their
// temperatures; a balance maps its illuminant's colour to neutral at the same
// luminance; and a white ball lit by illuminant A (or D50) renders orange (or warm)
// unbalanced and grey when balanced for its light, in spectral and in RGB mode.
TEST(WhiteBalance, MapsTheIlluminantsWhiteToGrey) {
    double x, y;
    daylight_xy(6504, &x, &y);
    EXPECT_NEAR(x, 0.3127, 3e-4);
    EXPECT_NEAR(y, 0.3290, 3e-4);
    daylight_xy(5003, &x, &y);
    EXPECT_NEAR(x, 0.3457, 3e-4);
    EXPECT_NEAR(y, 0.3585, 3e-4);
    daylight_xy(3000, &x, &y);
    EXPECT_EQ(x, 0);
    std::string error;
    EXPECT_TRUE(white_balance_matrix("", &error)->is_identity());
    Mat3 d65 = *white_balance_matrix("D65", &error);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(d65.m[i][j], i == j, 2e-3);
    for (const char* light : {"A", "F11", "blackbody 3200", "D50"}) {
        SpectrumPtr s = named_light_spectrum(light, &error);
        Color rgb = xyz_to_rgb(ColorSpace::kSrgb) * spectrum_to_xyz(*s);
        Color grey = *white_balance_matrix(light, &error) * rgb;
        EXPECT_NEAR(grey.r, 1, 1e-9) << light;
        EXPECT_NEAR(grey.g, 1, 1e-9) << light;
        EXPECT_NEAR(grey.b, 1, 1e-9) << light;
    }
    for (const char* mode : {"spectral: true", "spectral: false"}) {
        for (const char* light : {"A", "D50"}) {
            std::string lit = std::string("color: 1, spectrum: ") + light;
            std::string balance = std::string(light) == "D50" ? "5003" : light;
            Color plain = mean_of(test::render_text(
                furnace(std::string(mode) + ", samples: 64", "0.5", lit)));
            Color balanced = mean_of(test::render_text(
                furnace(std::string(mode) + ", samples: 64, white_balance: " + balance,
                        "0.5", lit)));
            SCOPED_TRACE(std::string(mode) + " " + light);
            EXPECT_GT(plain.r / plain.b, std::string(light) == "A" ? 2.5 : 1.2);
            EXPECT_NEAR(balanced.r / balanced.g, 1, 0.01);
            EXPECT_NEAR(balanced.b / balanced.g, 1, 0.01);
            EXPECT_NEAR(balanced.g, 0.5, 0.01);
        }
    }
    for (const auto& [value, message] :
         {std::pair{"3000", "a daylight temperature must be in [4000, 25000] kelvin"},
          std::pair{"Z9", "unknown spectrum 'Z9'"},
          std::pair{"[1, 2]",
                    "expected a temperature in kelvin or an illuminant's name"}}) {
        std::string e =
            test::load_error(furnace(std::string("white_balance: ") + value, "0.5"));
        EXPECT_NE(e.find("test.yaml:4:"), std::string::npos) << e;
        EXPECT_NE(e.find(message), std::string::npos) << e;
    }
}

}  // namespace
}  // namespace snell
