#include "snell/math/animated_transform.h"

#include <gtest/gtest.h>

#include "snell/math/random.h"
#include "test_util.h"

namespace snell {
namespace {

double max_entry_difference(const Matrix4& a, const Matrix4& b) {
    double d = 0;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) d = std::max(d, std::abs(a.m[i][j] - b.m[i][j]));
    return d;
}

TEST(AnimatedTransform, DecompositionRecomposesEveryAffineMap) {
    Rng rng(41);
    for (int i = 0; i < 200; ++i) {
        Transform t = test::random_affine(rng);
        if (i % 3 == 0) t = Transform::scale(-1, 1, 1) * t;  // mirroring maps too
        auto parts = AnimatedTransform::decompose(t.matrix());
        EXPECT_LT(max_entry_difference(AnimatedTransform::compose(parts), t.matrix()),
                  1e-9);
        // The stretch is symmetric.
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(parts.s[r][c], parts.s[c][r], 1e-9);
    }
}

TEST(AnimatedTransform, RotationsInterpolateAboutTheirAxis) {
    // Half-way between 0 and 120 degrees about an axis is 60 degrees about it (a chord
    // interpolation of the matrices would shrink the object instead).
    Vector3 axis = normalize(Vector3(1, 2, -0.5));
    AnimatedTransform a(
        {{0, Transform::translate({1, 0, 0})},
         {2, Transform::translate({3, 4, 0}) * Transform::rotate(120, axis)}});
    Transform mid = a.at(1);
    Transform expect = Transform::translate({2, 2, 0}) * Transform::rotate(60, axis);
    EXPECT_LT(max_entry_difference(mid.matrix(), expect.matrix()), 1e-12);
    // Outside the keyframes' span: the first and last.
    EXPECT_EQ(a.at(-1).matrix(), Transform::translate({1, 0, 0}).matrix());
    EXPECT_LT(max_entry_difference(a.at(5).matrix(), a.at(2).matrix()), 1e-15);
}

TEST(AnimatedTransform, MotionBoundsHoldTheBoxAtEveryInstant) {
    Rng rng(43);
    Bounds3 box({-1, -0.5, -0.2}, {1, 0.5, 0.7});
    for (int trial = 0; trial < 20; ++trial) {
        AnimatedTransform a({{0, test::random_affine(rng)},
                             {0.4, test::random_affine(rng)},
                             {1, test::random_affine(rng)}});
        Bounds3 mb = a.motion_bounds(box);
        for (int k = 0; k < 2000; ++k) {
            Transform t = a.at(rng.uniform());
            Point3 p{box.lo.x + rng.uniform() * 2, box.lo.y + rng.uniform(),
                     box.lo.z + rng.uniform() * 0.9};
            EXPECT_TRUE(mb.contains(t(p)));
        }
    }
}

}  // namespace
}  // namespace snell
