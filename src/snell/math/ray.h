// The chapter's Ray (slide 30): origin, direction, strength and recursion depth, plus
// the primitive it leaves so that a flat surface never re-hits itself (slide 42).
#pragma once

#include <cstdint>
#include <limits>

#include "snell/math/vector.h"

namespace snell {

constexpr uint32_t kNoShape = std::numeric_limits<uint32_t>::max();
constexpr Real kInfinity = std::numeric_limits<Real>::infinity();

struct Ray {
    Point3 origin;
    Vector3 direction;  // unit length for rays made by the camera and the integrator
    double strength =
        1;          // product of the weights along the path (15.22's ray importance)
    int depth = 0;  // primary ray = 0
    uint32_t origin_shape = kNoShape;  // shape and primitive the ray leaves, if any
    uint32_t origin_prim = 0;
    uint32_t skip_shape = kNoShape;  // a shape this query ignores entirely

    Ray() = default;
    Ray(const Point3& o, const Vector3& d) : origin(o), direction(d) {}
    Point3 at(Real t) const { return origin + direction * t; }
};

}  // namespace snell
