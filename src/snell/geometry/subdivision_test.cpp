// Loop subdivision checked by what must hold exactly: a vertex's limit point does not
// move when the mesh is refined further (the limit mask is the subdivision matrix's
// eigenvector), on closed meshes and along boundaries; the refinement is affine
// invariant and keeps a closed mesh closed with its Euler characteristic; each level
// makes four triangles of one and hands each its parent's material.
#include "snell/geometry/subdivision.h"

#include <gtest/gtest.h>

#include <map>

#include "snell/math/random.h"
#include "test_util.h"

namespace snell {
namespace {

// A bumpy open 4x4-vertex sheet: a boundary with corners.
MeshData sheet() {
    MeshData m;
    Rng rng(3);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            m.positions.push_back({double(x), double(y), rng.uniform()});
    for (uint32_t y = 0; y < 3; ++y)
        for (uint32_t x = 0; x < 3; ++x) {
            uint32_t a = y * 4 + x;
            m.indices.push_back({a, a + 1, a + 5});
            m.indices.push_back({a, a + 5, a + 4});
        }
    return m;
}

TEST(LoopSubdivision, LimitPointsDoNotMoveUnderFurtherRefinement) {
    for (const MeshData& control : {test::octahedron(), sheet()}) {
        MeshData one = loop_subdivide(control, 1), three = loop_subdivide(control, 3);
        // Level-1 vertices keep their indices in every later level.
        for (size_t v = 0; v < one.positions.size(); ++v)
            for (int a = 0; a < 3; ++a)
                EXPECT_NEAR(one.positions[v][a], three.positions[v][a], 1e-12) << v;
    }
}

TEST(LoopSubdivision, TopologyMaterialsAndAffineInvariance) {
    MeshData oct = test::octahedron();
    oct.face_material = {0, 1, 0, 1, 0, 1, 0, 1};
    MeshData s = loop_subdivide(oct, 2);
    ASSERT_EQ(s.indices.size(), 8u * 16);
    for (size_t f = 0; f < s.indices.size(); ++f)
        EXPECT_EQ(s.face_material[f], oct.face_material[f / 16]);
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (const auto& t : s.indices)
        for (int k = 0; k < 3; ++k)
            ++edges[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
    for (const auto& [e, n] : edges) EXPECT_EQ(n, 2);  // still closed
    EXPECT_EQ(int(s.positions.size()) - int(edges.size()) + int(s.indices.size()), 2);
    ASSERT_EQ(s.normals.size(), s.positions.size());
    for (size_t v = 0; v < s.positions.size(); ++v)  // outward on this convex surface
        EXPECT_GT(dot(Vector3(s.normals[v]),
                      Vector3(s.positions[v].x, s.positions[v].y, s.positions[v].z)),
                  0);
    // An affine map commutes with subdivision.
    Transform xf = Transform::translate({1, -2, 3}) * Transform::scale(2, 0.5, 1);
    MeshData moved = oct;
    for (Point3& p : moved.positions) p = xf(p);
    MeshData a = loop_subdivide(moved, 2);
    for (size_t v = 0; v < a.positions.size(); ++v) {
        Point3 b = xf(s.positions[v]);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.positions[v][k], b[k], 1e-12);
    }
}

}  // namespace
}  // namespace snell
