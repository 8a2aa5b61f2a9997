// The torus against a dense mesh of itself, its implicit equation, rays from far away and
// grazing rays, and as a CSG child.
#include "snell/geometry/torus.h"

#include <gtest/gtest.h>

#include "snell/accel/aggregate.h"
#include "snell/geometry/box.h"
#include "snell/geometry/csg.h"
#include "snell/geometry/triangle_mesh.h"
#include "snell/math/polynomial.h"
#include "snell/math/random.h"
#include "snell/scene/scene.h"
#include "test_util.h"

namespace snell {
namespace {

constexpr double kR = 1.0, kr = 0.3;

MeshData torus_mesh(int nu, int nv) {
    MeshData m;
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            double phi = 2 * kPi * i / nu, theta = 2 * kPi * j / nv;
            double rho = kR + kr * std::cos(theta);
            m.positions.emplace_back(rho * std::cos(phi), kr * std::sin(theta),
                                     -rho * std::sin(phi));
        }
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            uint32_t a = j * nu + i, b = j * nu + (i + 1) % nu,
                     c = ((j + 1) % nv) * nu + i, d = ((j + 1) % nv) * nu + (i + 1) % nu;
            m.indices.push_back({a, b, d});
            m.indices.push_back({a, d, c});
        }
    return m;
}

TEST(Polynomial, FindsEveryRealRootOfAQuartic) {
    Rng rng(101);
    for (int k = 0; k < 2000; ++k) {
        double r[4];
        for (double& x : r) x = 10 * rng.uniform() - 5;
        std::sort(r, r + 4);
        if (r[1] - r[0] < 1e-3 || r[2] - r[1] < 1e-3 || r[3] - r[2] < 1e-3) continue;
        // (t - r0)(t - r1)(t - r2)(t - r3), scaled.
        double c[5] = {1, 0, 0, 0, 0};
        for (double x : r) {
            for (int i = 4; i >= 1; --i) c[i] = c[i - 1] - x * c[i];
            c[0] = -x * c[0];
        }
        double s = 0.1 + rng.uniform();
        for (double& x : c) x *= s;
        double roots[4];
        ASSERT_EQ(poly_roots(c, 4, -6, 6, roots), 4);
        for (int i = 0; i < 4; ++i) EXPECT_NEAR(roots[i], r[i], 1e-9);
    }
}

TEST(Torus, AgreesWithADenseMeshOfItself) {
    Rng rng(102);
    Transform xf = Transform::rotate(30, {1, 0.2, 0}) * Transform::scale(1, 1.3, 1);
    Torus torus(xf, kR, kr);
    Scene scene;
    scene.add_shape(std::make_unique<TriangleMesh>(xf, torus_mesh(720, 240)));
    auto mesh = make_aggregate("bvh", scene.shapes());
    int rays = 0, mismatches = 0, hits = 0;
    for (int i = 0; i < 20000; ++i) {
        Vector3 a{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
        Point3 o = Point3(normalize(a) * 4);
        Point3 target{1.6 * (rng.uniform() - 0.5), 0.8 * (rng.uniform() - 0.5),
                      1.6 * (rng.uniform() - 0.5)};
        Ray r(o, normalize(target - o));
        ShapeHit ht, hm;
        bool ft = torus.intersect(r, 0, 0, kInfinity, &ht),
             fm = mesh->intersect(r, 0, kInfinity, &hm);
        ++rays;
        if (ft != fm) {
            ++mismatches;  // within a facet's sagitta of the silhouette
            continue;
        }
        if (!ft) continue;
        ++hits;
        EXPECT_NEAR(ht.t, hm.t, 2e-3) << i;
    }
    EXPECT_GT(hits, 5000);
    EXPECT_LT(mismatches, rays / 200) << mismatches;
}

TEST(Torus, HitsLieOnTheSurfaceWithOutwardNormals) {
    Rng rng(103);
    Torus torus(Transform(), kR, kr);
    int hits = 0;
    for (int i = 0; i < 5000; ++i) {
        Vector3 a{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
        Point3 o = Point3(normalize(a) * 3);
        Ray r(o, normalize(Point3{rng.uniform() - 0.5, 0.3 * (rng.uniform() - 0.5),
                                  rng.uniform() - 0.5} -
                           o));
        ShapeHit h;
        if (!torus.intersect(r, 0, 0, kInfinity, &h)) continue;
        ++hits;
        Point3 p = r.at(h.t);
        double q = std::hypot(p.x, p.z) - kR;
        EXPECT_NEAR(q * q + p.y * p.y, kr * kr, 1e-10);
        IsectPoint isect;
        torus.fill(r, h, &isect);
        EXPECT_NEAR(length(isect.normal), 1, 1e-12);
        EXPECT_FALSE(torus.inside(isect.point + Vector3(isect.normal) * 1e-6));
        EXPECT_TRUE(torus.inside(isect.point - Vector3(isect.normal) * 1e-6));
    }
    EXPECT_GT(hits, 1000);
}

TEST(Torus, FarAwayAndGrazingRaysDoNotSlipThrough) {
    Torus torus(Transform(), kR, kr);
    for (double dist : {10.0, 1e3, 1e5, 1e7}) {
        // Straight down onto the top of the tube at x = R: t = dist - r exactly.
        Ray r(Point3(kR, dist, 0), Vector3(0, -1, 0));
        ShapeHit h;
        ASSERT_TRUE(torus.intersect(r, 0, 0, kInfinity, &h)) << dist;
        EXPECT_NEAR(h.t, dist - kr, 1e-12 * dist) << dist;
        // Horizontally along the tube's top, just below the tangent plane: a grazing ray.
        for (double eps : {1e-3, 1e-6}) {
            Ray g(Point3(-dist, kr - eps, 0), Vector3(1, 0, 0));
            ASSERT_TRUE(torus.intersect(g, 0, 0, kInfinity, &h)) << dist << " " << eps;
            double x = std::sqrt(kr * kr - (kr - eps) * (kr - eps));
            EXPECT_NEAR(h.t, dist - kR - x, 1e-6 * dist) << dist << " " << eps;
        }
        // Just above the tube: a miss.
        Ray m(Point3(-dist, kr + 1e-6, 0), Vector3(1, 0, 0));
        EXPECT_FALSE(torus.intersect(m, 0, 0, kInfinity, &h));
    }
}

TEST(Torus, IsAClosedSolidForCsg) {
    std::vector<std::unique_ptr<Shape>> kids;
    kids.push_back(std::make_unique<Torus>(Transform(), kR, kr));
    kids.push_back(
        std::make_unique<Box>(Transform(), Point3(-2, -1, 0), Point3(2, 1, 2)));
    Csg half(CsgOp::kDifference, std::move(kids));
    // Along x through the ring: four surface points; the box removes nothing at z = 0-.
    Ray r(Point3(-5, 0, -0.01), Vector3(1, 0, 0));
    std::vector<Crossing> xs;
    bool start;
    half.crossings(r, &xs, &start);
    EXPECT_EQ(xs.size(), 4u);
    Ray s(Point3(-5, 0, 0.5), Vector3(1, 0, 0));  // through the removed half
    half.crossings(s, &xs, &start);
    EXPECT_EQ(xs.size(), 0u);
}

}  // namespace
}  // namespace snell
