// A ray: origin, direction and the instant it samples (motion blur), plus the primitive
// it leaves so that a flat surface never re-hits itself (slide 42). What an integrator
// carries along a path (the chapter's strength and depth, a path throughput) lives in
// the integrator, not here, so one Ray type serves every integrator and the accelerators.
#pragma once

#include <cstdint>
#include <limits>

#include "snell/math/vector.h"

namespace snell {

constexpr uint32_t kNoShape = std::numeric_limits<uint32_t>::max();
constexpr Real kInfinity = std::numeric_limits<Real>::infinity();

class Medium;  // participating media (media/medium.h); null is the vacuum / air

struct Ray {
    Point3 origin;
    Vector3 direction;  // unit length for rays made by the camera and the integrators
    Real time = 0;      // within the camera's shutter interval
    const Medium* medium = nullptr;
    uint32_t origin_shape = kNoShape;  // shape and primitive the ray leaves, if any
    uint32_t origin_prim = 0;
    uint32_t skip_shape = kNoShape;  // a shape this query ignores entirely

    Ray() = default;
    Ray(const Point3& o, const Vector3& d) : origin(o), direction(d) {}
    Point3 at(Real t) const { return origin + direction * t; }
};

}  // namespace snell
