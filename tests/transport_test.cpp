// Light transport checked against what can be known without another renderer: white
// furnaces, closed-form irradiance, the three estimators of Veach's thesis converging
// to one answer, and images that do not depend on threads or on how the samples were
// split.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "snell/integrators/integrator.h"
#include "snell/io/scene_loader.h"
#include "snell/render/renderer.h"
#include "snell/shading/fresnel.h"
#include "snell/shading/metals.h"
#include "test_util.h"

namespace snell {
namespace {

// Mean of a channel-average over the pixels of [x0, x1) x [y0, y1).
double region_mean(const Image& im, int x0, int y0, int x1, int y1) {
    double s = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) s += im.at(x, y).average();
    return s / ((x1 - x0) * (y1 - y0));
}

Image render_yaml(const std::string& yaml, int threads = 0) {
    auto scene = test::scene_from(yaml);
    return test::render_scene(*scene, "", threads);
}

// A sphere of radius 1 filling the middle of a 32x32 image, in a uniform environment.
std::string furnace(const std::string& material, const std::string& extra = "") {
    return "version: 1\nimage: {width: 32, height: 32}\n"
           "camera: {position: [0, 0, 3.2], look_at: [0, 0, 0], fov: 40}\n"
           "render: {integrator: path, samples: 96, max_depth: 200" +
           extra +
           "}\n"
           "lights: [{type: environment, color: [0.5, 0.5, 0.5], intensity: 2}]\n"
           "objects: [{type: sphere, radius: 1, material: " +
           material + "}]\n";
}

TEST(Transport, WhiteFurnace) {
    // An object that absorbs nothing, in a uniform environment of radiance 1, looks
    // exactly like the environment: every path that starts at the camera ends there.
    const char* materials[] = {
        "{type: diffuse, reflectance: 1}",
        "{type: dielectric, ior: 1.5}",
        "{type: dielectric, ior: 1.5, thin: true}",
        "{type: plastic, reflectance: 1, ior: 1.6}",
        "{color: 1, diffuse: 1, ambient: 0}",  // the chapter's Lambertian
        "{color: 0, diffuse: 0, reflect: 1}",  // the chapter's mirror
        "{color: 1, diffuse: 0, reflect: 1, transmit: 1, ior: 1.5}",  // its glass
        "{type: principled, base_color: 1, roughness: 0, transmission: 1}",
    };
    for (const char* m : materials) {
        SCOPED_TRACE(m);
        Image im = render_yaml(furnace(m));
        double mean = region_mean(im, 10, 10, 22, 22);  // inside the sphere's disc
        EXPECT_NEAR(mean, 1, 0.005);
    }
    // A mix of lossless materials is lossless.
    std::string yaml = furnace(
        "{type: mix, materials: [{type: diffuse, reflectance: 1}, {type: dielectric}], "
        "amount: 0.3}");
    EXPECT_NEAR(region_mean(render_yaml(yaml), 10, 10, 22, 22), 1, 0.005);
    // The other samplers and the other light sampling strategies agree.
    for (const char* extra :
         {", sampler: independent", ", sampler: stratified", ", strategy: light",
          ", strategy: bsdf", ", light_sampler: power"}) {
        SCOPED_TRACE(extra);
        Image im = render_yaml(furnace("{type: diffuse, reflectance: 1}", extra));
        EXPECT_NEAR(region_mean(im, 10, 10, 22, 22), 1, 0.006);
    }
}

TEST(Transport, AbsorbingObjectsAreDarkerInTheFurnace) {
    // The furnace is not a tautology: an albedo of 0.5 shows.
    Image im = render_yaml(furnace("{type: diffuse, reflectance: 0.5}"));
    double m = region_mean(im, 12, 12, 20, 20);
    EXPECT_LT(m, 0.75);
    EXPECT_GT(m, 0.3);
}

TEST(Transport, IrradianceUnderASphericalLight) {
    // A sphere of radius r and radiance L at height h over a diffuse plane of albedo
    // rho: E = pi L (r / h)^2 at the point below it, radiance rho E / pi.
    const double r = 0.5, h = 3, L = 10, rho = 0.5;
    std::ostringstream y;
    y << "version: 1\nimage: {width: 9, height: 9}\n"
      << "camera: {position: [0, 1, 0], look_at: [0, 0, 0], up: [0, 0, -1], fov: 0.5}\n"
      << "render: {integrator: path, samples: 1024, max_depth: 0}\n"
      << "objects:\n"
      << "  - {type: plane, material: {type: diffuse, reflectance: " << rho << "}}\n"
      << "  - {type: sphere, center: [0, " << h << ", 0], radius: " << r
      << ", material: {type: diffuse, reflectance: 0, emission: " << L << "}}\n";
    Image im = render_yaml(y.str());
    double expect = rho * L * r * r / (h * h);
    EXPECT_NEAR(region_mean(im, 0, 0, 9, 9), expect, 0.005 * expect);
    // Light samples alone (the sphere's cone) and BSDF samples alone agree.
    for (const char* s : {"light", "bsdf"}) {
        std::string t = y.str();
        t.replace(t.find("max_depth: 0"), 12,
                  std::string("max_depth: 0, strategy: ") + s);
        if (std::string(s) == "bsdf") t.replace(t.find("1024"), 4, "8192");
        EXPECT_NEAR(region_mean(render_yaml(t), 0, 0, 9, 9), expect, 0.01 * expect) << s;
    }
}

TEST(Transport, LightSamplesOfGrazingLightsAreNotShadowedByTheLightItself) {
    // A large mesh floor (its offsets scale with its extent) lit by a rectangle that it
    // sees at a grazing angle: a shadow ray aimed along the sampled direction from the
    // offset origin meets the light's plane just before the sampled point, so light
    // samples were blocked by the light itself. The radiance at the point below the
    // camera is rho / pi times the irradiance, integrated here over the rectangle.
    const double rho = 0.5, Le = 50, h = 20;
    std::string yaml = R"(
version: 1
image: {width: 5, height: 5}
camera: {position: [0, 50, 0], look_at: [0, 0, 0], up: [0, 0, -1], fov: 0.2}
render: {integrator: path, samples: 4096, max_depth: 0, strategy: STRATEGY}
objects:
  - {type: mesh, positions: [[-1000, 0, -1000], [1000, 0, -1000], [1000, 0, 1000], [-1000, 0, 1000]],
     indices: [[0, 3, 2, 1]], material: {type: diffuse, reflectance: 0.5}}
  - {type: rectangle, corner: [150, 20, -50], u: [100, 0, 0], v: [0, 0, 100],
     material: {type: diffuse, reflectance: 0, emission: 50}}
)";
    double E = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            double x = 150 + 100 * (i + 0.5) / n, z = -50 + 100 * (j + 0.5) / n;
            double d2 = x * x + h * h + z * z;
            E += Le * (h / std::sqrt(d2)) * (h / std::sqrt(d2)) / d2 * (100.0 / n) *
                 (100.0 / n);
        }
    double expect = rho / kPi * E;
    for (const char* strategy : {"light", "mis"}) {
        std::string y = yaml;
        y.replace(y.find("STRATEGY"), 8, strategy);
        EXPECT_NEAR(region_mean(render_yaml(y), 0, 0, 5, 5), expect, 0.01 * expect)
            << strategy;
    }
}

