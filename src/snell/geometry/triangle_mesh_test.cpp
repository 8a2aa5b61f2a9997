#include "snell/geometry/triangle_mesh.h"

#include <gtest/gtest.h>

#include "snell/geometry/triangle.h"
#include "snell/math/random.h"
#include "test_util.h"

namespace snell {
namespace {

// Moller-Trumbore (1997): an independent reference for the watertight test.
bool moller_trumbore(const Ray& r, const Point3& p0, const Point3& p1, const Point3& p2,
                     double* t, double* b1, double* b2) {
    Vector3 e1 = p1 - p0, e2 = p2 - p0;
    Vector3 pv = cross(r.direction, e2);
    double det = dot(e1, pv);
    if (std::abs(det) < 1e-14) return false;
    double inv = 1 / det;
    Vector3 tv = r.origin - p0;
    double u = dot(tv, pv) * inv;
    if (u < 0 || u > 1) return false;
    Vector3 qv = cross(tv, e1);
    double v = dot(r.direction, qv) * inv;
    if (v < 0 || u + v > 1) return false;
    *t = dot(e2, qv) * inv;
    *b1 = u;
    *b2 = v;
    return *t > 0;
}

TEST(Triangle, AgreesWithMollerTrumbore) {
    Rng rng(21);
    auto u = [&] { return rng.uniform() * 2 - 1; };
    int hits = 0, misses = 0;
    for (int i = 0; i < 20000; ++i) {
        Point3 p0{u(), u(), u()}, p1{u(), u(), u()}, p2{u(), u(), u()};
        // Aim at a point of known barycentrics, inside or outside the triangle.
        double w1 = 1.6 * rng.uniform() - 0.3, w2 = 1.6 * rng.uniform() - 0.3;
        double w0 = 1 - w1 - w2;
        Point3 target(Vector3(p0.x, p0.y, p0.z) * w0 + Vector3(p1.x, p1.y, p1.z) * w1 +
                      Vector3(p2.x, p2.y, p2.z) * w2);
        Point3 origin{3 * u(), 3 * u(), 3 * u()};
        Ray r(origin, normalize(target - origin));
        double t = 0, b1 = 0, b2 = 0, rt = 0, rb1 = 0, rb2 = 0;
        bool a =
            intersect_triangle(TriangleRay(r), p0, p1, p2, 0, kInfinity, &t, &b1, &b2);
        bool b = moller_trumbore(r, p0, p1, p2, &rt, &rb1, &rb2);
        if (std::abs(std::min({w0, w1, w2})) < 1e-6) continue;  // on an edge: either
        bool inside = w0 > 0 && w1 > 0 && w2 > 0;
        ASSERT_EQ(a, inside) << i;
        ASSERT_EQ(b, inside) << i;
        if (a) {
            ++hits;
            EXPECT_NEAR(t, distance(origin, target), 1e-9 * (1 + rt));
            EXPECT_NEAR(t, rt, 1e-9 * (1 + rt));
            EXPECT_NEAR(b1, w1, 1e-8);
            EXPECT_NEAR(b2, w2, 1e-8);
        } else {
            ++misses;
        }
    }
    EXPECT_GT(hits, 3000);  // about a fifth of the targets lie inside
    EXPECT_GT(misses, 5000);
}

TEST(Triangle, DegenerateTrianglesAreNeverHit) {
    Ray r(Point3(0, 0, 5), Vector3(0, 0, -1));
    double t, b1, b2;
    // Collinear vertices.
    EXPECT_FALSE(intersect_triangle(TriangleRay(r), {-1, 0, 0}, {0, 0, 0}, {1, 0, 0}, 0,
                                    kInfinity, &t, &b1, &b2));
    // A repeated vertex.
    EXPECT_FALSE(intersect_triangle(TriangleRay(r), {0, 0, 0}, {0, 0, 0}, {1, 1, 0}, 0,
                                    kInfinity, &t, &b1, &b2));
}

TEST(Triangle, ClosedMeshIsWatertightThroughEdgesAndVertices) {
    TriangleMesh mesh(Transform::rotate(17, {1, 2, 3}), test::octahedron());
    Rng rng(22);
    const auto& p = mesh.positions();
    int tested = 0;
    for (int i = 0; i < 4000; ++i) {
        // Aim from a point inside at an exact edge point or vertex: some triangle must
        // report the hit.
        const auto& f = mesh.indices()[i % 8];
        Point3 a = p[f[0]], b = p[f[1]];
        double s = (i % 3 == 0) ? 0 : rng.uniform();
        Point3 target = a + (b - a) * s;
        Point3 origin{0.2 * (rng.uniform() - 0.5), 0.2 * (rng.uniform() - 0.5),
                      0.2 * (rng.uniform() - 0.5)};
        Ray r(origin, normalize(target - origin));
        bool hit = false;
        for (uint32_t k = 0; k < mesh.primitive_count() && !hit; ++k) {
            ShapeHit h;
            hit = mesh.intersect(r, k, 0, kInfinity, &h);
        }
        EXPECT_TRUE(hit) << i;
        ++tested;
    }
    EXPECT_EQ(tested, 4000);
}

TEST(TriangleMesh, InterpolatesNormalsAndUvs) {
    MeshData m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.indices = {{0, 1, 2}};
    m.normals = {Normal3(0, 0, 1), Normal3(1, 0, 1), Normal3(0, 1, 1)};
    m.uvs = {{0, 0}, {1, 0}, {0, 1}};
    TriangleMesh mesh(Transform(), m);
    Ray r(Point3(0.25, 0.5, 1), Vector3(0, 0, -1));
    ShapeHit h;
    ASSERT_TRUE(mesh.intersect(r, 0, 0, kInfinity, &h));
    IsectPoint i;
    mesh.fill(r, h, &i);
    EXPECT_NEAR(i.uv.x, 0.25, 1e-12);
    EXPECT_NEAR(i.uv.y, 0.5, 1e-12);
    EXPECT_NEAR(i.barycentric[0], 0.25, 1e-12);
    EXPECT_NEAR(i.point.x, 0.25, 1e-12);
    EXPECT_NEAR(i.point.z, 0, 1e-12);
    // Interpolated, unnormalized (0.25, 0.5, 1), then normalized.
    Vector3 expect =
        normalize(Vector3(0.25 * 0.7071067811865476, 0.5 * 0.7071067811865476,
                          0.25 + 0.75 * 0.7071067811865476));
    EXPECT_NEAR(i.normal.x, expect.x, 1e-9);
    EXPECT_NEAR(i.normal.y, expect.y, 1e-9);
    EXPECT_NEAR(i.geometric_normal.z, 1, 1e-12);
}

TEST(TriangleMesh, AreaWeightedVertexNormals) {
    MeshData m = test::octahedron();
    auto n = compute_vertex_normals(m);
    ASSERT_EQ(n.size(), 6u);
    // By symmetry each vertex normal points along its own position.
    for (size_t i = 0; i < 6; ++i) {
        EXPECT_NEAR(n[i].x, m.positions[i].x, 1e-12);
        EXPECT_NEAR(n[i].y, m.positions[i].y, 1e-12);
        EXPECT_NEAR(n[i].z, m.positions[i].z, 1e-12);
    }
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// A mirroring transform must not turn a mesh inside out: a one-sided emitting triangle
// facing the camera still faces it when mirrored in x or y (its normal, transformed as
// normals are, still points at the camera); mirrored in all three and turned around,
// too.
TEST(TriangleMesh, MirroringTransformsKeepTheOutwardSide) {
    for (const char* scale : {"[1, 1, 1]", "[-1, 1, 1]", "[1, -1, 1]", "[-1, -1, -1]"}) {
        Image img = test::render_text(
            std::string(R"(version: 1
image: {width: 4, height: 4}
camera: {position: [0, 0, 3], look_at: [0, 0, 0], fov: 30}
render: {integrator: path, samples: 1, max_depth: 0}
objects:
  - type: mesh
    positions: [[-2, -2, 0], [2, -2, 0], [0, 2, 0]]
    indices: [[0, 1, 2]]
    material: {type: diffuse, reflectance: 0, emission: 1}
    transform: [{scale: )") +
            scale + R"(}, {rotate_y: )" +
            (std::string(scale) == "[-1, -1, -1]" ? "180" : "0") + "}]\n");
        EXPECT_NEAR(img.at(2, 2).g, 1.0, 1e-12) << scale;
    }
}

}  // namespace
}  // namespace snell
