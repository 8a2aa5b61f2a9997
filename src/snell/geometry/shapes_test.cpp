// Every analytic shape against an independent computation, on seeded random rays and
// random affine transforms (non-uniform scale and rotation).
#include <gtest/gtest.h>

#include <functional>

#include "snell/geometry/box.h"
#include "snell/geometry/cylinder.h"
#include "snell/geometry/disk.h"
#include "snell/geometry/masked_shape.h"
#include "snell/geometry/plane.h"
#include "snell/geometry/sphere.h"
#include "snell/math/random.h"
#include "test_util.h"

namespace snell {
namespace {

using test::random_affine;

// A ray from a random point on a sphere of radius 6 toward a random point near the
// origin.
Ray random_ray(Rng& rng) {
    auto u = [&] { return rng.uniform() * 2 - 1; };
    Vector3 a{u(), u(), u()};
    while (length(a) < 0.1) a = Vector3{u(), u(), u()};
    Point3 o = Point3(normalize(a) * 6);
    Point3 target{1.5 * u(), 1.5 * u(), 1.5 * u()};
    return Ray(o, normalize(target - o));
}

// The first t where inside() changes along the ray, by marching: an independent reference
// for any closed solid. Returns infinity if it never changes.
double march(const std::function<bool(const Point3&)>& inside, const Ray& r,
             double step) {
    bool start = inside(r.origin);
    for (double t = step; t < 14; t += step)
        if (inside(r.at(t)) != start) {
            double lo = t - step, hi = t;  // bisect for precision
            for (int i = 0; i < 50; ++i) {
                double mid = (lo + hi) / 2;
                (inside(r.at(mid)) == start ? lo : hi) = mid;
            }
            return (lo + hi) / 2;
        }
    return kInfinity;
}

// Checks a closed solid: hits agree with marching, normals are unit and point outward.
void check_solid(const std::function<std::unique_ptr<Shape>(const Transform&)>& make,
                 const std::function<bool(const Point3&)>& inside_obj, uint64_t seed) {
    Rng rng(seed);
    int rays = 0, disagreements = 0, hits = 0;
    for (int s = 0; s < 40; ++s) {
        Transform xf = random_affine(rng);
        auto shape = make(xf);
        Transform inv = xf.inverse();
        auto inside = [&](const Point3& p) { return inside_obj(inv(p)); };
        for (int k = 0; k < 50; ++k) {
            Ray r = random_ray(rng);
            ShapeHit h;
            bool hit = shape->intersect(r, 0, 0, kInfinity, &h);
            double ref = march(inside, r, 0.01);
            ++rays;
            if (hit != std::isfinite(ref) || (hit && std::abs(h.t - ref) > 1e-6)) {
                ++disagreements;  // a ray grazing closer than the march step
                continue;
            }
            if (!hit) continue;
            ++hits;
            IsectPoint isect;
            shape->fill(r, h, &isect);
            EXPECT_NEAR(length(isect.normal), 1, 1e-12);
            EXPECT_NEAR(distance(isect.point, r.at(h.t)), 0, 1e-9);
            // Outward: just outside along the normal is outside the solid.
            double e = 1e-6;
            EXPECT_FALSE(inside(isect.point + Vector3(isect.normal) * e));
            EXPECT_TRUE(inside(isect.point - Vector3(isect.normal) * e));
        }
    }
    EXPECT_GT(hits, rays / 10);
    EXPECT_LE(disagreements, rays / 200) << disagreements << " of " << rays;
}

TEST(Sphere, MatchesTheWorldSpaceQuadricOfItsEllipsoid) {
    Rng rng(11);
    for (int s = 0; s < 100; ++s) {
        Transform xf = random_affine(rng);
        Point3 c{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
        double radius = 0.3 + rng.uniform();
        Sphere sphere(xf, c, radius);
        // Q = M^-T S M^-1 with S the object-space quadric |x - c|^2 - r^2.
        Matrix4 S = Matrix4::identity();
        S.m[0][3] = S.m[3][0] = -c.x;
        S.m[1][3] = S.m[3][1] = -c.y;
        S.m[2][3] = S.m[3][2] = -c.z;
        S.m[3][3] = c.x * c.x + c.y * c.y + c.z * c.z - radius * radius;
        Matrix4 Q = xf.inverse_matrix().transposed() * S * xf.inverse_matrix();
        auto form = [&](const double a[4], const double b[4]) {
            double s = 0;
            for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j) s += a[i] * Q.m[i][j] * b[j];
            return s;
        };
        for (int k = 0; k < 20; ++k) {
            Ray r = random_ray(rng);
            double o[4] = {r.origin.x, r.origin.y, r.origin.z, 1};
            double d[4] = {r.direction.x, r.direction.y, r.direction.z, 0};
            double A = form(d, d), B = 2 * form(o, d), C = form(o, o);
            double disc = B * B - 4 * A * C;
            ShapeHit h;
            bool hit = sphere.intersect(r, 0, 0, kInfinity, &h);
            if (disc < -1e-9) {
                EXPECT_FALSE(hit);
                continue;
            }
            double t0 = (-B - std::sqrt(std::max(0.0, disc))) / (2 * A);
            double t1 = (-B + std::sqrt(std::max(0.0, disc))) / (2 * A);
            double expect = t0 > 0 ? t0 : (t1 > 0 ? t1 : kInfinity);
            if (std::abs(disc) < 1e-6) continue;  // grazing: either answer is fine
            ASSERT_EQ(hit, std::isfinite(expect));
            if (hit) {
                EXPECT_NEAR(h.t, expect, 1e-8 * (1 + expect));
            }
        }
    }
}

TEST(Sphere, IsAClosedSolidWithOutwardNormals) {
    check_solid(
        [](const Transform& xf) { return std::make_unique<Sphere>(xf, Point3(), 1.0); },
        [](const Point3& p) { return length(Vector3(p.x, p.y, p.z)) < 1; }, 12);
}

TEST(Sphere, UvCoversPolesAndSeam) {
    Sphere s(Transform(), Point3(), 2);
    Ray down(Point3(0, 5, 0), Vector3(0, -1, 0));
    ShapeHit h;
    ASSERT_TRUE(s.intersect(down, 0, 0, kInfinity, &h));
    IsectPoint i;
    s.fill(down, h, &i);
    EXPECT_NEAR(i.uv.y, 1, 1e-12);  // north pole
    Ray side(Point3(5, 0, 0), Vector3(-1, 0, 0));
    ASSERT_TRUE(s.intersect(side, 0, 0, kInfinity, &h));
    s.fill(side, h, &i);
    EXPECT_NEAR(i.uv.x, 0, 1e-12);
    EXPECT_NEAR(i.uv.y, 0.5, 1e-12);
}

TEST(Sphere, SmallFarSphereIsHitPrecisely) {
    // Cancellation-free discriminant: a 1e-4 sphere 1e4 away.
    Sphere s(Transform(), Point3(0, 0, -1e4), 1e-4);
    Ray r(Point3(0, 0, 0), Vector3(0, 0, -1));
    ShapeHit h;
    ASSERT_TRUE(s.intersect(r, 0, 0, kInfinity, &h));
    EXPECT_NEAR(h.t, 1e4 - 1e-4, 1e-10);
}

TEST(Box, IsAClosedSolidWithOutwardNormals) {
    Point3 lo(-1, -0.5, -0.8), hi(0.7, 1, 0.9);
    check_solid([&](const Transform& xf) { return std::make_unique<Box>(xf, lo, hi); },
                [&](const Point3& p) { return Bounds3(lo, hi).contains(p); }, 13);
}

TEST(Cylinder, CappedIsAClosedSolid) {
    check_solid(
        [](const Transform& xf) {
            return std::make_unique<Cylinder>(xf, 0.8, 1.5, true);
        },
        [](const Point3& p) {
            return p.x * p.x + p.z * p.z < 0.64 && p.y > 0 && p.y < 1.5;
        },
        14);
}

TEST(Cone, CappedIsAClosedSolid) {
    check_solid(
        [](const Transform& xf) { return std::make_unique<Cone>(xf, 1.0, 1.5, true); },
        [](const Point3& p) {
            double r = 1.0 * (1.5 - p.y) / 1.5;
            return p.y > 0 && p.y < 1.5 && p.x * p.x + p.z * p.z < r * r;
        },
        15);
}

TEST(Cylinder, OpenCylinderIsSeenFromInside) {
    Cylinder c(Transform(), 1, 2, false);
    Ray r(Point3(0, 5, 0), Vector3(0, -1, 0));  // down the open axis: no hit
    ShapeHit h;
    EXPECT_FALSE(c.intersect(r, 0, 0, kInfinity, &h));
    Ray r2(Point3(0, 1, 0), Vector3(1, 0, 0));  // from inside, hits the wall at 1
    ASSERT_TRUE(c.intersect(r2, 0, 0, kInfinity, &h));
    EXPECT_NEAR(h.t, 1, 1e-12);
}

TEST(Plane, HitsLieOnTheTransformedPlane) {
    Rng rng(16);
    for (int s = 0; s < 100; ++s) {
        Transform xf = random_affine(rng);
        Point3 p0{rng.uniform(), rng.uniform(), rng.uniform()};
        Normal3 n{rng.uniform() - 0.5, rng.uniform() - 0.5 + 0.01, rng.uniform() - 0.5};
        Plane plane(xf, p0, n);
        Transform inv = xf.inverse();
        for (int k = 0; k < 20; ++k) {
            Ray r = random_ray(rng);
            // Reference: sign of the object-space plane equation along the ray.
            auto side = [&](double t) { return dot(inv(r.at(t)) - p0, n); };
            double ref =
                march([&](const Point3& p) { return dot(inv(p) - p0, n) < 0; }, r, 0.01);
            ShapeHit h;
            bool hit = plane.intersect(r, 0, 0, kInfinity, &h);
            if (std::isfinite(ref)) {
                ASSERT_TRUE(hit);
                EXPECT_NEAR(h.t, ref, 1e-7);
                EXPECT_NEAR(side(h.t), 0, 1e-9);
                IsectPoint i;
                plane.fill(r, h, &i);
                EXPECT_NEAR(dot(inv(i.point) - p0, n), 0, 1e-12);
            } else if (hit) {
                EXPECT_GT(h.t, 13);  // beyond the march's reach
            }
        }
    }
}

TEST(Disk, HitsAreOnTheDiskAndMissesOffIt) {
    Rng rng(17);
    int hits = 0;
    for (int s = 0; s < 100; ++s) {
        Transform xf = random_affine(rng);
        Disk disk(xf, 0.9);
        Transform inv = xf.inverse();
        for (int k = 0; k < 20; ++k) {
            Ray r = random_ray(rng);
            Ray o = inv(r);
            ShapeHit h;
            bool hit = disk.intersect(r, 0, 0, kInfinity, &h);
            if (o.direction.y == 0) continue;
            double t = -o.origin.y / o.direction.y;
            Point3 q = o.at(t);
            double rr = std::sqrt(q.x * q.x + q.z * q.z);
            if (std::abs(rr - 0.9) < 1e-9) continue;
            bool expect = t > 0 && rr < 0.9;
            ASSERT_EQ(hit, expect);
            if (hit) {
                ++hits;
                EXPECT_NEAR(h.t, t, 1e-9);
                IsectPoint i;
                disk.fill(r, h, &i);
                EXPECT_NEAR(inv(i.point).y, 0, 1e-12);
                EXPECT_NEAR(i.uv.y, rr / 0.9, 1e-9);
            }
        }
    }
    EXPECT_GT(hits, 50);
}

// The azimuth of an object-space offset about +y, from +x toward -z, in [0, 2 pi).
double azimuth_of(const Vector3& d) {
    double phi = std::atan2(-d.z, d.x);
    return phi < 0 ? phi + 2 * kPi : phi;
}

// A cut quadric against its whole self: the nearest crossing of the whole surface whose
// object-space point `kept` is the cut shape's hit, and there is none where none is kept.
// Crossings within `margin` of a cut's edge are skipped (either answer is right there).
void check_cut(const Shape& whole, const Shape& cut, const Transform& xf,
               const std::function<double(const Point3&)>& edge_distance, Rng& rng,
               int* hits) {
    Transform inv = xf.inverse();
    for (int k = 0; k < 40; ++k) {
        Ray r = random_ray(rng);
        std::vector<ShapeHit> crossings;
        whole.surface_points(r, &crossings);
        double expect = kInfinity;
        bool near_edge = false;
        for (const ShapeHit& c : crossings) {
            if (!(c.t > 0)) continue;
            double e = edge_distance(inv(r.at(c.t)));
            if (std::abs(e) < 1e-7) near_edge = true;
            if (e > 0) {
                expect = c.t;
                break;
            }
        }
        if (near_edge) continue;
        ShapeHit h;
        bool hit = cut.intersect(r, 0, 0, kInfinity, &h);
        ASSERT_EQ(hit, std::isfinite(expect)) << "ray " << k;
        if (!hit) continue;
        ++*hits;
        EXPECT_NEAR(h.t, expect, 1e-9 * (1 + expect));
        IsectPoint i;
        cut.fill(r, h, &i);
        EXPECT_NEAR(length(i.normal), 1, 1e-12);
        EXPECT_GE(i.uv.x, -1e-12);
        EXPECT_LE(i.uv.x, 1 + 1e-12);
        EXPECT_GE(i.uv.y, -1e-9);
        EXPECT_LE(i.uv.y, 1 + 1e-9);
    }
}

TEST(Sphere, ACutSphereKeepsItsZoneAndSectorOnly) {
    Rng rng(41);
    int hits = 0;
    for (int s = 0; s < 60; ++s) {
        Transform xf = random_affine(rng);
        Point3 c(0.2, -0.1, 0.3);
        double r = 1.1;
        SphereCut cut{-0.4 + 0.3 * rng.uniform(), 0.2 + 0.8 * rng.uniform(),
                      radians(30 + 300 * rng.uniform())};
        Sphere whole(xf, c, r), part(xf, c, r, cut);
        EXPECT_FALSE(part.closed());
        // Positive inside the kept part: the least margin to a height or an azimuth.
        auto edge = [&](const Point3& p) {
            Vector3 d = p - c;
            double phi = azimuth_of(d);
            return std::min(
                {d.y - cut.y_min, cut.y_max - d.y, r * (cut.phi_max - phi), r * phi});
        };
        check_cut(whole, part, xf, edge, rng, &hits);
    }
    EXPECT_GT(hits, 300);
}

TEST(Sphere, ACutSphereHasTheAreaOfItsZone) {
    // Archimedes: a zone of height h on a sphere of radius r has area 2 pi r h.
    Sphere zone(Transform(), Point3(), 2, {-0.5, 1.5, 2 * kPi});
    EXPECT_NEAR(zone.area(0), 2 * kPi * 2 * 2, 1e-12);
    Sphere sector(Transform(), Point3(), 2, {-kInfinity, kInfinity, kPi / 2});
    EXPECT_NEAR(sector.area(0), 4 * kPi * 4 / 4, 1e-12);
    EXPECT_TRUE(Sphere(Transform(), Point3(), 2, {-3, 3, 2 * kPi}).closed());
    // Samples lie on the part kept, and v runs from its lowest to its highest point.
    Rng rng(5);
    for (int i = 0; i < 1000; ++i) {
        auto smp = zone.sample_area(0, {rng.uniform(), rng.uniform()});
        ASSERT_TRUE(smp);
        Point3 p = smp->isect.point;
        EXPECT_NEAR(length(Vector3(p.x, p.y, p.z)), 2, 1e-12);
        EXPECT_GE(p.y, -0.5 - 1e-12);
        EXPECT_LE(p.y, 1.5 + 1e-12);
        EXPECT_NEAR(smp->pdf, 1 / zone.area(0), 1e-12);
    }
    Ray up(Point3(0, -5, 0), Vector3(0, 1, 0));  // through both cut-off poles
    ShapeHit h;
    EXPECT_FALSE(zone.intersect(up, 0, 0, kInfinity, &h));
    Ray side(Point3(-5, 1.5 - 1e-6, 0), Vector3(1, 0, 0));
    ASSERT_TRUE(zone.intersect(side, 0, 0, kInfinity, &h));
    IsectPoint i;
    zone.fill(side, h, &i);
    EXPECT_NEAR(i.uv.y, 1, 1e-5);
}

TEST(Disk, AnAnnulusSectorKeepsItsRingAndAzimuthsOnly) {
    Rng rng(43);
    int hits = 0;
    for (int s = 0; s < 80; ++s) {
        Transform xf = random_affine(rng);
        double inner = 0.6 * rng.uniform(), phi_max = radians(20 + 330 * rng.uniform());
        Disk whole(xf, 1.2), part(xf, 1.2, inner, phi_max);
        auto edge = [&](const Point3& p) {
            double rho = std::sqrt(p.x * p.x + p.z * p.z), phi = azimuth_of(p - Point3());
            return std::min({rho - inner, 1.2 - rho, rho * (phi_max - phi), rho * phi});
        };
        check_cut(whole, part, xf, edge, rng, &hits);
        EXPECT_NEAR(part.area(0) / whole.area(0),
                    phi_max / (2 * kPi) * (1 - inner * inner / 1.44), 1e-12);
    }
    EXPECT_GT(hits, 100);
}

// pbrt-v4's disk (u, v): v from 0 at the rim to 1 at the inner radius, dpdv the step
// along it.
TEST(Disk, PbrtsVRunsFromTheRimToTheInnerRadius) {
    Disk snells(Transform(), 2, 0.5), pbrts(Transform(), 2, 0.5, 2 * kPi, true);
    Rng rng(47);
    for (int i = 0; i < 100; ++i) {
        double rho = 0.5 + 1.5 * rng.uniform(), phi = 2 * kPi * rng.uniform();
        Point3 at(rho * std::cos(phi), 0, -rho * std::sin(phi));
        Ray ray(at + Vector3(0, 1, 0), Vector3(0, -1, 0));
        ShapeHit a, b;
        ASSERT_TRUE(snells.intersect(ray, 0, 0, kInfinity, &a));
        ASSERT_TRUE(pbrts.intersect(ray, 0, 0, kInfinity, &b));
        IsectPoint ia, ib;
        snells.fill(ray, a, &ia);
        pbrts.fill(ray, b, &ib);
        EXPECT_NEAR(ia.uv.y, rho / 2, 1e-9);
        EXPECT_NEAR(ib.uv.y, (2 - rho) / 1.5, 1e-9);
        EXPECT_NEAR(ib.uv.x, ia.uv.x, 1e-12);
        // A step dv moves the point by dpdv dv: toward the centre, (radius - inner) dv.
        Vector3 step = Vector3(std::cos(phi), 0, -std::sin(phi)) * (-1.5);
        EXPECT_NEAR(length(ib.dpdv - step), 0, 1e-9);
    }
}

TEST(Cylinder, APartialCylinderKeepsItsAzimuthsOnly) {
    Rng rng(44);
    int hits = 0;
    for (int s = 0; s < 60; ++s) {
        Transform xf = random_affine(rng);
        double phi_max = radians(20 + 330 * rng.uniform());
        Cylinder whole(xf, 0.8, 1.5, false), part(xf, 0.8, 1.5, false, phi_max);
        auto edge = [&](const Point3& p) {
            double phi = azimuth_of(p - Point3());
            return std::min({0.8 * (phi_max - phi), 0.8 * phi, p.y, 1.5 - p.y});
        };
        check_cut(whole, part, xf, edge, rng, &hits);
    }
    EXPECT_GT(hits, 200);
    // Areas: the side, and with caps both disks.
    EXPECT_NEAR(Cylinder(Transform(), 0.8, 1.5, false).area(0), 2 * kPi * 0.8 * 1.5,
                1e-12);
    EXPECT_NEAR(Cylinder(Transform(), 0.8, 1.5, true).area(0),
                2 * kPi * 0.8 * 1.5 + 2 * kPi * 0.64, 1e-12);
    EXPECT_FALSE(Cylinder(Transform(), 0.8, 1.5, true, kPi).closed());
}

// Cuts away the half of a shape whose u is below 1/2.
class HalfMask final : public SurfaceMask {
  public:
    bool cut_away(const IsectPoint& isect, const Ray&) const override {
        return isect.uv.x < 0.5;
    }
};

TEST(MaskedShape, RaysGoOnPastWhatTheMaskCutsAway) {
    // A sphere with the azimuths below pi cut away by a mask is the sphere cut to the
    // sector [0, pi] turned by pi: the same hits, found by searching past cut-outs.
    Rng rng(45);
    HalfMask mask;
    int hits = 0;
    for (int s = 0; s < 60; ++s) {
        Transform xf = random_affine(rng);
        auto inner = std::make_unique<Sphere>(xf, Point3(), 1.0);
        MaskedShape masked(std::move(inner), &mask);
        masked.id = 7;
        Transform turned = xf * Transform::rotate(180, {0, 1, 0});
        Sphere sector(turned, Point3(), 1.0, {-kInfinity, kInfinity, kPi});
        EXPECT_FALSE(masked.closed());
        Transform inv = turned.inverse();
        for (int k = 0; k < 40; ++k) {
            Ray r = random_ray(rng);
            ShapeHit a, b;
            bool ha = masked.intersect(r, 0, 0, kInfinity, &a);
            bool hb = sector.intersect(r, 0, 0, kInfinity, &b);
            if (hb) {
                Point3 p = inv(r.at(b.t));
                double phi = azimuth_of(p - Point3());
                if (phi < 1e-7 || phi > kPi - 1e-7) continue;  // on the cut's edge
            }
            ASSERT_EQ(ha, hb);
            if (!ha) continue;
            ++hits;
            EXPECT_NEAR(a.t, b.t, 1e-9);
            IsectPoint i;
            masked.fill(r, a, &i);
            EXPECT_EQ(i.shape, 7u);  // the wrapper's index, which the scene knows
            EXPECT_GE(i.uv.x, 0.5);
        }
    }
    EXPECT_GT(hits, 300);
}

TEST(Quadratic, SolvesWithoutCancellation) {
    Real t0, t1;
    ASSERT_TRUE(solve_quadratic(1, -1e8, 1, &t0, &t1));
    EXPECT_NEAR(t0, 1e-8, 1e-20);
    EXPECT_NEAR(t1, 1e8, 1e-4);
    EXPECT_FALSE(solve_quadratic(1, 0, 1, &t0, &t1));
}

}  // namespace
}  // namespace snell
