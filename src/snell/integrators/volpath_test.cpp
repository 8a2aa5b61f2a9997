// The volumetric path tracer against closed forms: Beer-Lambert transmittance through an
// absorbing slab, a white furnace of a conservatively scattering sphere, single
// scattering in a homogeneous sphere (and in a constant density grid) against a
// numerical integration along the ray, and the same mean as `path` on a scene without
// media.
#include <gtest/gtest.h>

#include <cmath>

#include "snell/render/renderer.h"
#include "snell/scene/input_error.h"
#include "test_util.h"

namespace snell {
namespace {

Color mean_of(const Image& img) {
    Color m;
    for (const Color& c : img.pixels) m += c;
    return m / double(img.pixels.size());
}

TEST(VolPath, AbsorbingSlabFollowsBeerLambert) {
    // A 0.7-thick slab of sigma_a = (0.5, 1, 2) between the camera and a uniform sky of
    // radiance 1, seen through a 0.2-degree view: every path crosses it nearly straight.
    Image img = test::render_text(R"(version: 1
image: {width: 4, height: 4}
camera: {position: [0, 0, 5], look_at: [0, 0, 0], fov: 0.2}
render: {integrator: volpath, samples: 4}
media:
  ink: {sigma_a: [0.5, 1, 2]}
lights: [{type: environment, color: 1}]
objects:
  - {type: box, min: [-1, -1, -0.35], max: [1, 1, 0.35], interior: ink}
)");
    for (const Color& c : img.pixels)
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(c[k], std::exp(-std::array{0.5, 1.0, 2.0}[k] * 0.7), 1e-5);
}

TEST(VolPath, AWhiteFurnaceStaysWhite) {
    // A ball of medium that scatters without absorbing (g = 0.6), under a uniform sky of
    // radiance 1: every path leaves it again, so every pixel is 1 (energy conservation).
    Image img = test::render_text(R"(version: 1
image: {width: 16, height: 16}
camera: {position: [0, 0, 4], look_at: [0, 0, 0], fov: 40}
render: {integrator: volpath, samples: 64, max_depth: 1000}
media:
  cloud: {sigma_s: 3, g: 0.6}
lights: [{type: environment, color: 1}]
objects:
  - {type: sphere, radius: 1, interior: cloud}
)");
    Color m = mean_of(img);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(m[k], 1.0, 0.01);
}

TEST(VolPath, SingleScatteringMatchesTheIntegralAlongTheRay) {
    // The camera ray runs down the z axis through a unit ball of medium (sigma_s 0.8,
    // sigma_a 0.4, g 0.3); a point light of intensity 10 stands at (0, 2, 0). With
    // max_depth 0 only light scattered once reaches the camera:
    //   L = integral over the chord of Tr(camera, x) sigma_s p(wo, wi) I / r^2
    //       Tr(x, light) dt.
    const double ss = 0.8, st = 1.2, g = 0.3, I = 10;
    const Point3 light(0, 2, 0);
    auto hg = [&](double cos) {
        double d = 1 + g * g + 2 * g * cos;
        return (1 - g * g) / (4 * kPi * d * std::sqrt(d));
    };
    const int n = 200000;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        double z = 1 - 2 * (i + 0.5) / n;  // from the ball's near side (z = 1) inward
        Point3 x(0, 0, z);
        Vector3 to = light - x;
        double r = length(to);
        Vector3 wi = to / r, wo(0, 0, 1);
        // Where the segment toward the light leaves the ball: |x + s wi| = 1.
        Vector3 xv(0, 0, z);
        double b = dot(xv, wi), c = dot(xv, xv) - 1;
        double s_exit = -b + std::sqrt(b * b - c);
        sum += std::exp(-st * (1 - z)) * ss * hg(dot(wo, wi)) * I / (r * r) *
               std::exp(-st * s_exit) * (2.0 / n);
    }
    // The homogeneous medium, and the same as a grid of constant density 1 (its box
    // holds the ball), tracked by delta and ratio tracking.
    for (const char* medium :
         {"{sigma_s: 0.8, sigma_a: 0.4, g: 0.3}",
          "{type: grid, sigma_s: 0.8, sigma_a: 0.4, g: 0.3, min: [-1, -1, -1], max: [1, "
          "1, "
          "1], resolution: [2, 2, 2], density: [1, 1, 1, 1, 1, 1, 1, 1]}"}) {
        SCOPED_TRACE(medium);
        Image img = test::render_text(std::string(R"(version: 1
image: {width: 1, height: 1}
camera: {position: [0, 0, 5], look_at: [0, 0, 0], fov: 0.01}
render: {integrator: volpath, samples: 20000, max_depth: 0}
media:
  fog: )") + medium + R"(
lights: [{type: point, position: [0, 2, 0], intensity: 10}]
objects:
  - {type: sphere, radius: 1, interior: fog}
)");
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(img.pixels[0][k], sum, 0.02 * sum);
    }
}

TEST(VolPath, ADielectricsAbsorptionStopsWhereItsMediumScatters) {
    // An index-matched dielectric (ior 1: no refraction, no reflection) absorbing 0.6
    // per unit around a scattering medium is the same as an interface around a medium
    // with sigma_a 0.6 added: the absorption counts to each scattering event, not to the
    // surface beyond it.
    auto mean_with = [&](const std::string& object, const std::string& medium) {
        return mean_of(test::render_text(R"(version: 1
image: {width: 12, height: 12}
camera: {position: [0, 0, 4], look_at: [0, 0, 0], fov: 30}
render: {integrator: volpath, samples: 256, max_depth: 100}
media:
  m: )" + medium + R"(
lights: [{type: environment, color: 1}]
objects:
  - {type: sphere, radius: 1, interior: m)" +
                                         object + R"(}
)"));
    };
    Color a = mean_with(", material: {type: dielectric, ior: 1, absorption: 0.6}",
                        "{sigma_s: 2, g: 0.3}");
    Color b = mean_with("", "{sigma_s: 2, sigma_a: 0.6, g: 0.3}");
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 0.03 * b[k]);
}

TEST(VolPath, WithoutMediaItConvergesToThePathTracersMean) {
    const char* scene = R"(version: 1
image: {width: 24, height: 24}
camera: {position: [0, 1, 4], look_at: [0, 0.5, 0], fov: 45}
render: {integrator: INTEGRATOR, samples: 64}
lights:
  - {type: area, corner: [-0.5, 3, -0.5], u: [1, 0, 0], v: [0, 0, 1], intensity: 8}
objects:
  - {type: plane, material: {type: diffuse, reflectance: 0.7}}
  - {type: sphere, center: [0, 0.5, 0], radius: 0.5, material: {type: plastic, reflectance: [0.8, 0.3, 0.2], roughness: 0.2}}
  - {type: sphere, center: [1, 0.4, 0.5], radius: 0.4, material: {type: dielectric, ior: 1.5}}
)";
    auto with = [&](const char* name) {
        std::string s = scene;
        s.replace(s.find("INTEGRATOR"), 10, name);
        return mean_of(test::render_text(s));
    };
    Color a = with("path"), b = with("volpath");
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 0.02 * a[k]);
}