TEST(Transport, PointSpotAndDirectionalLightsInPhysicalUnits) {
    // Radiance of a Lambertian plane of albedo rho: rho / pi times the irradiance,
    // I / h^2 below a point light of intensity I at height h, I cos(phi)^falloff / h^2
    // on a spot's axis (phi = 0), E for a directional light of irradiance E.
    std::string head = R"(
version: 1
image: {width: 3, height: 3}
camera: {position: [0, 1, 0.001], look_at: [0, 0, 0], fov: 0.5}
render: {integrator: path, samples: 1024, max_depth: 0}
objects: [{type: plane, material: {type: diffuse, reflectance: 0.6}}]
)";
    double rho = 0.6;
    Image point = render_yaml(
        head +
        "lights: [{type: point, position: [0, 2, 0], color: [1, 2, 3], intensity: 5}]\n");
    EXPECT_NEAR(point.at(1, 1).g, rho / kPi * 10 / 4, 1e-3);
    Image spot =
        render_yaml(head +
                    "lights: [{type: spot, position: [0, 2, 0], direction: [0, -1, 0], "
                    "angle: 20, intensity: 8}]\n");
    EXPECT_NEAR(spot.at(1, 1).r, rho / kPi * 8 / 4, 1e-3);
    Image sun =
        render_yaml(head +
                    "lights: [{type: directional, direction: [0, -1, 0], intensity: "
                    "2}]\n");
    EXPECT_NEAR(sun.at(1, 1).b, rho / kPi * 2, 1e-6);
    // The chapter's area light is a surface of radiance L under light transport: seen
    // from below it is L, and only from the side u x v points to.
    Image area = render_yaml(head +
                             "lights: [{type: area, corner: [-1, 2, -1], u: [2, 0, 0], "
                             "v: [0, 0, 2], intensity: 3}]\n");
    double E = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            double x = -1 + 2 * (i + 0.5) / n, z = -1 + 2 * (j + 0.5) / n,
                   d2 = x * x + 4 + z * z;
            E += 3 * 4 / (d2 * d2) * (2.0 / n) *
                 (2.0 / n);  // L cos cos / d^2, cos = 2 / d
        }
    EXPECT_NEAR(area.at(1, 1).r, rho / kPi * E, 0.01 * rho / kPi * E);
    Image up = render_yaml(head +
                           "lights: [{type: area, corner: [-1, 2, -1], u: [0, 0, 2], "
                           "v: [2, 0, 0], intensity: 3}]\n");
    EXPECT_EQ(up.at(1, 1).r, 0);
}

