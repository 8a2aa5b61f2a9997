// Bezier patches: a flat patch against its plane, the teapot against a dense tessellation
// of the same patches, and the .bpt reader.
#include "snell/geometry/bezier_patch.h"

#include <gtest/gtest.h>

#include <fstream>

#include "snell/accel/aggregate.h"
#include "snell/geometry/triangle_mesh.h"
#include "snell/io/mesh_io.h"
#include "snell/math/random.h"
#include "snell/scene/scene.h"
#include "test_util.h"

namespace snell {
namespace {

TEST(BezierPatch, AFlatPatchIsItsPlane) {
    // Control points on z = 0, spaced unevenly in x and y: still the square [0,3]^2 on z
    // = 0.
    BezierNet net;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) net[4 * i + j] = Point3(j, i, 0);
    BezierPatches p(Transform::rotate(20, {1, 1, 0}), {net}, 4);
    Transform xf = Transform::rotate(20, {1, 1, 0});
    Rng rng(131);
    int hits = 0;
    for (int k = 0; k < 2000; ++k) {
        double x = 3.4 * rng.uniform() - 0.2, y = 3.4 * rng.uniform() - 0.2;
        Point3 target = xf(Point3(x, y, 0)), o = xf(Point3(x * 0.5, y * 0.5, 5));
        Ray r(o, normalize(target - o));
        bool inside = x > 1e-6 && x < 3 - 1e-6 && y > 1e-6 && y < 3 - 1e-6;
        bool found = false;
        ShapeHit h;
        for (uint32_t prim = 0; prim < p.primitive_count() && !found; ++prim)
            found = p.intersect(r, prim, 0, kInfinity, &h);
        if (std::abs(x) < 1e-3 || std::abs(y) < 1e-3 || std::abs(x - 3) < 1e-3 ||
            std::abs(y - 3) < 1e-3)
            continue;
        ASSERT_EQ(found, inside) << x << " " << y;
        if (!found) continue;
        ++hits;
        EXPECT_NEAR(h.t, distance(o, target), 1e-9);
        EXPECT_NEAR(h.u, x / 3, 1e-9);  // u along the columns: x
        EXPECT_NEAR(h.v, y / 3, 1e-9);
        IsectPoint i;
        p.fill(r, h, &i);
        Normal3 n = normalize(xf(Normal3(0, 0, 1)));
        EXPECT_NEAR(std::abs(dot(i.normal, Vector3(n))), 1, 1e-9);
    }
    EXPECT_GT(hits, 1000);
}

MeshData tessellate(const BezierPatches& p, int n) {
    MeshData m;
    for (size_t k = 0; k < p.patch_count(); ++k) {
        uint32_t base = static_cast<uint32_t>(m.positions.size());
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j)
                m.positions.push_back(p.eval(k, Real(j) / n, Real(i) / n));
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                uint32_t a = base + i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
                m.indices.push_back({a, b, d});
                m.indices.push_back({a, d, c});
            }
    }
    return m;
}

TEST(BezierPatch, TheTeapotAgreesWithADenseTessellation) {
    auto nets = read_bpt(test::source_dir() + "/scenes/assets/teapot.bpt", "teapot.bpt");
    ASSERT_EQ(nets.size(), 32u);
    Scene a, b;
    auto* patches = static_cast<BezierPatches*>(
        a.add_shape(std::make_unique<BezierPatches>(Transform(), nets, 8)));
    b.add_shape(std::make_unique<TriangleMesh>(Transform(), tessellate(*patches, 48)));
    auto exact = make_aggregate("bvh", a.shapes()),
         mesh = make_aggregate("bvh", b.shapes());
    Rng rng(132);
    int rays = 0, hits = 0, mismatches = 0;
    for (int k = 0; k < 6000; ++k) {
        Vector3 dir(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
        Point3 o = Point3(0, 0, 1.5) + normalize(dir) * 8;
        Point3 target(5 * rng.uniform() - 2.5, 3 * rng.uniform() - 1.5,
                      3.2 * rng.uniform());
        Ray r(o, normalize(target - o));
        ShapeHit he, hm;
        bool fe = exact->intersect(r, 0, kInfinity, &he),
             fm = mesh->intersect(r, 0, kInfinity, &hm);
        ++rays;
        if (fe != fm) {
            ++mismatches;  // at silhouettes, within the tessellation's error
            continue;
        }
        if (!fe) continue;
        ++hits;
        // At grazing incidence the facets' offset from the surface moves the hit far
        // along the ray: compare distances where the ray meets the surface squarely.
        IsectPoint isect;
        patches->fill(r, he, &isect);
        if (std::abs(dot(isect.geometric_normal, r.direction)) < 0.25) continue;
        EXPECT_NEAR(he.t, hm.t, 5e-3) << k;
    }
    EXPECT_GT(hits, 1500);
    EXPECT_LT(mismatches, rays / 100) << mismatches << " of " << rays;
}

TEST(BezierPatch, BptErrorsNameTheirLine) {
    std::string path = test::temp_dir() + "/bad.bpt";
    std::ofstream(path) << "1\n3 2\n";
    try {
        read_bpt(path, "bad.bpt");
        FAIL();
    } catch (const MeshError& e) {
        EXPECT_NE(std::string(e.what()).find("bad.bpt:2: error: patch 0 has degrees 3 2"),
                  std::string::npos)
            << e.what();
    }
    std::ofstream(path) << "1\n3 3\n0 0 zero\n";
    EXPECT_THROW(read_bpt(path, "bad.bpt"), MeshError);
    std::ofstream(path) << "2\n3 3\n" << std::string(16, ' ') << "0 0 0\n";
    EXPECT_THROW(read_bpt(path, "bad.bpt"), MeshError);
}

}  // namespace
}  // namespace snell