TEST(VolPath, MediaNeedClosedObjectsAndTheVolpathIntegrator) {
    EXPECT_NE(
        test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {fog: {sigma_s: -1}}
)")
            .find("test.yaml:3:24: error: medium 'fog'.sigma_s: expected a colour >= 0"),
        std::string::npos);
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {fog: {sigma_s: 1}}
objects: [{type: disk, interior: fog}]
)")
                  .find("test.yaml:4:34: error: interior: a disk is not a closed solid"),
              std::string::npos);
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {fog: {sigma_s: 1}}
objects: [{type: julia, interior: fog}]
)")
                  .find("interior: a julia cannot hold a medium yet"),
              std::string::npos);
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {fog: {sigma_s: 1}}
objects: [{type: sphere, interior: smoke}]
)")
                  .find("interior: no medium named 'smoke'"),
              std::string::npos);
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {s: {type: grid, min: [0, 0, 0], max: [1, 1, 1], resolution: [2, 2, 2], density: [1, 2]}}
)")
                  .find("density: expected 8 numbers (nx * ny * nz)"),
              std::string::npos);
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {s: {type: grid, min: [0, 0, 0], max: [1, 1, 1], resolution: [1, 1, 1], file: nope.raw}}
)")
                  .find("cannot read density file"),
              std::string::npos);
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {s: {type: grid, min: [0, 0, 0], max: [1, 1, 1], resolution: [1, 1, 1], density: [-1]}}
)")
                  .find("expected densities >= 0"),
              std::string::npos);
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {s: {type: grid, min: [0, 0, 0], max: [1, 1, 1], resolution: [1, 1, 1], density: [1], majorant_cells: 0}}
)")
                  .find("majorant_cells"),
              std::string::npos);
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {s: {sigma_s: 1, majorant_cells: 4}}
)")
                  .find("majorant_cells"),
              std::string::npos);
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0], medium: smoke}
)")
                  .find("camera.medium: no medium named 'smoke'"),
              std::string::npos);
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {[a]: {sigma_s: 1}}
)")
                  .find("test.yaml:3:9: error: media: expected a medium's name"),
              std::string::npos);
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {fog: {sigma_s: 1}}
objects: [{type: mesh, positions: [[0, 0, 0], [1, 0, 0], [0, 1, 0]], indices: [[0, 1, 2]], interior: fog}]
)")
                  .find("interior: this mesh is not closed"),
              std::string::npos);
    EXPECT_NE(test::load_error(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
media: {fog: {sigma_s: 1}}
objects: [{type: sphere, material: {type: diffuse}, interior: fog}]
)")
                  .find("interior: the object's material has no inside"),
              std::string::npos);
    // A closed mesh takes the medium; so does an explicit interface count as media.
    for (const char* objects :
         {"[{type: mesh, positions: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], "
          "indices: "
          "[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], interior: fog}]",
          "[{type: sphere, material: {type: interface}}]"}) {
        SCOPED_TRACE(objects);
        auto s = test::scene_from(std::string(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
render: {integrator: path}
media: {fog: {sigma_s: 1}}
objects: )") + objects + "\n");
        EXPECT_TRUE(s->has_media());
        EXPECT_THROW(s->prepare(), InputError);
    }
    auto scene = test::scene_from(R"(version: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
render: {integrator: path}
media: {fog: {sigma_s: 1}}
objects: [{type: sphere, interior: fog}]
)");
    try {
        scene->prepare();
        ADD_FAILURE() << "a scene with media rendered under path";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("need the volpath integrator"),
                  std::string::npos);
    }
}

}  // namespace
}  // namespace snell
