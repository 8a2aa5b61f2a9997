// Bezier patches: a flat patch against its plane, the teapot against a dense tessellation
// of the same patches, and the .bpt reader.
#include "snell/geometry/bezier_patch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <tuple>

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
        Vector3 dir{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
        Point3 o = Point3(0, 0, 1.5) + normalize(dir) * 8;
        Point3 target{5 * rng.uniform() - 2.5, 3 * rng.uniform() - 1.5,
                      3.2 * rng.uniform()};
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

// Watertightness: rays aimed at points on every border of the teapot's sub-patches and
// patches (shared ones, and the lid's free rim), from a short distance on either side and
// from directions up to 75 degrees off the normal, must meet the surface there (or
// something nearer), never slip through to what lies behind.
TEST(BezierPatch, RaysAtSharedEdgesDoNotSlipThrough) {
    auto nets = read_bpt(test::source_dir() + "/scenes/assets/teapot.bpt", "teapot.bpt");
    Scene scene;
    const int split = 8;
    auto* patches = static_cast<BezierPatches*>(
        scene.add_shape(std::make_unique<BezierPatches>(Transform(), nets, split)));
    auto accel = make_aggregate("bvh", scene.shapes());
    Rng rng(133);
    int rays = 0, leaks = 0;
    const int along = 24;
    for (size_t k = 0; k < patches->patch_count(); ++k)
        for (int line = 0; line <= split; ++line)
            for (int step = 0; step <= along; ++step)
                for (int dir = 0; dir < 2; ++dir) {
                    // dir 0: the line u = line / split; dir 1: v = line / split.
                    Real a = Real(line) / split, b = Real(step) / along;
                    Real u = dir == 0 ? a : b, v = dir == 0 ? b : a;
                    Vector3 su, sv;
                    Point3 p = patches->eval(k, u, v, &su, &sv);
                    Vector3 n = cross(su, sv);
                    if (length(n) < 1e-6 * length(su) * length(sv) || length(n) == 0)
                        continue;  // a degenerate corner: no direction to aim from
                    n = normalize(n);
                    for (int side = 0; side < 2; ++side)
                        for (int m = 0; m < 4; ++m) {
                            // A direction within 75 degrees of +-n.
                            Vector3 t1, t2;
                            coordinate_system(n, &t1, &t2);
                            Real cos_max = std::cos(75 * kPi / 180);
                            Real c = 1 - rng.uniform() * (1 - cos_max);
                            Real s = std::sqrt(std::max(Real(0), 1 - c * c));
                            Real phi = 2 * kPi * rng.uniform();
                            Vector3 w = (side ? -n : n) * c + t1 * (s * std::cos(phi)) +
                                        t2 * (s * std::sin(phi));
                            const Real d = 0.05;
                            Ray r(p + w * d, -w);
                            ShapeHit h;
                            ++rays;
                            bool found = accel->intersect(r, 0, kInfinity, &h);
                            if (!found || h.t > d + 1e-6) ++leaks;
                        }
                }
    EXPECT_GT(rays, 50000);
    EXPECT_EQ(leaks, 0) << leaks << " of " << rays << " rays slipped through";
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

// The nearest root: where a sub-patch curls (the rim, the lid's edge, the spout), a ray
// can cross it twice, and the near crossing must win. Seen from above as in
// scenes/teapot.yaml, no ray may reach the exact surface more than 0.05 beyond where it
// meets a dense tessellation of it, except within the tessellation's own error at
// grazing incidence (|cos| < 0.1, where the facets stand out of concave parts). Before
// the fix, 40-odd such pixels at 1280x800 saw the inside of the rim and lid.
// Whether border `e` (0: v = 0, 1: u = 1, 2: v = 1, 3: u = 0) of patch k is shared with
// another patch (the same four control points): the lid's rim and the rim's inner lip
// are free, with the gap between them in the model itself.
bool shared_border(const std::vector<BezierNet>& nets, size_t k, int e) {
    auto border = [](const BezierNet& n, int e) {
        std::array<Point3, 4> b;
        for (int i = 0; i < 4; ++i)
            b[i] = e == 0 ? n[i] : e == 1 ? n[4 * i + 3] : e == 2 ? n[12 + i] : n[4 * i];
        std::sort(b.begin(), b.end(), [](const Point3& p, const Point3& q) {
            return std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z);
        });
        return b;
    };
    auto mine = border(nets[k], e);
    for (size_t j = 0; j < nets.size(); ++j)
        for (int f = 0; f < 4; ++f)
            if (j != k) {
                auto other = border(nets[j], f);
                bool same = true;
                for (int i = 0; i < 4; ++i)
                    same = same && mine[i].x == other[i].x && mine[i].y == other[i].y &&
                           mine[i].z == other[i].z;
                if (same) return true;
            }
    return false;
}

TEST(BezierPatch, CurledSubPatchesShowTheirNearSide) {
    auto nets = read_bpt(test::source_dir() + "/scenes/assets/teapot.bpt", "teapot.bpt");
    Scene a, b;
    auto* patches = static_cast<BezierPatches*>(
        a.add_shape(std::make_unique<BezierPatches>(Transform(), nets, 8)));
    const int n = 64;
    b.add_shape(std::make_unique<TriangleMesh>(Transform(), tessellate(*patches, n)));
    auto exact = make_aggregate("bvh", a.shapes()),
         mesh = make_aggregate("bvh", b.shapes());
    const Point3 eye(0, -9, 7), at(0, 0, 1.3);  // z is up in the teapot's frame
    Vector3 fwd = normalize(at - eye), right = normalize(cross(fwd, Vector3(0, 0, 1))),
            up = cross(right, fwd);
    const int width = 960, height = 600;
    int both = 0, slips = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            Real sx = (x + 0.5 - width / 2.0) / width * 0.9,
                 sy = (height / 2.0 - y - 0.5) / width * 0.9;
            Ray r(eye, normalize(fwd + right * sx + up * sy));
            ShapeHit he, hm;
            bool fe = exact->intersect(r, 0, kInfinity, &he),
                 fm = mesh->intersect(r, 0, kInfinity, &hm);
            if (fe && fm) ++both;
            if (!fm || (fe && he.t <= hm.t + 0.05)) continue;
            IsectPoint im;
            b.shapes()[0]->fill(r, hm, &im);
            if (std::abs(dot(im.geometric_normal, r.direction)) < 0.1) continue;
            // Facets along a free border: their chords cover what the curved border
            // leaves open.
            uint32_t patch = hm.prim / (2 * n * n), cell = hm.prim % (2 * n * n) / 2;
            int row = int(cell) / n, col = int(cell) % n;
            if ((row == 0 && !shared_border(nets, patch, 0)) ||
                (col == n - 1 && !shared_border(nets, patch, 1)) ||
                (row == n - 1 && !shared_border(nets, patch, 2)) ||
                (col == 0 && !shared_border(nets, patch, 3)))
                continue;
            ++slips;
            ADD_FAILURE() << "pixel " << x << " " << y << " (patch " << patch
                          << "): the tessellation at t = " << hm.t << ", the patches at "
                          << (fe ? he.t : -1);
            if (slips > 10) return;
        }
    EXPECT_GT(both, 100000);
}

}  // namespace
}  // namespace snell
