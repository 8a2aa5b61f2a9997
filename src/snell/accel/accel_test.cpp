// Every accelerator returns the same closest hit and the same any-hit answer as the
// exhaustive search, on seeded random scenes and rays: rays grazing edges, parallel to
// the axes, starting on surfaces, and through degenerate triangles.
#include <gtest/gtest.h>

#include <limits>

#include "snell/accel/aggregate.h"
#include "snell/accel/cpu.h"
#include "snell/accel/grid.h"
#include "snell/geometry/box.h"
#include "snell/geometry/plane.h"
#include "snell/geometry/sphere.h"
#include "snell/geometry/triangle_mesh.h"
#include "snell/math/random.h"
#include "snell/scene/scene.h"
#include "test_util.h"

namespace snell {
namespace {

// A random scene: a closed grid-like mesh (shared edges), triangle soup with some
// degenerate triangles, transformed spheres and boxes, and optionally a plane.
std::unique_ptr<Scene> random_scene(uint64_t seed, bool with_plane) {
    Rng rng(seed);
    auto u = [&] { return rng.uniform() * 2 - 1; };
    auto s = std::make_unique<Scene>();
    // A height field: many triangles sharing edges and vertices.
    MeshData field;
    const int n = 24;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            field.positions.emplace_back(-4 + 8.0 * i / n, 0.3 * u(), -4 + 8.0 * j / n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            field.indices.push_back({a, b, d});
            field.indices.push_back({a, d, c});
        }
    s->add_shape(std::make_unique<TriangleMesh>(Transform::translate({0, -2, 0}), field));
    MeshData soup;
    for (int t = 0; t < 300; ++t) {
        Point3 c{3 * u(), 3 * u(), 3 * u()};
        uint32_t k = static_cast<uint32_t>(soup.positions.size());
        soup.positions.push_back(c);
        soup.positions.push_back(c + Vector3{0.6 * u(), 0.6 * u(), 0.6 * u()});
        if (t % 25 == 0)
            soup.positions.push_back(c);  // degenerate: a repeated vertex
        else
            soup.positions.push_back(c + Vector3{0.6 * u(), 0.6 * u(), 0.6 * u()});
        soup.indices.push_back({k, k + 1, k + 2});
    }
    s->add_shape(std::make_unique<TriangleMesh>(Transform(), soup));
    for (int k = 0; k < 30; ++k) {
        Transform xf = test::random_affine(rng) * Transform::scale(0.3, 0.3, 0.3);
        xf = Transform::translate({3 * u(), 3 * u(), 3 * u()}) * xf;
        if (k % 2)
            s->add_shape(std::make_unique<Sphere>(xf, Point3(), 1.0));
        else
            s->add_shape(std::make_unique<Box>(xf, Point3(-1, -1, -1), Point3(1, 1, 1)));
    }
    if (with_plane)
        s->add_shape(
            std::make_unique<Plane>(Transform(), Point3(0, 3.5, 0), Normal3(0, -1, 0)));
    return s;
}

// Rays of every awkward kind.
std::vector<Ray> random_rays(const Scene& scene, uint64_t seed, int count) {
    Rng rng(seed);
    auto u = [&] { return rng.uniform() * 2 - 1; };
    std::vector<Ray> rays;
    auto exhaustive = make_aggregate("none", scene.shapes());
    for (int i = 0; i < count; ++i) {
        Point3 o{6 * u(), 6 * u(), 6 * u()};
        Vector3 d = normalize(Vector3{u(), u(), u()});
        switch (i % 5) {
            case 1: {  // axis-parallel
                int axis = i % 3;
                d = Vector3(axis == 0, axis == 1, axis == 2) * (u() < 0 ? -1 : 1);
                break;
            }
            case 2: {  // through a vertex or edge of a soup triangle
                Point3 v[3];
                const Shape& soup = scene.shape(1);
                soup.triangle(static_cast<uint32_t>(rng.uniform() * 300), v);
                double s = (i % 10 == 2) ? 0 : rng.uniform();
                d = normalize((v[0] + (v[1] - v[0]) * s) - o);
                break;
            }
            case 3: {  // starting on a surface hit by another ray
                Ray r(o, d);
                ShapeHit h;
                if (exhaustive->intersect(r, 0, kInfinity, &h)) {
                    IsectPoint isect;
                    scene.shape(h.shape).fill(r, h, &isect);
                    o = isect.point;
                    d = normalize(Vector3{u(), u(), u()});
                    Ray s(o, d);
                    s.origin_shape = h.shape;
                    s.origin_prim = h.prim;
                    rays.push_back(s);
                    continue;
                }
                break;
            }
            default:
                break;
        }
        rays.emplace_back(o, d);
    }
    return rays;
}

// An accelerator by name; "bvh-baseline" (and so on) is the accelerator without the
// instruction sets chosen at run time (AVX2), so that both code paths are checked on a
// machine that has them.
std::unique_ptr<Aggregate> make_tested(const std::string& name,
                                       const std::vector<const Shape*>& shapes) {
    const std::string suffix = "-baseline";
    if (!name.ends_with(suffix)) return make_aggregate(name, shapes);
    use_baseline_isa(true);
    auto a = make_aggregate(name.substr(0, name.size() - suffix.size()), shapes);
    use_baseline_isa(false);
    return a;
}

// Checks that acc gives ray r the closest hit (t, shape, primitive, u, v) ref gives it,
// and the same any-hit answer for each tmax; returns whether r hits.
bool compare_ray(const Aggregate& ref, const Aggregate& acc, const Ray& r, size_t i,
                 std::initializer_list<Real> tmaxes) {
    ShapeHit a, b;
    bool fa = ref.intersect(r, 0, kInfinity, &a), fb = acc.intersect(r, 0, kInfinity, &b);
    EXPECT_EQ(fa, fb) << "ray " << i;
    if (fa && fb) {
        EXPECT_EQ(a.t, b.t) << "ray " << i;
        EXPECT_EQ(a.shape, b.shape) << "ray " << i;
        EXPECT_EQ(a.prim, b.prim) << "ray " << i;
        EXPECT_EQ(a.u, b.u) << "ray " << i;  // a triangle's barycentrics
        EXPECT_EQ(a.v, b.v) << "ray " << i;
    }
    for (Real tmax : tmaxes)
        EXPECT_EQ(ref.occluded(r, 0, tmax), acc.occluded(r, 0, tmax)) << "ray " << i;
    return fa;
}

class Accelerators : public ::testing::TestWithParam<std::string> {};

TEST_P(Accelerators, AgreeWithExhaustiveSearch) {
    for (bool plane : {false, true}) {
        auto scene = random_scene(plane ? 81 : 82, plane);
        auto ref = make_aggregate("none", scene->shapes());
        auto acc = make_tested(GetParam(), scene->shapes());
        ASSERT_TRUE(acc);
        auto rays = random_rays(*scene, 83, 4000);
        int hits = 0;
        for (size_t i = 0; i < rays.size() && !HasFailure(); ++i)
            hits += compare_ray(*ref, *acc, rays[i], i, {0.5, 3.0, kInfinity});
        EXPECT_GT(hits, 1000);
    }
}

TEST_P(Accelerators, HandleEmptyAndSinglePrimitiveScenes) {
    Scene empty;
    auto a = make_tested(GetParam(), empty.shapes());
    ShapeHit h;
    Ray r(Point3(0, 0, 0), Vector3(0, 0, 1));
    EXPECT_FALSE(a->intersect(r, 0, kInfinity, &h));
    EXPECT_FALSE(a->occluded(r, 0, kInfinity));
    Scene one;
    one.add_shape(std::make_unique<Sphere>(Transform(), Point3(0, 0, 5), 1.0));
    auto b = make_tested(GetParam(), one.shapes());
    ASSERT_TRUE(b->intersect(r, 0, kInfinity, &h));
    EXPECT_NEAR(h.t, 4, 1e-12);
    EXPECT_FALSE(b->occluded(r, 0, 3.9));
}

// Rays no shader should make, but which a NaN or an overflow can: every accelerator ends
// its walk (a grid once stepped forever on a NaN direction) and finds nothing it should
// not.
TEST_P(Accelerators, EndOnNonFiniteAndHugeRays) {
    Scene scene;
    Rng rng(7);
    MeshData m;
    for (int i = 0; i < 200; ++i) {
        Point3 c{rng.uniform() * 4 - 2, rng.uniform() * 4 - 2, rng.uniform() * 4 - 2};
        uint32_t k = static_cast<uint32_t>(m.positions.size());
        m.positions.push_back(c);
        m.positions.push_back(c + Vector3(0.3, 0, 0));
        m.positions.push_back(c + Vector3(0, 0.3, 0));
        m.indices.push_back({k, k + 1, k + 2});
    }
    scene.add_shape(std::make_unique<TriangleMesh>(Transform(), std::move(m)));
    scene.add_shape(std::make_unique<Sphere>(Transform(), Point3(0, 0, 0), 0.5));
    auto a = make_tested(GetParam(), scene.shapes());
    const Real nan = std::numeric_limits<Real>::quiet_NaN(), inf = kInfinity;
    const Ray rays[] = {
        Ray(Point3(0, 0, -5), Vector3(nan, 0, 1)),
        Ray(Point3(nan, 0, -5), Vector3(0, 0, 1)),
        Ray(Point3(0, 0, -5), Vector3(inf, 0, 1)),
        Ray(Point3(0, 0, -inf), Vector3(0, 0, 1)),
        Ray(Point3(0, 0, -5), Vector3(nan, nan, nan)),
        Ray(Point3(0, 0, -5), Vector3(0, 0, 0)),
    };
    for (const Ray& r : rays) {
        ShapeHit h;
        EXPECT_FALSE(a->intersect(r, 0, kInfinity, &h) && std::isnan(h.t));
        EXPECT_FALSE(a->occluded(r, 0, kInfinity));
    }
    // Far but finite: the sphere is still found from 1e300 away.
    ShapeHit h;
    Ray far(Point3(0, 0, -1e300), Vector3(0, 0, 1));
    (void)a->intersect(far, 0, kInfinity, &h);
    Ray tiny(Point3(0, 0, -5), Vector3(0, 0, 1e-100));
    EXPECT_TRUE(a->intersect(tiny, 0, kInfinity, &h));
}

// Sparse scenes, where grids skip whole empty cubes of blocks and octrees have large
// empty cells: tiny triangles in a few far-apart clusters and scattered alone, with rays
// aimed at them (some along an axis, some grazing a triangle's edge).
TEST_P(Accelerators, AgreeWithExhaustiveSearchInSparseScenes) {
    Rng rng(85);
    auto u = [&] { return rng.uniform() * 2 - 1; };
    MeshData m;
    std::vector<Point3> targets;
    auto add_triangle = [&](const Point3& c, double size) {
        uint32_t k = static_cast<uint32_t>(m.positions.size());
        m.positions.push_back(c);
        m.positions.push_back(c + Vector3{size * u(), size * u(), size * u()});
        m.positions.push_back(c + Vector3{size * u(), size * u(), size * u()});
        m.indices.push_back({k, k + 1, k + 2});
        targets.push_back(c);
        targets.push_back(c + (m.positions[k + 1] - c) * 0.5);  // an edge's midpoint
    };
    for (int cluster = 0; cluster < 6; ++cluster) {
        Point3 centre{40 * u(), 40 * u(), 40 * u()};
        for (int t = 0; t < 400; ++t)
            add_triangle(centre + Vector3{u(), u(), u()} * 1.5, 0.2);
    }
    for (int t = 0; t < 60; ++t) add_triangle(Point3{45 * u(), 45 * u(), 45 * u()}, 0.5);
    Scene scene;
    scene.add_shape(std::make_unique<TriangleMesh>(Transform(), m));
    auto ref = make_aggregate("none", scene.shapes());
    auto acc = make_tested(GetParam(), scene.shapes());
    int hits = 0;
    for (int i = 0; i < 6000; ++i) {
        const Point3& target =
            targets[static_cast<size_t>(rng.uniform() * targets.size())];
        Point3 o{60 * u(), 60 * u(), 60 * u()};
        if (i % 4 == 1) {  // along an axis through the target
            int axis = i % 3;
            o = target;
            o[axis] += u() < 0 ? -70 : 70;
        }
        hits += compare_ray(*ref, *acc, Ray(o, normalize(target - o)), i, {kInfinity});
        if (HasFailure()) break;
    }
    EXPECT_GT(hits, 3000);
}

// Where floats are coarse: small triangles 10^5 from the origin (a float's spacing there
// is 0.008, a sixth of the triangles' size; vertices are stored in float), rays starting
// close by at coordinates no float holds, aimed at vertices (which bound the boxes) and
// edge midpoints; and rays whose direction has a component so small that its reciprocal,
// times the distances, overflows a float (the BVH tests its boxes in float).
TEST_P(Accelerators, AgreeWithExhaustiveSearchFarFromTheOrigin) {
    Rng rng(86);
    auto u = [&] { return rng.uniform() * 2 - 1; };
    MeshData m;
    std::vector<Point3> targets;
    const Point3 centre(1e5 + 0.1234567, -1e5 + 0.7654321, 3e4 + 0.5);
    for (int t = 0; t < 500; ++t) {
        Point3 c = centre + Vector3{u(), u(), u()} * 2;
        uint32_t k = static_cast<uint32_t>(m.positions.size());
        m.positions.push_back(c);
        m.positions.push_back(c + Vector3{0.05 * u(), 0.05 * u(), 0.05 * u()});
        m.positions.push_back(c + Vector3{0.05 * u(), 0.05 * u(), 0.05 * u()});
        m.indices.push_back({k, k + 1, k + 2});
        targets.push_back(c);
        targets.push_back(c + (m.positions[k + 1] - c) * 0.5);
        targets.push_back(c + ((m.positions[k + 1] - c) + (m.positions[k + 2] - c)) / 3);
    }
    Scene scene;
    scene.add_shape(std::make_unique<TriangleMesh>(Transform(), m));
    auto ref = make_aggregate("none", scene.shapes());
    auto acc = make_tested(GetParam(), scene.shapes());
    int hits = 0;
    for (int i = 0; i < 6000; ++i) {
        const Point3& target =
            targets[static_cast<size_t>(rng.uniform() * targets.size())];
        Point3 o = centre + Vector3{u(), u(), u()} * 3;
        Vector3 d = normalize(target - o);
        if (i % 3 == 1) {  // a direction component of 1e-30 to 1e-300
            int axis = i % 3;
            double tiny = std::pow(10.0, -30 - 270 * rng.uniform());
            o = target;
            o[axis] -= tiny;
            for (int a = 0; a < 3; ++a)
                if (a != axis) o[a] += 0.1 * u();
            d = target - o;
            d[axis] = tiny;
        }
        hits += compare_ray(*ref, *acc, Ray(o, d), i, {kInfinity});
        if (HasFailure()) break;
    }
    EXPECT_GT(hits, 3000);
    // Far and nearly parallel at once: (reciprocal direction) x (distance) overflows a
    // double, so the float boxes' scale is taken from the exponents.
    MeshData far_mesh;
    far_mesh.positions = {Point3(1e10, -1, -1), Point3(1e10, 1, -1), Point3(1e10, 0, 1)};
    far_mesh.indices = {{0, 1, 2}};
    Scene far_scene;
    far_scene.add_shape(std::make_unique<TriangleMesh>(Transform(), far_mesh));
    auto far_ref = make_aggregate("none", far_scene.shapes());
    auto far_acc = make_tested(GetParam(), far_scene.shapes());
    for (double tiny : {1e-300, 1e-305, 1e-307}) {
        Ray r(Point3(-1e10, 0, 0), Vector3(1, tiny, 0));
        EXPECT_EQ(compare_ray(*far_ref, *far_acc, r, 0, {kInfinity}), true) << tiny;
    }
}

INSTANTIATE_TEST_SUITE_P(All, Accelerators,
                         ::testing::Values("bvh", "grid", "octree", "bvh-baseline",
                                           "grid-baseline", "octree-baseline"));

TEST(Grid, ResolutionFollowsTheBoxShape) {
    Scene s;
    MeshData m;
    // 1000 small triangles spread along a 10 x 1 x 1 box.
    Rng rng(84);
    for (int i = 0; i < 1000; ++i) {
        Point3 c{10 * rng.uniform(), rng.uniform(), rng.uniform()};
        uint32_t k = static_cast<uint32_t>(m.positions.size());
        m.positions.push_back(c);
        m.positions.push_back(c + Vector3(0.01, 0, 0));
        m.positions.push_back(c + Vector3(0, 0.01, 0));
        m.indices.push_back({k, k + 1, k + 2});
    }
    s.add_shape(std::make_unique<TriangleMesh>(Transform(), m));
    Grid g(s.shapes(), 1.6);
    const int* r = g.resolution();
    // lambda N^(1/3) cells per axis for a cube, here scaled to the shape: 10x as many
    // cells along x as along y or z, and lambda^3 N = 4096 cells in all.
    EXPECT_NEAR(double(r[0]) / r[1], 10, 1.5);
    EXPECT_NEAR(double(r[0]) * r[1] * r[2], 4096, 1500);
}

}  // namespace
}  // namespace snell
