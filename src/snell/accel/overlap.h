// Which cells a primitive is listed in: grids and octrees list a triangle only in the
// cells it really overlaps (separating axes, Akenine-Moller 2001, "Fast 3D triangle-box
// overlap testing"), not in every cell its bounding box overlaps; a small triangle
// lying diagonally across a cell's corner region then stays out of most of the cells
// around it. Other primitives are listed by their bounds.
#pragma once

#include <algorithm>
#include <cmath>

#include "snell/accel/aggregate.h"
#include "snell/math/bounds.h"

namespace snell {

// The box a grid or octree lists a primitive's cell by: the cell widened by a few parts
// in 10^7 of its size, far more than the rounding of the overlap test and of a ray's walk
// from cell to cell, so a primitive touching a cell, or passing within rounding of it,
// is never left out (a ray would then miss it there).
inline Bounds3 widened_cell(const Bounds3& cell) {
    Vector3 h = cell.diagonal() * 0.5;
    Real m = 1e-7 * (cell.max_abs() + std::max({h.x, h.y, h.z}));
    return Bounds3(cell.lo - Vector3(m, m, m), cell.hi + Vector3(m, m, m));
}

// Whether triangle (p0, p1, p2) overlaps `box` (closed).
inline bool triangle_overlaps_box(const Point3& p0, const Point3& p1, const Point3& p2,
                                  const Bounds3& box) {
    Point3 c = box.centroid();
    Vector3 h = box.diagonal() * 0.5;
    const Vector3 v[3] = {p0 - c, p1 - c, p2 - c};
    // The box's face normals.
    for (int a = 0; a < 3; ++a) {
        Real lo = std::min({v[0][a], v[1][a], v[2][a]});
        Real hi = std::max({v[0][a], v[1][a], v[2][a]});
        if (lo > h[a] || hi < -h[a]) return false;
    }
    // The triangle's normal.
    const Vector3 e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
    Vector3 n = cross(e[0], e[1]);
    Real r = h.x * std::abs(n.x) + h.y * std::abs(n.y) + h.z * std::abs(n.z);
    if (std::abs(dot(n, v[0])) > r) return false;
    // Nine cross products of a box axis with a triangle edge.
    for (int a = 0; a < 3; ++a) {
        for (const Vector3& ej : e) {
            Vector3 unit(0, 0, 0);
            unit[a] = 1;
            Vector3 axis = cross(unit, ej);
            Real q0 = dot(axis, v[0]), q1 = dot(axis, v[1]), q2 = dot(axis, v[2]);
            Real rr =
                h.x * std::abs(axis.x) + h.y * std::abs(axis.y) + h.z * std::abs(axis.z);
            if (std::min({q0, q1, q2}) > rr || std::max({q0, q1, q2}) < -rr) return false;
        }
    }
    return true;
}

// Whether primitive p (with bounds b) is listed in a cell: whether it overlaps the
// widened cell (its bounds do, and a triangle itself does).
inline bool primitive_overlaps(const FlatPrim& p, const Bounds3& b, const Bounds3& cell) {
    Bounds3 w = widened_cell(cell);
    if (b.lo.x > w.hi.x || b.hi.x < w.lo.x || b.lo.y > w.hi.y || b.hi.y < w.lo.y ||
        b.lo.z > w.hi.z || b.hi.z < w.lo.z)
        return false;
    if (!p.is_triangle) return true;
    return triangle_overlaps_box(Point3(p.v0[0], p.v0[1], p.v0[2]),
                                 Point3(p.v1[0], p.v1[1], p.v1[2]),
                                 Point3(p.v2[0], p.v2[1], p.v2[2]), w);
}

}  // namespace snell
