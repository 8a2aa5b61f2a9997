#include "snell/math/transform.h"

#include <gtest/gtest.h>

#include "snell/math/random.h"
#include "test_util.h"

namespace snell {
namespace {

using test::random_affine;

TEST(Transform, InverseUndoesEveryRandomAffineMap) {
    Rng rng(1);
    for (int i = 0; i < 200; ++i) {
        Transform t = random_affine(rng);
        Matrix4 p = t.matrix() * t.inverse_matrix();
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) EXPECT_NEAR(p.m[r][c], r == c ? 1 : 0, 1e-12);
        auto inv = t.matrix().inverse();
        ASSERT_TRUE(inv);
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                EXPECT_NEAR(inv->m[r][c], t.inverse_matrix().m[r][c], 1e-10);
    }
}

TEST(Transform, RotationFollowsTheRightHandRule) {
    Vector3 v = Transform::rotate(90, {0, 1, 0})(Vector3(1, 0, 0));
    EXPECT_NEAR(v.x, 0, 1e-15);
    EXPECT_NEAR(v.z, -1, 1e-15);
    Vector3 w = Transform::rotate(90, {0, 0, 1})(Vector3(1, 0, 0));
    EXPECT_NEAR(w.y, 1, 1e-15);
    Vector3 x = Transform::rotate(90, {1, 0, 0})(Vector3(0, 1, 0));
    EXPECT_NEAR(x.z, 1, 1e-15);
}

TEST(Transform, NormalsStayPerpendicularToTransformedTangents) {
    Rng rng(2);
    for (int i = 0; i < 200; ++i) {
        Transform t = random_affine(rng);
        Vector3 n{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
        Vector3 a, b;
        coordinate_system(normalize(n), &a, &b);
        Normal3 tn = t(Normal3(normalize(n)));
        EXPECT_NEAR(dot(tn, t(a)), 0, 1e-12);
        EXPECT_NEAR(dot(tn, t(b)), 0, 1e-12);
    }
}

TEST(Transform, BoundsContainEveryTransformedPoint) {
    Rng rng(3);
    Bounds3 box({-1, -2, -3}, {1, 2, 3});
    for (int i = 0; i < 50; ++i) {
        Transform t = random_affine(rng);
        Bounds3 tb = t(box);
        for (int k = 0; k < 50; ++k) {
            Point3 p{-1 + 2 * rng.uniform(), -2 + 4 * rng.uniform(),
                     -3 + 6 * rng.uniform()};
            Point3 q = t(p);
            EXPECT_TRUE(tb.contains(q));
        }
    }
}

TEST(Transform, SingularMatricesHaveNoInverse) {
    Matrix4 m = Matrix4::identity();
    m.m[1][1] = 0;
    EXPECT_FALSE(m.inverse());
    EXPECT_FALSE(Transform::from_matrix(m));
}

TEST(Bounds, SlabTestAgreesWithPointSampling) {
    Rng rng(4);
    Bounds3 box({-1, -1, -1}, {1, 2, 0.5});
    for (int i = 0; i < 2000; ++i) {
        Point3 o{6 * rng.uniform() - 3, 6 * rng.uniform() - 3, 6 * rng.uniform() - 3};
        Vector3 d = normalize(
            Vector3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5});
        Vector3 inv(1 / d.x, 1 / d.y, 1 / d.z);
        int neg[3] = {inv.x < 0, inv.y < 0, inv.z < 0};
        Real te;
        bool hit = intersect_bounds(box, o, inv, neg, 0, kInfinity, &te);
        bool sampled = false;
        for (int s = 0; s <= 4000 && !sampled; ++s)
            sampled = box.contains(o + d * (s * 0.002));
        if (sampled) {
            EXPECT_TRUE(hit);
        }
    }
}

TEST(Bounds, AxisParallelRayOnASlabPlaneStillHits) {
    Bounds3 box({0, 0, 0}, {1, 1, 1});
    Point3 o(0, 0.5, -1);  // on the x = 0 slab plane
    Vector3 d(0, 0, 1), inv(1 / d.x, 1 / d.y, 1 / d.z);
    int neg[3] = {0, 0, 0};
    Real te;
    EXPECT_TRUE(intersect_bounds(box, o, inv, neg, 0, kInfinity, &te));
    EXPECT_DOUBLE_EQ(te, 1);
}

}  // namespace
}  // namespace snell