TEST(Transport, DiffusePlaneUnderAUniformSky) {
    // Radiance rho * L from the upper hemisphere alone (the plane hides the lower).
    std::string yaml = R"(
version: 1
image: {width: 8, height: 8}
camera: {position: [0, 1, 0.2], look_at: [0, 0, 0], fov: 30}
render: {integrator: path, samples: 256, max_depth: 0}
lights: [{type: environment, color: 2}]
objects: [{type: plane, material: {type: diffuse, reflectance: 0.3}}]
)";
    EXPECT_NEAR(region_mean(render_yaml(yaml), 0, 0, 8, 8), 0.6, 0.003);
}

TEST(Transport, MirrorAndMetalSpheresUnderASky) {
    // A perfect mirror returns the sky; gold returns it times its Fresnel reflectance,
    // which at the sphere's centre is the normal-incidence value.
    std::string head = R"(
version: 1
image: {width: 33, height: 33}
camera: {position: [0, 0, 5], look_at: [0, 0, 0], fov: 30}
render: {integrator: path, samples: 4, max_depth: 4}
lights: [{type: environment, color: 0.7}]
)";
    Image mirror = render_yaml(
        head + "objects: [{type: sphere, material: {reflect: 1, diffuse: 0}}]\n");
    EXPECT_NEAR(mirror.at(16, 16).r, 0.7, 1e-9);
    EXPECT_NEAR(mirror.at(10, 14).g, 0.7, 1e-9);
    Image gold = render_yaml(
        head + "objects: [{type: sphere, material: {type: conductor, metal: Au}}]\n");
    auto au = metal_rgb("Au");
    Color f = fresnel_complex(1.0, au->eta, au->k);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(gold.at(16, 16)[c], 0.7 * f[c], 2e-3);
}

// Veach's four plates (his thesis, fig. 9.2): glossy plates of four roughnesses, each
// turned to reflect the middle of a row of four spherical lights of four sizes and equal
// power toward the camera.
std::string veach_plates(const std::string& strategy, int spp, uint64_t seed) {
    std::ostringstream y;
    y << "version: 1\nimage: {width: 48, height: 32}\n"
      << "camera: {position: [0, 2, 15], look_at: [0, -2, 2.5], fov: 38}\n"
      << "render: {integrator: path, max_depth: 0, samples: " << spp << ", seed: " << seed
      << ", strategy: " << strategy << "}\n"
      << "objects:\n";
    const double rough[4] = {0.005, 0.02, 0.05, 0.1};
    const double py[4] = {-3.4, -2.7, -2.1, -1.6}, pz[4] = {4.0, 2.8, 1.6, 0.4};
    for (int i = 0; i < 4; ++i) {
        Point3 p(0, py[i], pz[i]);
        Vector3 n =
            normalize(normalize(Point3(0, 2, 15) - p) + normalize(Point3(0, 0, 0) - p));
        Vector3 v = normalize(cross(Vector3(n), Vector3(1, 0, 0)));
        if (dot(cross(Vector3(8, 0, 0), v), n) < 0) v = -v;
        Point3 c = p - Vector3(4, 0, 0) - v * 0.5;
        y << "  - {type: rectangle, corner: [" << c.x << ", " << c.y << ", " << c.z
          << "], u: [8, 0, 0], v: [" << v.x << ", " << v.y << ", " << v.z
          << "], material: {type: conductor, eta: 0.2, k: 3.5, roughness: " << rough[i]
          << "}}\n";
    }
    const double radius[4] = {0.03, 0.1, 0.3, 0.9}, x[4] = {-3.75, -1.25, 1.25, 3.75};
    for (int i = 0; i < 4; ++i)
        y << "  - {type: sphere, center: [" << x[i] << ", 0, 0], radius: " << radius[i]
          << ", material: {type: diffuse, reflectance: 0, emission: "
          << 0.5 / (radius[i] * radius[i]) << "}}\n";
    return y.str();
}

