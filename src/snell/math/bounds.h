// Axis-aligned bounding boxes and the slab test (Kay and Kajiya 1986).
#pragma once

#include <algorithm>
#include <limits>

#include "snell/math/ray.h"
#include "snell/math/vector.h"

namespace snell {

struct Bounds3 {
    Point3 lo{kInfinity, kInfinity, kInfinity};
    Point3 hi{-kInfinity, -kInfinity, -kInfinity};

    Bounds3() = default;
    explicit Bounds3(const Point3& p) : lo(p), hi(p) {}
    Bounds3(const Point3& a, const Point3& b) : lo(min(a, b)), hi(max(a, b)) {}

    bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    bool is_finite() const { return snell::is_finite(lo) && snell::is_finite(hi); }
    Vector3 diagonal() const { return hi - lo; }
    Point3 centroid() const {
        return {(lo.x + hi.x) / 2, (lo.y + hi.y) / 2, (lo.z + hi.z) / 2};
    }
    Real surface_area() const {
        if (empty()) return 0;
        Vector3 d = diagonal();
        return 2 * (d.x * d.y + d.y * d.z + d.z * d.x);
    }
    int max_extent() const {
        Vector3 d = diagonal();
        return d.x > d.y && d.x > d.z ? 0 : (d.y > d.z ? 1 : 2);
    }
    const Point3& operator[](int i) const { return i == 0 ? lo : hi; }
    void extend(const Point3& p) {
        lo = min(lo, p);
        hi = max(hi, p);
    }
    void extend(const Bounds3& b) {
        lo = min(lo, b.lo);
        hi = max(hi, b.hi);
    }
    bool contains(const Point3& p) const {
        return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z &&
               p.z <= hi.z;
    }
    // Largest absolute coordinate of the box: the scale of rounding errors inside it.
    Real max_abs() const {
        return std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x),
                         std::abs(hi.y), std::abs(hi.z)});
    }
};

inline Bounds3 unite(Bounds3 a, const Bounds3& b) {
    a.extend(b);
    return a;
}

// Slab test against a precomputed reciprocal direction. The exit distance is widened by
// a few ulps (pbrt's 1 + 2 gamma(3)) so that rounding never rejects a box the ray
// touches; fmin/fmax ignore the NaN of an axis-parallel ray starting on a slab plane.
inline bool intersect_bounds(const Bounds3& b, const Point3& o, const Vector3& inv_dir,
                             const int dir_is_neg[3], Real tmin, Real tmax,
                             Real* t_enter) {
    constexpr Real kWiden = 1 + 4 * std::numeric_limits<Real>::epsilon();
    Real t0 = tmin, t1 = tmax;
    for (int a = 0; a < 3; ++a) {
        Real n = (b[dir_is_neg[a]][a] - o[a]) * inv_dir[a];
        Real f = (b[1 - dir_is_neg[a]][a] - o[a]) * inv_dir[a] * kWiden;
        t0 = n > t0 ? n : t0;  // NaN (0 * inf) keeps the running bound
        t1 = f < t1 ? f : t1;
    }
    *t_enter = t0;
    return t0 <= t1;
}

}  // namespace snell
