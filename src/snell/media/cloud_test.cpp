// pbrt-v4's cloud medium: the density's shape in height, its grid, and its loading from
// YAML (pbrt_test.cpp reads one from a pbrt-v4 file).
#include "snell/media/cloud.h"

#include <gtest/gtest.h>

#include "snell/io/scene_loader.h"
#include "snell/math/random.h"
#include "snell/scene/input_error.h"
#include "test_util.h"

namespace snell {
namespace {

TEST(Cloud, SolidBelowAndShapedByTheNoiseAbove) {
    CloudParams c;
    Rng rng(3);
    int partial = 0;
    for (int i = 0; i < 3000; ++i) {
        double x = 2 * rng.uniform() - 1, y = 2 * rng.uniform() - 0.5, z = rng.uniform();
        double d = cloud_density(Point3(x, y, z), c);
        ASSERT_GE(d, 0);
        ASSERT_LE(d, 1);
        if (y <= 0) {
            EXPECT_EQ(d, 1) << y;  // 2 (0.5 - y) >= 1 below y = 0
        }
        partial += d > 0 && d < 1;
    }
    EXPECT_GT(partial, 300);  // the noise shapes the middle
    // More density makes more cloud where the noise is positive, never less.
    CloudParams thick = c;
    thick.density = 3;
    for (int i = 0; i < 1000; ++i) {
        Point3 p(rng.uniform(), 0.5 + 0.5 * rng.uniform(), rng.uniform());
        if (cloud_density(p, c) > 0) {
            EXPECT_GE(cloud_density(p, thick), cloud_density(p, c));
        }
    }
}

TEST(Cloud, TheGridHoldsTheDensityAtItsPointsWhereverItIsPlaced) {
    CloudParams c;
    c.wispiness = 0.5;
    Bounds3 box(Point3(0, 0, 0));
    box.extend(Point3(1, 1, 1));
    // Scaled by 2 (mirrored in x), turned and moved: each world point holds the density
    // of the cloud point it covers.
    Transform xf = Transform::translate({3, -1, 0.5}) *
                   Transform::rotate(35, normalize(Vector3(1, 2, 3))) *
                   Transform::scale(-2, 2, 2);
    DensityGrid g = cloud_grid(c, box, xf, 5, 4, 3);
    EXPECT_EQ(g.box.lo, box.lo);
    EXPECT_EQ(g.box.hi, box.hi);
    for (int z = 0; z < 3; ++z)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 5; ++x) {
                Point3 q(x / 4.0, y / 3.0, z / 2.0);
                EXPECT_NEAR(g.values[(z * 4 + y) * 5 + x], cloud_density(q, c), 1e-6);
                EXPECT_NEAR(g.at_world(xf(q)), cloud_density(q, c), 1e-6);
            }
    // Outside the box, in the world, there is no cloud.
    EXPECT_EQ(g.at_world(xf(Point3(0.5, 0.5, 1.01))), 0);
    EXPECT_EQ(g.max_value, 1);  // its bottom is solid
}

TEST(Cloud, LoadsFromYaml) {
    auto scene = test::scene_from(
        "version: 1\ncamera: {position: [0.5, 0.5, 3], look_at: [0.5, 0.5, 0], medium: "
        "sky}\n"
        "media: {sky: {type: cloud, resolution: [8, 8, 8], sigma_s: 2, density: 1.5}}\n"
        "objects: [{type: sphere, radius: 0.1}]\n");
    ASSERT_EQ(scene->media.size(), 1u);
    const DensityGrid* g = scene->media[0]->grid();
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->nx, 8);
    CloudParams c;
    c.density = 1.5;
    EXPECT_NEAR(g->values[3 * 64 + 2 * 8 + 1],
                cloud_density(Point3(1 / 7.0, 2 / 7.0, 3 / 7.0), c), 1e-6);
    // A turned cloud: its grid keeps the cloud's box, placed by the transform.
    auto turned = test::scene_from(
        "version: 1\ncamera: {position: [0, 0, 3], look_at: [0, 0, 0]}\n"
        "media: {sky: {type: cloud, resolution: [8, 8, 8], transform: [{rotate_y: "
        "90}]}}\nobjects: [{type: sphere}]\n");
    const DensityGrid* t = turned->media[0]->grid();
    ASSERT_NE(t, nullptr);
    // rotate_y 90 takes the cloud's +x to the world's -z.
    Point3 q(1 / 7.0, 2 / 7.0, 3 / 7.0);
    EXPECT_NEAR(t->at_world(Point3(q.z, q.y, -q.x)), cloud_density(q, CloudParams{}),
                1e-6);
}

}  // namespace
}  // namespace snell