TEST(Transport, MisConvergesWithTheLowestError) {
    // All three estimators are unbiased: over independent seeds their means agree
    // within their standard errors. Multiple importance sampling combines the good cases
    // of both, so its error against a converged image is the lowest.
    Image ref = render_yaml(veach_plates("mis", 512, 99));
    const char* names[3] = {"mis", "light", "bsdf"};
    const int seeds = 6;
    double mean[3], se[3], err[3];
    for (int k = 0; k < 3; ++k) {
        double s = 0, s2 = 0, e = 0;
        for (int seed = 0; seed < seeds; ++seed) {
            Image im = render_yaml(veach_plates(names[k], 16, 10 + seed));
            double m = region_mean(im, 0, 0, im.width, im.height);
            s += m;
            s2 += m * m;
            for (size_t i = 0; i < im.pixels.size(); ++i)
                e += sqr(im.pixels[i].average() - ref.pixels[i].average());
        }
        mean[k] = s / seeds;
        se[k] = std::sqrt(std::max(0.0, s2 / seeds - mean[k] * mean[k]) / (seeds - 1));
        err[k] = std::sqrt(e / (seeds * ref.pixels.size()));
    }
    for (int k = 1; k < 3; ++k)
        EXPECT_NEAR(mean[k], mean[0], 4 * std::sqrt(se[k] * se[k] + se[0] * se[0]))
            << names[k];
    EXPECT_LT(err[0], err[1]);
    EXPECT_LT(err[0], err[2]);
}

TEST(Transport, MotionBlurAveragesOverTheShutter) {
    // A bright bar 0.2 wide crossing 2 units of a black view during the shutter: a
    // point on its path sees it for a tenth of the time.
    std::string yaml = R"(
version: 1
image: {width: 41, height: 11}
camera: {position: [0, 0, 10], look_at: [0, 0, 0], fov: 20, shutter: [0, 1]}
render: {integrator: path, samples: 400, max_depth: 0}
objects:
  - {type: rectangle, corner: [-0.1, -1, 0], u: [0.2, 0, 0], v: [0, 2, 0],
     material: {type: diffuse, reflectance: 0, emission: 5},
     transform: [{translate: [-1, 0, 0]}], transform_end: [{translate: [1, 0, 0]}]}
)";
    Image im = render_yaml(yaml);
    // The middle columns lie on the path; their mean is 5 * 0.2 / 2.
    EXPECT_NEAR(region_mean(im, 16, 2, 25, 9), 0.5, 0.01);
    // Without a shutter the bar stands at its start and the middle is dark.
    std::string still = yaml;
    still.replace(still.find(", shutter: [0, 1]"), 17, "");
    EXPECT_EQ(region_mean(render_yaml(still), 16, 2, 25, 9), 0);
}

TEST(Transport, IdenticalOnEveryThreadCountAndEverySplit) {
    std::string yaml = R"(
version: 1
image: {width: 40, height: 30}
camera: {position: [0, 1.6, 6], look_at: [0, 1, 0], fov: 50, aperture: 0.1}
render: {integrator: path, samples: 8, seed: 3, filter: gaussian}
lights: [{type: area, corner: [-1, 4, -1], u: [2, 0, 0], v: [0, 0, 2]}]
objects:
  - {type: plane, material: {type: diffuse, reflectance: 0.5}}
  - {type: sphere, center: [0, 1, 0], material: {type: dielectric, ior: 1.5, roughness: 0.1}}
  - {type: sphere, center: [1.5, 0.5, 0], radius: 0.5, material: {type: plastic, roughness: 0.2}}
)";
    for (const char* sampler : {"sobol", "stratified", "independent"}) {
        SCOPED_TRACE(sampler);
        std::string y = yaml;
        y.replace(y.find("seed: 3"), 7, std::string("seed: 3, sampler: ") + sampler);
        auto scene = test::scene_from(y);
        Image one = test::render_scene(*scene, "", 1);
        for (int threads : {2, 3}) {
            Image im = test::render_scene(*scene, "", threads);
            EXPECT_EQ(test::max_difference(one, im), 0) << threads << " threads";
        }
        // Samples [0, 3) and [3, 8) rendered apart and merged: the same film.
        RenderRequest all, a, b;
        a.end_sample = 3;
        b.first_sample = 3;
        b.end_sample = 8;
        Film whole = render_film(*scene, all);
        Film part = render_film(*scene, a);
        part.merge(render_film(*scene, b));
        EXPECT_TRUE(part == whole);
        EXPECT_EQ(test::max_difference(part.image(), one), 0);
    }
}

}  // namespace
}  // namespace snell
