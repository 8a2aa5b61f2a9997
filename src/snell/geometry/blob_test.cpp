// Blobs against dense sampling of their field along each ray, gradient normals, a thin
// neck that bounded stepping could miss, negative elements, and CSG.
#include "snell/geometry/blob.h"

#include <gtest/gtest.h>

#include "snell/geometry/csg.h"
#include "snell/geometry/sphere.h"
#include "snell/math/random.h"

namespace snell {
namespace {

std::vector<BlobElement> random_elements(Rng& rng, int n) {
    std::vector<BlobElement> e;
    for (int i = 0; i < n; ++i)
        e.push_back(
            {Point3{2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1},
             0.4 + 0.6 * rng.uniform(), i % 7 == 6 ? -0.5 : 0.5 + rng.uniform()});
    return e;
}

// First t where the field crosses the threshold, by dense sampling and bisection.
double sample(const Blob& b, const Ray& r, double threshold, double step, double tmax) {
    auto f = [&](double t) { return b.field(r.at(t)) - threshold; };
    double prev = f(0);
    for (double t = step; t < tmax; t += step) {
        double v = f(t);
        if ((v > 0) != (prev > 0)) {
            double lo = t - step, hi = t;
            for (int i = 0; i < 60; ++i) {
                double m = (lo + hi) / 2;
                ((f(m) > 0) == (prev > 0) ? lo : hi) = m;
            }
            return (lo + hi) / 2;
        }
        prev = v;
    }
    return kInfinity;
}

TEST(Blob, AgreesWithDenseSamplingOfItsField) {
    Rng rng(111);
    int hits = 0, disagreements = 0, rays = 0;
    for (int s = 0; s < 20; ++s) {
        Blob blob(Transform(), random_elements(rng, 12), 0.5);
        for (int k = 0; k < 100; ++k) {
            Vector3 a{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
            Point3 o = Point3(normalize(a) * 4);
            Ray r(o, normalize(Point3{rng.uniform() - 0.5, rng.uniform() - 0.5,
                                      rng.uniform() - 0.5} -
                               o));
            ShapeHit h;
            bool hit = blob.intersect(r, 0, 0, kInfinity, &h);
            double ref = sample(blob, r, 0.5, 0.002, 9);
            ++rays;
            if (hit != std::isfinite(ref) || (hit && std::abs(h.t - ref) > 1e-7)) {
                ++disagreements;  // grazing closer than the sampling step
                continue;
            }
            if (!hit) continue;
            ++hits;
            EXPECT_NEAR(blob.field(r.at(h.t)), 0.5, 1e-9);
            IsectPoint i;
            blob.fill(r, h, &i);
            // Outward: the field falls along the normal.
            EXPECT_LT(blob.field(i.point + Vector3(i.normal) * 1e-5), 0.5);
            EXPECT_GT(blob.field(i.point - Vector3(i.normal) * 1e-5), 0.5);
        }
    }
    EXPECT_GT(hits, 500);
    EXPECT_LE(disagreements, rays / 200);
}

TEST(Blob, AThinNeckIsNeverMissed) {
    // Two elements whose fields just overlap above the threshold: a neck of radius ~1e-3.
    // Find the distance where the neck closes: at the midpoint the field is
    // 2 (1 - (d/2)^2)^2 for unit radii; threshold slightly below the pinch value.
    double d = 1.2, mid = 2 * std::pow(1 - 0.36, 2);  // field at the midpoint
    double threshold = mid * (1 - 1e-6);
    Blob blob(Transform(), {{Point3(-0.6, 0, 0), 1, 1}, {Point3(0.6, 0, 0), 1, 1}},
              threshold);
    (void)d;
    // Straight down through the midpoint: the neck is there, and the ray must hit it.
    Ray r(Point3(0, 5, 0), Vector3(0, -1, 0));
    ShapeHit h;
    ASSERT_TRUE(blob.intersect(r, 0, 0, kInfinity, &h));
    EXPECT_NEAR(h.t, 5, 1e-2);
    // Beside the neck it misses.
    Ray m(Point3(0, 5, 0.05), Vector3(0, -1, 0));
    EXPECT_FALSE(blob.intersect(m, 0, 0, kInfinity, &h));
}

TEST(Blob, ASingleElementIsASphereOfKnownRadius) {
    // strength (1 - r^2)^2 = threshold at r^2 = 1 - sqrt(threshold).
    Blob blob(Transform::translate({1, 2, 3}), {{Point3(), 2, 1}}, 0.25);
    double radius = 2 * std::sqrt(1 - std::sqrt(0.25));
    Ray r(Point3(1, 2, 10), Vector3(0, 0, -1));
    ShapeHit h;
    ASSERT_TRUE(blob.intersect(r, 0, 0, kInfinity, &h));
    EXPECT_NEAR(h.t, 7 - radius, 1e-12);
    std::vector<ShapeHit> pts;
    blob.surface_points(r, &pts);
    ASSERT_EQ(pts.size(), 2u);
    EXPECT_NEAR(pts[1].t, 7 + radius, 1e-12);
}

TEST(Blob, NegativeElementsCarveAndCsgWorks) {
    Blob carved(Transform(), {{Point3(), 1, 1}, {Point3(0, 0, 0.9), 0.5, -2}}, 0.25);
    // Through the carved side the surface is deeper than the plain sphere's.
    Ray r(Point3(0, 0, 5), Vector3(0, 0, -1));
    ShapeHit h;
    ASSERT_TRUE(carved.intersect(r, 0, 0, kInfinity, &h));
    EXPECT_GT(h.t, 5 - std::sqrt(1 - 0.5) + 0.05);
    std::vector<std::unique_ptr<Shape>> kids;
    kids.push_back(std::make_unique<Blob>(
        Transform(), std::vector<BlobElement>{{Point3(), 1, 1}}, 0.25));
    kids.push_back(std::make_unique<Sphere>(Transform(), Point3(0, 0, 1), 0.5));
    Csg c(CsgOp::kDifference, std::move(kids));
    std::vector<Crossing> xs;
    bool start;
    c.crossings(r, &xs, &start);
    ASSERT_EQ(xs.size(), 2u);
    EXPECT_NEAR(xs[0].t, 5 - 0.5, 1e-12);  // the cut sphere's far side, at z = 0.5
}

}  // namespace
}  // namespace snell
