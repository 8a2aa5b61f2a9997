// Thin surfaces: leaves, fences, lampshades. Cut-outs (pbrt-v4's shape alpha, glTF's
// alphaMode, Mitsuba's mask): a mesh whose material has an `alpha` lets rays through
// where it is not there, the same way under every accelerator and for shadow rays as
// for camera rays; a fractional alpha keeps a hit with that probability, decided by a
// fixed hash of the ray. And sheets that transmit diffusely.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "snell/math/random.h"
#include "snell/scene/input_error.h"
#include "snell/scene/scene.h"
#include "test_util.h"

namespace snell {
namespace {

// A unit quad at z = 0 (uv = xy) with `material`, and a solid quad behind it at z = -1.
std::string quads(const std::string& material) {
    return "version: 1\n"
           "camera: {position: [0.5, 0.5, 3], look_at: [0.5, 0.5, 0]}\n"
           "objects:\n"
           "  - {type: mesh, positions: [[0,0,0], [1,0,0], [1,1,0], [0,1,0]],\n"
           "     uvs: [[0,0], [1,0], [1,1], [0,1]], indices: [[0,1,2,3]],\n"
           "     material: " +
           material +
           "}\n"
           "  - {type: mesh, positions: [[-1,-1,-1], [2,-1,-1], [2,2,-1], [-1,2,-1]],\n"
           "     indices: [[0,1,2,3]]}\n";
}

TEST(CutOut, RaysPassWhereAlphaIsBelowTheCutoffUnderEveryAccelerator) {
    const std::string text = quads(
        "{type: diffuse, alpha: {type: checker, space: uv, uv_scale: [4, 4]}, "
        "alpha_cutoff: 0.5}");
    for (const char* accel : {"none", "bvh", "grid", "octree"}) {
        SCOPED_TRACE(accel);
        auto scene = test::scene_from(text);
        scene->options.accelerator = accel;
        ASSERT_TRUE(scene->prepare());
        uint32_t front = scene->shapes().at(0)->id;
        Rng rng(5);
        int through = 0;
        for (int i = 0; i < 2000; ++i) {
            double x = rng.uniform(), y = rng.uniform();
            double fx = 4 * x - std::floor(4 * x), fy = 4 * y - std::floor(4 * y);
            if (std::min({fx, fy, 1 - fx, 1 - fy}) < 1e-3) continue;  // off the edges
            bool solid = (int(std::floor(4 * x)) + int(std::floor(4 * y))) % 2 == 0;
            Ray r(Point3(x, y, 1), Vector3(0, 0, -1));
            ShapeHit h;
            ASSERT_TRUE(scene->intersect(r, 0, kInfinity, &h));
            EXPECT_EQ(h.shape == front, solid) << x << " " << y;
            EXPECT_NEAR(h.t, solid ? 1 : 2, 1e-9);
            // A shadow ray that ends before the back quad: blocked where solid.
            EXPECT_EQ(scene->occluded(r, 0, 1.5), solid);
            through += !solid;
        }
        EXPECT_GT(through, 800);
    }
}

TEST(CutOut, AFractionalAlphaKeepsThatShareOfHitsAndTheSameRayDecidesTheSame) {
    auto bvh = test::scene_from(quads("{type: diffuse, alpha: 0.3}"));
    auto none = test::scene_from(quads("{type: diffuse, alpha: 0.3}"));
    none->options.accelerator = "none";
    ASSERT_TRUE(bvh->prepare());
    ASSERT_TRUE(none->prepare());
    uint32_t front = bvh->shapes().at(0)->id;
    Rng rng(9);
    const int n = 20000;
    int kept = 0;
    for (int i = 0; i < n; ++i) {
        Point3 o{rng.uniform(), rng.uniform(), 1 + rng.uniform()};
        Point3 to{0.25 + 0.5 * rng.uniform(), 0.25 + 0.5 * rng.uniform(), 0};
        Ray r(o, normalize(to - o));
        ShapeHit a, b, again;
        ASSERT_TRUE(bvh->intersect(r, 0, kInfinity, &a));
        ASSERT_TRUE(none->intersect(r, 0, kInfinity, &b));
        ASSERT_TRUE(bvh->intersect(r, 0, kInfinity, &again));
        EXPECT_EQ(a.shape, b.shape);
        EXPECT_EQ(a.shape, again.shape);
        kept += a.shape == front;
    }
    // Binomial: 0.3 +- 3.2e-3 (one standard deviation).
    EXPECT_NEAR(double(kept) / n, 0.3, 0.015);
}

TEST(CutOut, AlphaKeysAreChecked) {
    for (const char* bad : {"{type: diffuse, alpha_cutoff: 0.5}",
                            "{type: diffuse, alpha: 0.5, alpha_cutoff: 2}"}) {
        SCOPED_TRACE(bad);
        try {
            test::scene_from(quads(bad));
            ADD_FAILURE() << "accepted";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("alpha"), std::string::npos) << e.what();
        }
    }
}

// Lights sample their whole surface, so an emitting material is not cut out: a warning
// says so, and the surface stays solid.
TEST(CutOut, AnEmittingMaterialStaysSolidWithAWarning) {
    auto scene = test::scene_from(quads("{type: diffuse, emission: 1, alpha: 0}"));
    ASSERT_TRUE(scene->prepare());
    ShapeHit h;
    ASSERT_TRUE(
        scene->intersect(Ray(Point3(0.5, 0.5, 1), Vector3(0, 0, -1)), 0, kInfinity, &h));
    EXPECT_EQ(h.shape, scene->shapes().at(0)->id);
    ASSERT_EQ(scene->warnings.size(), 1u);
    EXPECT_NE(scene->warnings[0].find("test.yaml:6:"), std::string::npos)
        << scene->warnings[0];
    EXPECT_NE(scene->warnings[0].find("not cut out"), std::string::npos);
}

// A diffuse_transmission sheet (pbrt-v4's diffusetransmission) under a uniform sky of
// radiance 1 sends R from the sky in front and T from the sky behind: the camera sees
// R + T, per channel, exactly (a thin sheet has no inside to interreflect).
TEST(DiffuseTransmission, ASheetUnderASkySendsReflectanceAndTransmittance) {
    Image img = test::render_text(R"(version: 1
image: {width: 8, height: 8}
camera: {position: [0, 0, 4], look_at: [0, 0, 0], fov: 10}
render: {integrator: path, samples: 64, max_depth: 8}
lights: [{type: environment, color: 1}]
objects:
  - type: mesh
    positions: [[-2, -2, 0], [2, -2, 0], [2, 2, 0], [-2, 2, 0]]
    indices: [[0, 1, 2, 3]]
    material: {type: diffuse_transmission, reflectance: [0.4, 0.2, 0.1],
               transmittance: [0.3, 0.5, 0.2]}
)");
    Color m;
    for (const Color& c : img.pixels) m += c;
    m = m / double(img.pixels.size());
    EXPECT_NEAR(m.r, 0.7, 0.01);
    EXPECT_NEAR(m.g, 0.7, 0.01);
    EXPECT_NEAR(m.b, 0.3, 0.01);
}

}  // namespace
}  // namespace snell
