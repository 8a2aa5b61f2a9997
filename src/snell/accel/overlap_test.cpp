// The triangle-box overlap test against an independent reference: the triangle clipped
// by the box's six planes (Sutherland-Hodgman) is non-empty exactly when they overlap.
#include "snell/accel/overlap.h"

#include <gtest/gtest.h>

#include <vector>

#include "snell/math/random.h"

namespace snell {
namespace {

// The part of polygon `poly` on the side s * (x[axis] - c) <= 0.
std::vector<Point3> clip(const std::vector<Point3>& poly, int axis, Real c, Real s) {
    std::vector<Point3> out;
    for (size_t i = 0; i < poly.size(); ++i) {
        const Point3& p = poly[i];
        const Point3& q = poly[(i + 1) % poly.size()];
        Real dp = s * (p[axis] - c), dq = s * (q[axis] - c);
        if (dp <= 0) out.push_back(p);
        if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0))
            out.push_back(p + (q - p) * (dp / (dp - dq)));
    }
    return out;
}

bool clipped_nonempty(const Point3& a, const Point3& b, const Point3& c,
                      const Bounds3& box) {
    std::vector<Point3> poly = {a, b, c};
    for (int axis = 0; axis < 3 && !poly.empty(); ++axis) {
        poly = clip(poly, axis, box.hi[axis], 1);
        if (!poly.empty()) poly = clip(poly, axis, box.lo[axis], -1);
    }
    return !poly.empty();
}

TEST(TriangleBoxOverlap, AgreesWithClippingOnRandomTriangles) {
    Rng rng(91);
    auto u = [&] { return rng.uniform() * 2 - 1; };
    const Bounds3 box(Point3(-1, -0.5, -0.25), Point3(1, 0.5, 0.25));
    int overlapping = 0, separate = 0;
    for (int i = 0; i < 20000; ++i) {
        // Triangles around the box, of every size, many of them near its corners and
        // edges where only the edge-cross-axis tests separate them.
        Point3 c{1.6 * u(), 0.9 * u(), 0.6 * u()};
        double size = i % 3 == 0 ? 0.1 : (i % 3 == 1 ? 0.6 : 3.0);
        Point3 a = c + Vector3{u(), u(), u()} * size,
               b = c + Vector3{u(), u(), u()} * size,
               d = c + Vector3{u(), u(), u()} * size;
        bool expect = clipped_nonempty(a, b, d, box);
        bool got = triangle_overlaps_box(a, b, d, box);
        if (expect != got) {
            // Only a triangle touching the box within rounding may go either way.
            Bounds3 in(box.lo + Vector3(1e-9, 1e-9, 1e-9),
                       box.hi - Vector3(1e-9, 1e-9, 1e-9));
            Bounds3 out(box.lo - Vector3(1e-9, 1e-9, 1e-9),
                        box.hi + Vector3(1e-9, 1e-9, 1e-9));
            EXPECT_FALSE(clipped_nonempty(a, b, d, in)) << i;
            EXPECT_TRUE(clipped_nonempty(a, b, d, out)) << i;
        }
        (expect ? overlapping : separate)++;
    }
    // Both answers are common, so the test tells them apart.
    EXPECT_GT(overlapping, 5000);
    EXPECT_GT(separate, 5000);
}

TEST(TriangleBoxOverlap, SeparatesByEdgeAxesWhereBoundsOverlap) {
    // A thin triangle passing by a corner of the unit box: its bounding box overlaps the
    // box, but the triangle does not; a point of it a little further in does.
    const Bounds3 box(Point3(0, 0, 0), Point3(1, 1, 1));
    Point3 a(1.6, 0.9, 0.5), b(0.9, 1.6, 0.5), c(1.6, 1.6, 0.5);
    EXPECT_FALSE(triangle_overlaps_box(a, b, c, box));
    Point3 a2(1.05, 0.9, 0.5), b2(0.9, 1.05, 0.5);
    EXPECT_TRUE(triangle_overlaps_box(a2, b2, c, box));
}

TEST(TriangleBoxOverlap, ListsTrianglesTouchingTheCellWithinItsMargin) {
    // A triangle on the face x = 1 is listed, and one a float's ulp (1.2e-7) beyond it
    // (inside the margin of widened_cell, 1.5e-7 here); one 1e-3 away is not.
    const Bounds3 cell(Point3(0, 0, 0), Point3(1, 1, 1));
    FlatPrim p{};
    p.is_triangle = 1;
    auto set = [&](double x) {
        float v[3][3] = {
            {float(x), 0.2f, 0.2f}, {float(x), 0.8f, 0.2f}, {float(x), 0.2f, 0.8f}};
        for (int a = 0; a < 3; ++a)
            p.v0[a] = v[0][a], p.v1[a] = v[1][a], p.v2[a] = v[2][a];
        return Bounds3(Point3(v[0][0], 0.2, 0.2), Point3(v[0][0], 0.8, 0.8));
    };
    Bounds3 b = set(1.0);
    EXPECT_TRUE(primitive_overlaps(p, b, cell));
    b = set(std::nextafter(1.0f, 2.0f));  // 1.2e-7 beyond the face
    EXPECT_TRUE(primitive_overlaps(p, b, cell));
    b = set(1.001);
    EXPECT_FALSE(primitive_overlaps(p, b, cell));
}

}  // namespace
}  // namespace snell
