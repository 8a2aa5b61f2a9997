// Watertight ray-triangle intersection (Woop, Benthin and Wald 2013, "Watertight
// Ray/Triangle Intersection"): edge functions in a ray-aligned shear frame, so that a ray
// through a shared edge or vertex hits at least one of the triangles around it.
#pragma once

#include <cmath>

#include "snell/math/ray.h"
#include "snell/math/vector.h"

namespace snell {

// The per-ray part of the test, computed once per ray.
struct TriangleRay {
    Point3 origin;
    int kx, ky, kz;
    Real sx, sy, sz;
    explicit TriangleRay(const Ray& r) : origin(r.origin) {
        const Vector3& d = r.direction;
        kz = std::abs(d.x) > std::abs(d.y) ? (std::abs(d.x) > std::abs(d.z) ? 0 : 2)
                                           : (std::abs(d.y) > std::abs(d.z) ? 1 : 2);
        kx = (kz + 1) % 3;
        ky = (kx + 1) % 3;
        if (d[kz] < 0) std::swap(kx, ky);  // keep the winding
        sx = d[kx] / d[kz];
        sy = d[ky] / d[kz];
        sz = 1 / d[kz];
    }
};

// On a hit with tmin < t < tmax, sets t and the barycentric weights b1, b2 of p1, p2.
// Degenerate (zero-area) triangles are never hit.
inline bool intersect_triangle(const TriangleRay& r, const Point3& p0, const Point3& p1,
                               const Point3& p2, Real tmin, Real tmax, Real* t, Real* b1,
                               Real* b2) {
    Vector3 a = p0 - r.origin, b = p1 - r.origin, c = p2 - r.origin;
    Real ax = a[r.kx] - r.sx * a[r.kz], ay = a[r.ky] - r.sy * a[r.kz];
    Real bx = b[r.kx] - r.sx * b[r.kz], by = b[r.ky] - r.sy * b[r.kz];
    Real cx = c[r.kx] - r.sx * c[r.kz], cy = c[r.ky] - r.sy * c[r.kz];
    Real u = cx * by - cy * bx;  // weight of p0
    Real v = ax * cy - ay * cx;  // weight of p1
    Real w = bx * ay - by * ax;  // weight of p2
    if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
    Real det = u + v + w;
    if (det == 0) return false;
    Real tt = (u * r.sz * a[r.kz] + v * r.sz * b[r.kz] + w * r.sz * c[r.kz]) / det;
    if (!(tt > tmin && tt < tmax)) return false;
    *t = tt;
    *b1 = v / det;
    *b2 = w / det;
    return true;
}

}  // namespace snell
