#include "snell/shading/texture.h"

#include <gtest/gtest.h>

#include <cmath>

#include "snell/math/random.h"
#include "snell/sampling/warp.h"

namespace snell {
namespace {

IsectPoint at(double x, double y, double z) {
    IsectPoint i;
    i.object_point = {x, y, z};
    return i;
}

TEST(Texture, CheckerParityOfTheFloorSum) {
    auto a = std::make_shared<ConstantTexture>(Color(1)),
         b = std::make_shared<ConstantTexture>(Color(0));
    CheckerTexture c(a, b, 0.5);
    Rng rng(61);
    for (int i = 0; i < 1000; ++i) {
        double x = 10 * rng.uniform() - 5, y = 10 * rng.uniform() - 5,
               z = 10 * rng.uniform() - 5;
        long long s = (long long)std::floor(x / 0.5) + (long long)std::floor(y / 0.5) +
                      (long long)std::floor(z / 0.5);
        EXPECT_EQ(c.evaluate(at(x, y, z)).r, (s % 2 == 0) ? 1 : 0);
    }
    EXPECT_EQ(c.evaluate(at(0.1, 0.1, 0.1)).r, 1);   // cell (0,0,0): even
    EXPECT_EQ(c.evaluate(at(-0.1, 0.1, 0.1)).r, 0);  // floor(-0.2) = -1: odd
}

TEST(Texture, StripesFollowX) {
    auto a = std::make_shared<ConstantTexture>(Color(1)),
         b = std::make_shared<ConstantTexture>(Color(0));
    StripesTexture s(a, b, 2);
    EXPECT_EQ(s.evaluate(at(1.9, 7, 7)).r, 1);
    EXPECT_EQ(s.evaluate(at(2.1, 7, 7)).r, 0);
    EXPECT_EQ(s.evaluate(at(-0.1, 0, 0)).r, 0);
}

TEST(Texture, ImageIsBilinearRepeatingWithVUp) {
    auto im = std::make_shared<Image>();
    im->width = 2;
    im->height = 2;
    // Top row: 0, 1; bottom row: 2, 3.
    im->pixels = {Color(0), Color(1), Color(2), Color(3)};
    ImageTexture t(im);
    EXPECT_NEAR(t.lookup(0.25, 0.75).r, 0, 1e-12);   // texel centre, top-left
    EXPECT_NEAR(t.lookup(0.75, 0.25).r, 3, 1e-12);   // bottom-right
    EXPECT_NEAR(t.lookup(0.5, 0.75).r, 0.5, 1e-12);  // halfway between 0 and 1
    EXPECT_NEAR(t.lookup(1.25, 1.75).r, 0, 1e-12);   // repeats
    EXPECT_NEAR(t.lookup(0.5, 0.5).r, 1.5, 1e-12);   // centre: average of four
}

// pbrt-v4's texture mappings, at points whose coordinates are known: planar (the
// point's dot products with v1 and v2, plus the deltas), spherical (theta / pi,
// phi / 2 pi) and cylindrical ((pi + atan2(y, x)) / 2 pi, z), each in the frame the
// transform places; the inner texture is read at those coordinates.
TEST(Texture, ProjectionsGiveTheMappingsCoordinates) {
    auto uv = std::make_shared<ImageTexture>(std::make_shared<const Image>(1, 1));
    Transform shift = Transform::translate({1, 2, 3});  // texture from world
    ProjectedTexture planar(uv, Projection::kPlanar, shift, {1, 0, 0}, {0, 0, 2}, 0.25,
                            0.5);
    Point2 a = planar.project({1, 1, 1});  // (2, 3, 4) in the texture's frame
    EXPECT_NEAR(a.x, 0.25 + 2, 1e-12);
    EXPECT_NEAR(a.y, 0.5 + 8, 1e-12);
    ProjectedTexture sphere(uv, Projection::kSpherical, Transform());
    Point2 b = sphere.project({0, 1, 1});  // theta = 45 degrees, phi = 90
    EXPECT_NEAR(b.x, 0.25, 1e-12);
    EXPECT_NEAR(b.y, 0.25, 1e-12);
    Point2 c = sphere.project({0, -1, -1});  // theta = 135, phi = 270
    EXPECT_NEAR(c.x, 0.75, 1e-12);
    EXPECT_NEAR(c.y, 0.75, 1e-12);
    ProjectedTexture cylinder(uv, Projection::kCylindrical, Transform());
    Point2 d = cylinder.project({-1, 0, 0.3});  // atan2(0, -1) = pi
    EXPECT_NEAR(d.x, 1, 1e-12);
    EXPECT_NEAR(d.y, 0.3, 1e-12);
    // The inner texture sees the projected coordinates: a checker in uv.
    auto checks = std::make_shared<CheckerTexture>(
        constant_texture(Color(1)), constant_texture(Color(0)),
        std::array<double, 2>{1, 1}, std::array<double, 2>{0, 0});
    ProjectedTexture on(checks, Projection::kPlanar, Transform());
    IsectPoint i;
    i.point = {0.5, 0.5, 7};
    EXPECT_EQ(on.evaluate(i).r, 1);  // floor(0.5) + floor(0.5) even
    i.point = {1.5, 0.5, 7};
    EXPECT_EQ(on.evaluate(i).r, 0);
}

// pbrt-v4's "black" wrap: texels past the image's edge are black, so a lookup half a
// texel outside blends the edge texel with black; inside it is the image.
TEST(Texture, BlackWrapFadesToBlackPastTheEdge) {
    auto im = std::make_shared<Image>(2, 1);
    im->at(0, 0) = Color(1), im->at(1, 0) = Color(1);
    MappedImageTexture t(im, {1, 0, 0, 0, 1, 0}, TextureWrap::kBlack,
                         TextureWrap::kBlack);
    EXPECT_NEAR(t.lookup(0.5, 0.5).r, 1, 1e-12);
    EXPECT_NEAR(t.lookup(1.0, 0.5).r, 0.5, 1e-12);  // edge texel centre 0.75 and past
    EXPECT_NEAR(t.lookup(1.5, 0.5).r, 0, 1e-12);
    MappedImageTexture r(im, {1, 0, 0, 0, 1, 0}, TextureWrap::kRepeat,
                         TextureWrap::kRepeat);
    EXPECT_NEAR(r.lookup(1.5, 0.5).r, 1, 1e-12);
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// pbrt-v4's directionmix: a |n . d| + b (1 - |n . d|) with the geometric normal n, so
// both faces of a surface read alike; its mean over all normals is (a + b) / 2.
TEST(Texture, DirectionMixWeighsByTheNormalsCosineToTheDirection) {
    DirectionMixTexture t(constant_texture(Color(1, 0, 0)),
                          constant_texture(Color(0, 0, 1)), normalize(Vector3(0, 1, 1)));
    Rng rng(81);
    double sum = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        double z = 2 * rng.uniform() - 1, phi = 2 * kPi * rng.uniform();
        double s = std::sqrt(1 - z * z);
        IsectPoint at;
        at.geometric_normal = Normal3(s * std::cos(phi), s * std::sin(phi), z);
        at.normal = Normal3(0, 0, 1);  // the shading normal plays no part
        double c = std::abs(s * std::sin(phi) + z) / std::sqrt(2.0);
        Color v = t.evaluate(at);
        EXPECT_NEAR(v.r, c, 1e-12);
        EXPECT_NEAR(v.b, 1 - c, 1e-12);
        sum += v.r;
    }
    EXPECT_NEAR(sum / n, t.average().r, 0.01);
}

// The octahedral wrap continues an equal-area image across its edges as the sphere
// does: the square's edge points (0, t) and (0, 1 - t) are one point of the sphere (and
// likewise on the other edges), so lookups there agree.
TEST(Texture, OctahedralWrapIsContinuousAcrossTheSeams) {
    auto im = std::make_shared<Image>(8, 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            Vector3 d = equal_area_square_to_sphere({(x + 0.5) / 8, (y + 0.5) / 8});
            im->at(x, y) = Color(1 + d.x, 2 + d.y * d.z, 3 + d.z);
        }
    MappedImageTexture t(im, {1, 0, 0, 0, 1, 0}, TextureWrap::kOctahedral,
                         TextureWrap::kOctahedral);
    MappedImageTexture clamp(im, {1, 0, 0, 0, 1, 0}, TextureWrap::kClamp,
                             TextureWrap::kClamp);
    Rng rng(29);
    int differ = 0;
    for (int i = 0; i < 200; ++i) {
        double a = rng.uniform();
        for (auto [p, q] : {std::pair{Point2{0, a}, Point2{0, 1 - a}},
                            {Point2{1, a}, Point2{1, 1 - a}},
                            {Point2{a, 0}, Point2{1 - a, 0}},
                            {Point2{a, 1}, Point2{1 - a, 1}}}) {
            Color x = t.lookup(p.x, p.y), y = t.lookup(q.x, q.y);
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(x[c], y[c], 1e-12) << a;
            Color cx = clamp.lookup(p.x, p.y), cy = clamp.lookup(q.x, q.y);
            if (std::abs(cx.r - cy.r) > 1e-3) ++differ;
        }
    }
    EXPECT_GT(differ, 100);  // clamped, the seams do not meet
    // Inside, the wrap changes nothing.
    EXPECT_EQ(t.lookup(0.4, 0.7), clamp.lookup(0.4, 0.7));
}

}  // namespace
}  // namespace snell
